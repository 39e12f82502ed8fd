#include "app/commands.h"

namespace amesh::app {

AddItemCommand::AddItemCommand(Document* doc, Item item, const QString& text)
    : DocumentCommand(doc), item_(std::move(item)) {
  if (item_.id == 0) item_.id = new_id();
  setText(text.isEmpty() ? QStringLiteral("Add %1").arg(item_.name) : text);
}

void AddItemCommand::redo() { insert(item_, doc_->size()); }

void AddItemCommand::undo() {
  std::size_t position = 0;
  take(item_.id, &position);
}

RemoveItemsCommand::RemoveItemsCommand(Document* doc, ItemId root) : DocumentCommand(doc), ids_{root} {
  for (std::size_t k = 0; k < ids_.size(); ++k)
    for (ItemId child : doc->children(ids_[k])) ids_.push_back(child);
  const Item* item = doc->find(root);
  setText(QStringLiteral("Delete %1").arg(item ? item->name : QString()));
}

void RemoveItemsCommand::redo() {
  removed_.clear();
  // Children first, so that every parent still exists while its children go.
  for (auto it = ids_.rbegin(); it != ids_.rend(); ++it) {
    std::size_t position = 0;
    Item item = take(*it, &position);
    removed_.emplace_back(std::move(item), position);
  }
}

void RemoveItemsCommand::undo() {
  for (auto it = removed_.rbegin(); it != removed_.rend(); ++it) insert(it->first, it->second);
}

ChangeItemCommand::ChangeItemCommand(Document* doc, const Item& before, const Item& after, const QString& text)
    : DocumentCommand(doc), before_(before), after_(after) {
  setText(text);
}

namespace {
Item with_name(Item item, const QString& name) {
  item.name = name;
  return item;
}
Item with_visibility(Item item, bool visible) {
  item.visible = visible;
  return item;
}
Item with_params(Item item, const image::ImageMeshParams& params) {
  item.params = params;
  return item;
}
Item with_transform(Item item, const Transform& transform) {
  item.transform = transform;
  return item;
}
}  // namespace

RenameItemCommand::RenameItemCommand(Document* doc, const Item& item, const QString& name)
    : ChangeItemCommand(doc, item, with_name(item, name), QStringLiteral("Rename %1 to %2").arg(item.name, name)) {}

SetVisibilityCommand::SetVisibilityCommand(Document* doc, const Item& item, bool visible)
    : ChangeItemCommand(doc, item, with_visibility(item, visible),
                        QStringLiteral("%1 %2").arg(visible ? "Show" : "Hide", item.name)) {}

bool GestureCommand::mergeWith(const QUndoCommand* other) {
  const auto* o = dynamic_cast<const GestureCommand*>(other);
  if (!o || o->kind_ != kind_ || o->gesture_ != gesture_ || gesture_ <= 0 || o->after_.id != after_.id) return false;
  after_ = o->after_;
  return true;
}

SetImageParamsCommand::SetImageParamsCommand(Document* doc, const Item& item, const image::ImageMeshParams& params,
                                             int gesture)
    : GestureCommand(doc, item, with_params(item, params),
                     QStringLiteral("Change image-meshing parameters of %1").arg(item.name), 1, gesture) {}

SetTransformCommand::SetTransformCommand(Document* doc, const Item& item, const Transform& transform, int gesture)
    : GestureCommand(doc, item, with_transform(item, transform), QStringLiteral("Move %1").arg(item.name), 2, gesture) {
}

}  // namespace amesh::app
