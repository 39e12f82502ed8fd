// The studio's user actions as functions: each builds its job (run by JobRunner with progress and
// Cancel) and the undo command that applies its result, or changes the document at once. Menus,
// panels, the scripted command-line options of amesh-studio and the GUI tests all call these,
// never a widget.
#pragma once

#include <QObject>
#include <QString>

#include <optional>
#include <string>
#include <vector>

#include "app/document.h"
#include "app/jobs.h"
#include "core/collision/collision.h"
#include "core/engines/compare.h"
#include "core/engines/mesher.h"
#include "core/hull.h"
#include "core/volume/volume_mesher.h"
#include "core/image/image_mesher.h"
#include "core/io/mesh_io.h"
#include "core/refine/refine.h"

namespace amesh::app {

// Where Export Mesh As writes and in which format: the extension typed chooses the format; a
// name without an extension gets the selected filter's; an unknown extension is an error
// (InvalidArgumentError naming the known ones). `selected` is the format of the dialog's filter,
// used when the typed extension is its own (.msh: 2.2 or 4.1, .vtk, .stl, .ply: ASCII or binary).
struct ExportTarget {
  QString path;
  io::MeshFormat format;
};
ExportTarget export_target(const QString& typed, std::optional<io::MeshFormat> selected);

// A file name for an item: "tux.png mesh (21 %)" -> "tux_mesh_21".
QString file_name_for(const QString& item_name);

// The hull panel's choice.
enum class HullSelection { Boundary, Interfaces, Both };
HullOptions hull_options(HullSelection selection);

// The region pairs of a hull's faces: pair k = (region, region across; -1 on the boundary),
// sorted, with its face count. relabel_by_pair sets every face's region to its pair's index, so
// that colouring by region colours the faces by pair (palette colour k = pair k).
struct HullPairs {
  std::vector<std::pair<Index, Index>> pairs;
  std::vector<std::size_t> counts;
};
HullPairs hull_pairs(const Mesh& hull);
void relabel_by_pair(Mesh& hull, const HullPairs& pairs);

class Operations : public QObject {
  Q_OBJECT
 public:
  Operations(Document* document, JobRunner* jobs, QObject* parent = nullptr);

  // Jobs. Each returns false when it cannot start (another job runs, nothing to work on); the
  // reason goes to `error`. Failures of the job go to JobRunner::failed and change nothing.
  bool open_file(const QString& path);
  // Several files in one job, in order; each becomes an item (one undo step each). A file that
  // cannot be read is reported by name and the others are still opened.
  bool open_files(const QStringList& paths);
  bool extract_hull(ItemId id, HullSelection selection = HullSelection::Boundary);
  bool remesh(ItemId id, const std::string& engine, const engines::MeshRequest& request);
  // Meshes the item with every engine of the request (core/engines/compare.h); each mesh made goes
  // under the item (the first shown over it, the others hidden: they coincide), all in one undo
  // step; `engines_compared` carries the rows and the items (0 where the engine made none).
  bool compare_engines(ItemId id, const engines::CompareRequest& request);
  bool create_image_mesh(ItemId image);
  // Meshes the 3D image of `volume` (core/volume/volume_mesher.h); the mesh goes under it (its
  // regions the labels), `volume_meshed` carries the report.
  bool create_volume_mesh(ItemId volume, const volume::VolumeMeshParams& params);
  // Refines the mesh of `id` (or `from`, a mesh derived from it, e.g. a previous refinement's
  // last iteration): iterations stream as refine_iteration; at the end `refined` carries the
  // result. With `add_result` a changed result is added under `id` (one undo step); an unchanged
  // one adds nothing and says why.
  bool refine_mesh(ItemId id, const refine::RefineParams& params, std::shared_ptr<const Mesh> from = nullptr,
                   bool add_result = true);
  // Adds A (`a`) without the cells `result` tags, under A; with `b` and `b_in_a` (B's placement in
  // A's coordinates) merged with B's cells. The collision-free mesh is made in the job.
  bool create_collision_free(ItemId a, const collision::StepResult& result, const QString& name, const QString& source,
                             ItemId b = 0, const Transform& b_in_a = Transform::identity());
  // Writes the mesh of `id` (with `extra` cell attributes, e.g. the quality) in `format`; throws
  // amesh::Error. Marks the item as saved.
  void export_mesh(ItemId id, const ExportTarget& target, const std::vector<Attribute>& extra = {});

  // Immediate, undoable changes.
  void set_image_params(ItemId id, const image::ImageMeshParams& params, int gesture = 0);
  void set_transform(ItemId id, const Transform& transform, int gesture = 0);
  void rename(ItemId id, const QString& name);
  ItemId duplicate(ItemId id);
  // Adds a mesh made from `parent` (e.g. the collision-free mesh) under it, placed like it; the
  // parent is hidden in the same undo step (Document::add_item_over_parent).
  ItemId add_derived_mesh(ItemId parent, std::shared_ptr<const Mesh> mesh, const QString& name, const QString& source);
  void remove(ItemId id);
  void set_visible(ItemId id, bool visible);

  // Items made in the studio that were not exported since (what closing would lose).
  std::vector<ItemId> unsaved_items() const;

  // The image-meshing parameters a newly opened image starts with (the studio keeps them in its
  // settings).
  image::ImageMeshParams image_defaults;

  // `name`, or "name #2", "name #3", ... when an item of the document has it already.
  QString distinct_name(const QString& name) const;

 signals:
  void error(const QString& title, const QString& message);
  void message(const QString& text);
  void opened(const QString& path, amesh::app::ItemId id);
  void image_meshed(amesh::app::ItemId image, const amesh::image::ImageMeshReport& report);
  void volume_meshed(amesh::app::ItemId volume, amesh::app::ItemId mesh,
                     std::shared_ptr<const amesh::volume::VolumeMeshReport> report);
  void hull_extracted(amesh::app::ItemId source, amesh::app::ItemId hull, const amesh::HullReport& report,
                      const amesh::app::HullPairs& pairs);
  // One refinement iteration (on the GUI thread, while the job runs); mesh null for iteration 0.
  void refine_iteration(amesh::app::ItemId id, const amesh::refine::Iteration& row,
                        std::shared_ptr<const amesh::Mesh> mesh);
  // A refinement job ended: its result (the mesh is the best one seen), the item added (0: none).
  void refined(amesh::app::ItemId id, std::shared_ptr<const amesh::refine::RefineResult> result,
               amesh::app::ItemId added);
  void engines_compared(amesh::app::ItemId source, std::shared_ptr<const std::vector<amesh::engines::EngineRow>> rows,
                        const std::vector<amesh::app::ItemId>& items);
  // What the last finished engine job warned about (empty: nothing).
  void engine_warnings(const QString& warnings);

 private:
  bool start(const QString& title, JobRunner::Work work);
  Document* doc_;
  JobRunner* jobs_;
  std::vector<ItemId> saved_;
};

}  // namespace amesh::app
