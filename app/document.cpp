#include "app/document.h"

#include <QLocale>
#include <QUndoCommand>

#include <algorithm>

namespace amesh::app {
namespace {

class AddCommand : public QUndoCommand {
 public:
  AddCommand(Document* doc, Item item, const QString& text) : doc_(doc), item_(std::move(item)) { setText(text); }
  void redo() override { doc_->insert_raw(item_, doc_->size()); }
  void undo() override {
    std::size_t position = 0;
    doc_->take_raw(item_.id, &position);
  }

 private:
  Document* doc_;
  Item item_;
};

class RemoveCommand : public QUndoCommand {
 public:
  RemoveCommand(Document* doc, std::vector<ItemId> ids, const QString& text) : doc_(doc), ids_(std::move(ids)) { setText(text); }
  void redo() override {
    removed_.clear();
    // Children first, so that every parent still exists while its children go.
    for (auto it = ids_.rbegin(); it != ids_.rend(); ++it) {
      std::size_t position = 0;
      Item item = doc_->take_raw(*it, &position);
      removed_.emplace_back(std::move(item), position);
    }
  }
  void undo() override {
    for (auto it = removed_.rbegin(); it != removed_.rend(); ++it) doc_->insert_raw(it->first, it->second);
  }

 private:
  Document* doc_;
  std::vector<ItemId> ids_;  // parent before children
  std::vector<std::pair<Item, std::size_t>> removed_;
};

class ChangeCommand : public QUndoCommand {
 public:
  ChangeCommand(Document* doc, Item before, Item after, const QString& text, int merge_key)
      : doc_(doc), before_(std::move(before)), after_(std::move(after)), merge_key_(merge_key) {
    setText(text);
  }
  void redo() override { doc_->update_raw(after_); }
  void undo() override { doc_->update_raw(before_); }
  int id() const override { return merge_key_; }
  bool mergeWith(const QUndoCommand* other) override {
    const auto* o = dynamic_cast<const ChangeCommand*>(other);
    if (!o || o->after_.id != after_.id || merge_key_ < 0) return false;
    after_ = o->after_;
    return true;
  }

 private:
  Document* doc_;
  Item before_, after_;
  int merge_key_;
};

}  // namespace

Document::Document(QObject* parent) : QAbstractItemModel(parent) {}

const Item* Document::find(ItemId id) const {
  for (const Item& item : items_)
    if (item.id == id) return &item;
  return nullptr;
}

ItemId Document::add_item(Item item, const QString& action) {
  item.id = next_id_++;
  const QString text = action.isEmpty() ? QStringLiteral("Add %1").arg(item.name) : action;
  const ItemId id = item.id;
  undo_.push(new AddCommand(this, std::move(item), text));
  return id;
}

void Document::remove_item(ItemId id) {
  const Item* item = find(id);
  if (!item) return;
  std::vector<ItemId> ids{id};
  for (std::size_t k = 0; k < ids.size(); ++k)
    for (ItemId child : children(ids[k])) ids.push_back(child);
  undo_.push(new RemoveCommand(this, ids, QStringLiteral("Delete %1").arg(item->name)));
}

void Document::rename_item(ItemId id, const QString& name) {
  const Item* item = find(id);
  if (!item || name.trimmed().isEmpty() || name == item->name) return;
  Item after = *item;
  after.name = name.trimmed();
  undo_.push(new ChangeCommand(this, *item, after, QStringLiteral("Rename %1 to %2").arg(item->name, after.name), -1));
}

void Document::set_visible(ItemId id, bool visible) {
  const Item* item = find(id);
  if (!item || item->visible == visible) return;
  Item after = *item;
  after.visible = visible;
  undo_.push(new ChangeCommand(this, *item, after, QStringLiteral("%1 %2").arg(visible ? "Show" : "Hide", item->name), -1));
}

ItemId Document::duplicate_item(ItemId id) {
  const Item* item = find(id);
  if (!item) return 0;
  Item copy = *item;
  copy.name = item->name + " (copy)";
  return add_item(copy, QStringLiteral("Duplicate %1").arg(item->name));
}

void Document::set_params(ItemId id, const image::ImageMeshParams& params, int merge_key) {
  const Item* item = find(id);
  if (!item || item->kind != ItemKind::Image) return;
  Item after = *item;
  after.params = params;
  undo_.push(new ChangeCommand(this, *item, after, QStringLiteral("Change image-meshing parameters of %1").arg(item->name),
                               merge_key >= 0 ? 1000 + merge_key : -1));
}

void Document::insert_raw(const Item& item, std::size_t position) {
  const QModelIndex parent_index = item.parent ? index_of(item.parent) : QModelIndex();
  // Row among its siblings after insertion at `position`.
  int row = 0;
  for (std::size_t k = 0; k < std::min(position, items_.size()); ++k)
    if (items_[k].parent == item.parent) ++row;
  beginInsertRows(parent_index, row, row);
  items_.insert(items_.begin() + static_cast<std::ptrdiff_t>(std::min(position, items_.size())), item);
  next_id_ = std::max(next_id_, item.id + 1);
  endInsertRows();
  emit item_added(item.id);
}

Item Document::take_raw(ItemId id, std::size_t* position) {
  auto it = std::find_if(items_.begin(), items_.end(), [&](const Item& i) { return i.id == id; });
  if (it == items_.end()) return {};
  const QModelIndex parent_index = it->parent ? index_of(it->parent) : QModelIndex();
  const int row = row_of(id);
  beginRemoveRows(parent_index, row, row);
  *position = static_cast<std::size_t>(it - items_.begin());
  Item item = *it;
  items_.erase(it);
  endRemoveRows();
  emit item_removed(id);
  return item;
}

void Document::update_raw(const Item& item) {
  auto it = std::find_if(items_.begin(), items_.end(), [&](const Item& i) { return i.id == item.id; });
  if (it == items_.end()) return;
  *it = item;
  emit dataChanged(index_of(item.id, 0), index_of(item.id, 2));
  emit item_changed(item.id);
}

std::vector<ItemId> Document::children(ItemId parent) const {
  std::vector<ItemId> out;
  for (const Item& i : items_)
    if (i.parent == parent) out.push_back(i.id);
  return out;
}

int Document::row_of(ItemId id) const {
  const Item* item = find(id);
  if (!item) return -1;
  const auto siblings = children(item->parent);
  return static_cast<int>(std::find(siblings.begin(), siblings.end(), id) - siblings.begin());
}

QModelIndex Document::index_of(ItemId id, int column) const {
  const int row = row_of(id);
  if (row < 0) return {};
  return createIndex(row, column, static_cast<quintptr>(id));
}

ItemId Document::id_of(const QModelIndex& index) const { return index.isValid() ? static_cast<ItemId>(index.internalId()) : 0; }

QModelIndex Document::index(int row, int column, const QModelIndex& parent) const {
  const auto kids = children(id_of(parent));
  if (row < 0 || row >= static_cast<int>(kids.size()) || column < 0 || column >= 3) return {};
  return createIndex(row, column, static_cast<quintptr>(kids[static_cast<std::size_t>(row)]));
}

QModelIndex Document::parent(const QModelIndex& child) const {
  const Item* item = find(id_of(child));
  if (!item || item->parent == 0) return {};
  return index_of(item->parent);
}

int Document::rowCount(const QModelIndex& parent) const {
  if (parent.isValid() && parent.column() != 0) return 0;
  return static_cast<int>(children(id_of(parent)).size());
}

int Document::columnCount(const QModelIndex&) const { return 3; }

QString Document::kind_text(const Item& item) {
  if (item.kind == ItemKind::Image) return QStringLiteral("image");
  return item.mesh ? QString::fromUtf8(std::string(cell_kind_plural(item.mesh->cell_dimension)).c_str()) : QStringLiteral("mesh");
}

QString Document::counts_text(const Item& item) {
  QLocale locale(QLocale::English);
  if (item.kind == ItemKind::Image && item.image) return QStringLiteral("%1 x %2 pixels").arg(item.image->width).arg(item.image->height);
  if (!item.mesh) return {};
  return QStringLiteral("%1 %2, %3 vertices")
      .arg(locale.toString(static_cast<qulonglong>(item.mesh->cell_count())), QString::fromUtf8(std::string(cell_kind_plural(item.mesh->cell_dimension)).c_str()),
           locale.toString(static_cast<qulonglong>(item.mesh->vertex_count())));
}

QVariant Document::data(const QModelIndex& index, int role) const {
  const Item* item = find(id_of(index));
  if (!item) return {};
  if (role == Qt::DisplayRole || role == Qt::EditRole) {
    if (index.column() == 0) return item->name;
    if (index.column() == 1) return kind_text(*item);
    return counts_text(*item);
  }
  if (role == Qt::CheckStateRole && index.column() == 0) return item->visible ? Qt::Checked : Qt::Unchecked;
  if (role == Qt::ToolTipRole) return item->source;
  return {};
}

bool Document::setData(const QModelIndex& index, const QVariant& value, int role) {
  const ItemId id = id_of(index);
  if (!find(id) || index.column() != 0) return false;
  if (role == Qt::EditRole) {
    rename_item(id, value.toString());
    return true;
  }
  if (role == Qt::CheckStateRole) {
    set_visible(id, value.toInt() == Qt::Checked);
    return true;
  }
  return false;
}

Qt::ItemFlags Document::flags(const QModelIndex& index) const {
  if (!index.isValid()) return Qt::NoItemFlags;
  Qt::ItemFlags f = Qt::ItemIsSelectable | Qt::ItemIsEnabled;
  if (index.column() == 0) f |= Qt::ItemIsEditable | Qt::ItemIsUserCheckable;
  return f;
}

QVariant Document::headerData(int section, Qt::Orientation orientation, int role) const {
  if (orientation != Qt::Horizontal || role != Qt::DisplayRole) return {};
  static const char* names[] = {"Name", "Kind", "Counts"};
  return section >= 0 && section < 3 ? QString(names[section]) : QVariant();
}

}  // namespace amesh::app
