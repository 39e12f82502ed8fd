// The studio's document: a tree of immutable items (images, meshes, derived results) with an undo
// stack. Every change (adding, removing, renaming, showing, placing, the image-meshing parameters
// of an image item) is one undo command of app/commands.h, so Edit > Undo reverts it; the raw
// mutators are reachable from those commands only.
#pragma once

#include <QAbstractItemModel>
#include <QString>
#include <QUndoStack>

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <optional>
#include <vector>

#include "core/evaluation.h"
#include "core/quality.h"
#include "core/image/image.h"
#include "core/image/image_mesher.h"
#include "core/mesh.h"
#include "core/volume/volume.h"
#include "core/transform.h"

namespace amesh::app {

using ItemId = std::uint64_t;

enum class ItemKind { Image, Mesh, Volume };

// The per-cell evaluation of a mesh item (shape, angles, classes) and its angle histogram:
// computed with the job that made the mesh (off the GUI thread), immutable like the mesh.
struct MeshEvaluation {
  CellEvaluation cells;
  Histogram angles;
  std::shared_ptr<const std::vector<Index>> neighbours;  // tetrahedra: cell_neighbours, for the view's faces
};
// Null for meshes the quality view does not cover (points, segments, tetrahedra in 2D).
std::shared_ptr<const MeshEvaluation> evaluate_mesh(const Mesh& mesh, Progress* progress = nullptr);

struct Item {
  ItemId id = 0;
  ItemId parent = 0;  // 0: top level
  ItemKind kind = ItemKind::Mesh;
  QString name;
  QString source;  // file it came from, or how it was made
  bool visible = true;
  std::shared_ptr<const Mesh> mesh;                  // mesh items
  std::shared_ptr<const MeshEvaluation> evaluation;  // mesh items: may be null (computed on demand)
  std::shared_ptr<const image::Image> image;         // image items
  std::shared_ptr<const volume::Volume> volume;      // volume items (3D images)
  image::ImageMeshParams params;                     // image items: the image-meshing parameters
  Transform transform;                               // where the layer is drawn (the mesh's points are untouched)
  bool derived = false;                              // made in the studio (not read from a file): lost unless exported
  std::map<Index, std::string> region_names;         // the legend's labels of region ids (a hull's region pairs)
};

class Document : public QAbstractItemModel {
  Q_OBJECT
 public:
  explicit Document(QObject* parent = nullptr);

  QUndoStack* undo_stack() { return &undo_; }
  const std::vector<Item>& items() const { return items_; }
  const Item* find(ItemId id) const;
  std::size_t size() const { return items_.size(); }

  // The item is ticked visible (what the view shows; children are shown without their parent,
  // e.g. an image mesh without its image).
  bool shown(ItemId id) const;
  std::vector<ItemId> children(ItemId parent) const;

  // Undoable edits: each pushes one command of app/commands.h and returns at once.
  ItemId add_item(Item item, const QString& action = {});
  // Adds a mesh made from its parent that covers the parent where it is drawn (refined, remeshed,
  // collision-free: the same place, the same cells or fewer) and hides the parent, in one undo
  // step: otherwise the two z-fight or the new one is hidden inside the old.
  ItemId add_item_over_parent(Item item, const QString& action);
  void remove_item(ItemId id);  // with its children
  void rename_item(ItemId id, const QString& name);
  void set_visible(ItemId id, bool visible);
  ItemId duplicate_item(ItemId id);
  // Changes with the same `gesture` > 0 (one continuous slider drag) merge into one undo step;
  // gesture 0 is a step of its own.
  void set_params(ItemId id, const image::ImageMeshParams& params, int gesture = 0);
  void set_transform(ItemId id, const Transform& transform, int gesture = 0);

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
  void item_removed(amesh::app::ItemId id, amesh::app::ItemId parent);
  void item_changed(amesh::app::ItemId id);

 private:
  friend class DocumentCommand;
  // Raw, not undoable changes (DocumentCommand passes them on to the commands).
  ItemId next_id() { return next_id_++; }
  void insert_raw(const Item& item, std::size_t position);
  Item take_raw(ItemId id, std::size_t* position);
  void update_raw(const Item& item);
  int row_of(ItemId id) const;
  std::vector<Item> items_;  // in insertion order
  ItemId next_id_ = 1;
  QUndoStack undo_;
};

}  // namespace amesh::app
