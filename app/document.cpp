#include "app/document.h"

#include <QLocale>
#include "app/commands.h"

#include <algorithm>

#include "core/topology.h"

namespace amesh::app {

std::shared_ptr<const MeshEvaluation> evaluate_mesh(const Mesh& mesh, Progress* progress) {
  if (!(mesh.cell_dimension == 2 || mesh.cell_dimension == 3) || (mesh.cell_dimension == 3 && mesh.dimension != 3))
    return nullptr;
  auto e = std::make_shared<MeshEvaluation>();
  e->cells = evaluate_cells(mesh, progress);
  progress_check(progress);
  progress_stage(progress, "angle histogram");
  e->angles = angle_histogram(mesh, 5.0);
  if (mesh.cell_dimension == 3) {
    progress_check(progress);
    progress_stage(progress, "cell neighbours");
    e->neighbours = std::make_shared<const std::vector<Index>>(cell_neighbours(mesh));
  }
  return e;
}

Document::Document(QObject* parent) : QAbstractItemModel(parent) {}

const Item* Document::find(ItemId id) const {
  for (const Item& item : items_)
    if (item.id == id) return &item;
  return nullptr;
}

ItemId Document::add_item(Item item, const QString& action) {
  item.id = 0;
  auto* command = new AddItemCommand(this, std::move(item), action);
  const ItemId id = command->item_id();
  undo_.push(command);
  return id;
}

ItemId Document::add_item_over_parent(Item item, const QString& action) {
  const Item* parent = item.parent ? find(item.parent) : nullptr;
  if (!parent || !parent->visible) return add_item(std::move(item), action);
  const ItemId parent_id = parent->id;
  undo_.beginMacro(action);
  const ItemId id = add_item(std::move(item), action);
  set_visible(parent_id, false);
  undo_.endMacro();
  return id;
}

void Document::remove_item(ItemId id) {
  if (find(id)) undo_.push(new RemoveItemsCommand(this, id));
}

void Document::rename_item(ItemId id, const QString& name) {
  const Item* item = find(id);
  if (!item || name.trimmed().isEmpty() || name.trimmed() == item->name) return;
  undo_.push(new RenameItemCommand(this, *item, name.trimmed()));
}

void Document::set_visible(ItemId id, bool visible) {
  const Item* item = find(id);
  if (item && item->visible != visible) undo_.push(new SetVisibilityCommand(this, *item, visible));
}

ItemId Document::duplicate_item(ItemId id) {
  const Item* item = find(id);
  if (!item) return 0;
  Item copy = *item;
  copy.name = item->name + " (copy)";
  copy.derived = true;
  return add_item(copy, QStringLiteral("Duplicate %1").arg(item->name));
}

void Document::set_params(ItemId id, const image::ImageMeshParams& params, int gesture) {
  const Item* item = find(id);
  if (!item || item->kind != ItemKind::Image) return;
  undo_.push(new SetImageParamsCommand(this, *item, params, gesture));
}

void Document::set_transform(ItemId id, const Transform& transform, int gesture) {
  const Item* item = find(id);
  if (!item || item->transform == transform) return;
  undo_.push(new SetTransformCommand(this, *item, transform, gesture));
}

bool Document::shown(ItemId id) const {
  const Item* item = find(id);
  return item && item->visible;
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
  emit item_removed(id, item.parent);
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

ItemId Document::id_of(const QModelIndex& index) const {
  return index.isValid() ? static_cast<ItemId>(index.internalId()) : 0;
}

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
  if (item.kind == ItemKind::Volume) return QStringLiteral("3D image");
  return item.mesh ? QString::fromUtf8(std::string(cell_kind_plural(item.mesh->cell_dimension)).c_str())
                   : QStringLiteral("mesh");
}

QString Document::counts_text(const Item& item) {
  QLocale locale(QLocale::English);
  if (item.kind == ItemKind::Image && item.image)
    return QStringLiteral("%1 x %2 pixels").arg(item.image->width).arg(item.image->height);
  if (item.kind == ItemKind::Volume && item.volume)
    return QStringLiteral("%1 x %2 x %3 voxels")
        .arg(item.volume->dims[0])
        .arg(item.volume->dims[1])
        .arg(item.volume->dims[2]);
  if (!item.mesh) return {};
  return QStringLiteral("%1 %2, %3 vertices")
      .arg(locale.toString(static_cast<qulonglong>(item.mesh->cell_count())),
           QString::fromUtf8(std::string(cell_kind_plural(item.mesh->cell_dimension)).c_str()),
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
