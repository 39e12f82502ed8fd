// The studio's document: a tree of immutable items (images, meshes, derived results) with an undo
// stack. Every change (adding, removing, renaming, showing, the image-meshing parameters of an
// image item) goes through an undo command, so Edit > Undo reverts it.
#pragma once

#include <QAbstractItemModel>
#include <QString>
#include <QUndoStack>

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "core/image/image.h"
#include "core/image/image_mesher.h"
#include "core/mesh.h"

namespace amesh::app {

using ItemId = std::uint64_t;

enum class ItemKind { Image, Mesh };

struct Item {
  ItemId id = 0;
  ItemId parent = 0;  // 0: top level
  ItemKind kind = ItemKind::Mesh;
  QString name;
  QString source;     // file it came from, or how it was made
  bool visible = true;
  std::shared_ptr<const Mesh> mesh;            // mesh items
  std::shared_ptr<const image::Image> image;   // image items
  image::ImageMeshParams params;               // image items: the image-meshing parameters
};

class Document : public QAbstractItemModel {
  Q_OBJECT
 public:
  explicit Document(QObject* parent = nullptr);

  QUndoStack* undo_stack() { return &undo_; }
  const std::vector<Item>& items() const { return items_; }
  const Item* find(ItemId id) const;
  std::size_t size() const { return items_.size(); }

  // Undoable edits. Each returns at once; the change is applied by the pushed command.
  ItemId add_item(Item item, const QString& action = {});
  void remove_item(ItemId id);  // with its children
  void rename_item(ItemId id, const QString& name);
  void set_visible(ItemId id, bool visible);
  ItemId duplicate_item(ItemId id);
  // Consecutive changes with the same `merge_key` (a slider drag) merge into one undo step.
  void set_params(ItemId id, const image::ImageMeshParams& params, int merge_key = -1);

  // For commands only: raw, not undoable changes.
  void insert_raw(const Item& item, std::size_t position);
  Item take_raw(ItemId id, std::size_t* position);
  void update_raw(const Item& item);

  // Model.
  QModelIndex index_of(ItemId id, int column = 0) const;
  ItemId id_of(const QModelIndex& index) const;
  QModelIndex index(int row, int column, const QModelIndex& parent = {}) const override;
  QModelIndex parent(const QModelIndex& child) const override;
  int rowCount(const QModelIndex& parent = {}) const override;
  int columnCount(const QModelIndex& parent = {}) const override;
  QVariant data(const QModelIndex& index, int role) const override;
  bool setData(const QModelIndex& index, const QVariant& value, int role) override;
  Qt::ItemFlags flags(const QModelIndex& index) const override;
  QVariant headerData(int section, Qt::Orientation orientation, int role) const override;

  // "12,345 tetrahedra, 2,775 vertices" or "933 x 1139 image".
  static QString counts_text(const Item& item);
  static QString kind_text(const Item& item);

 signals:
  void item_added(amesh::app::ItemId id);
  void item_removed(amesh::app::ItemId id);
  void item_changed(amesh::app::ItemId id);

 private:
  std::vector<ItemId> children(ItemId parent) const;
  int row_of(ItemId id) const;
  std::vector<Item> items_;  // in insertion order
  ItemId next_id_ = 1;
  QUndoStack undo_;
};

}  // namespace amesh::app
