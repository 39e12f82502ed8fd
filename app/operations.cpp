#include "app/operations.h"

#include <QFileInfo>
#include <QPointer>
#include <QRegularExpression>
#include <QStringList>

#include <algorithm>

#include "app/commands.h"
#include "core/engines/remesh.h"
#include "core/errors.h"
#include "core/io/image_io.h"
#include "core/io/volume_io.h"
#include "core/volume/volume_mesher.h"

namespace amesh::app {
namespace {

QString q(std::string_view s) { return QString::fromUtf8(s.data(), static_cast<int>(s.size())); }

bool is_mesh_path(const QString& path) {
  try {
    io::format_for_path(path.toStdString());
    return true;
  } catch (const Error&) {
    return false;
  }
}

}  // namespace

ExportTarget export_target(const QString& typed, std::optional<io::MeshFormat> selected) {
  ExportTarget t{typed, selected.value_or(io::MeshFormat::Vtu)};
  const QString suffix = QFileInfo(typed).suffix().toLower();
  if (suffix.isEmpty()) {
    t.path += q(io::format_info(t.format).extension);
    return t;
  }
  io::MeshFormat by_extension;
  try {
    by_extension = io::format_for_path(typed.toStdString());
  } catch (const Error&) {
    QStringList known;
    for (const auto& f : io::mesh_formats()) known << q(f.extension);
    known.removeDuplicates();
    throw InvalidArgumentError(QStringLiteral("%1: the extension .%2 is not a mesh format this program writes (%3)")
                                   .arg(typed, suffix, known.join(' '))
                                   .toStdString());
  }
  // The selected filter decides between the variants that share an extension.
  const bool same_extension = selected && QString(q(io::format_info(*selected).extension)).toLower() == "." + suffix;
  t.format = same_extension ? *selected : by_extension;
  return t;
}

QString file_name_for(const QString& item_name) {
  QString s = item_name;
  // File extensions inside the name ("tux.png mesh") go; every run of other characters becomes _.
  s.replace(QRegularExpression(QStringLiteral("\\.[A-Za-z][A-Za-z0-9]{0,4}(?=\\s|$|\\))")), QString());
  s.replace(QRegularExpression(QStringLiteral("[^A-Za-z0-9_-]+")), QStringLiteral("_"));
  s.replace(QRegularExpression(QStringLiteral("_+")), QStringLiteral("_"));
  while (s.startsWith('_')) s.remove(0, 1);
  while (s.endsWith('_')) s.chop(1);
  return s.isEmpty() ? QStringLiteral("mesh") : s.left(120);
}

HullOptions hull_options(HullSelection selection) {
  HullOptions o;
  o.boundary = selection != HullSelection::Interfaces;
  o.interfaces = selection != HullSelection::Boundary;
  return o;
}

HullPairs hull_pairs(const Mesh& h) {
  HullPairs out;
  const Attribute* across = h.find_cell_attribute("neighbour_region");
  std::vector<std::pair<Index, Index>> key(h.cell_count());
  for (std::size_t c = 0; c < h.cell_count(); ++c) {
    const Index a = h.has_regions() ? h.regions[c] : 0;
    const Index b = across ? static_cast<Index>(across->values[c]) : -1;
    key[c] = b < 0 ? std::pair<Index, Index>{a, -1} : std::pair<Index, Index>{std::min(a, b), std::max(a, b)};
  }
  out.pairs = key;
  std::sort(out.pairs.begin(), out.pairs.end());
  out.pairs.erase(std::unique(out.pairs.begin(), out.pairs.end()), out.pairs.end());
  out.counts.assign(out.pairs.size(), 0);
  for (const auto& k : key)
    ++out.counts[static_cast<std::size_t>(std::lower_bound(out.pairs.begin(), out.pairs.end(), k) - out.pairs.begin())];
  return out;
}

void relabel_by_pair(Mesh& h, const HullPairs& pairs) {
  const Attribute* across = h.find_cell_attribute("neighbour_region");
  std::vector<Index> labels(h.cell_count());
  for (std::size_t c = 0; c < h.cell_count(); ++c) {
    const Index a = h.has_regions() ? h.regions[c] : 0;
    const Index b = across ? static_cast<Index>(across->values[c]) : -1;
    const auto k = b < 0 ? std::pair<Index, Index>{a, -1} : std::pair<Index, Index>{std::min(a, b), std::max(a, b)};
    labels[c] = static_cast<Index>(std::lower_bound(pairs.pairs.begin(), pairs.pairs.end(), k) - pairs.pairs.begin());
  }
  h.regions = std::move(labels);
}

Operations::Operations(Document* document, JobRunner* jobs, QObject* parent)
    : QObject(parent), doc_(document), jobs_(jobs) {}

QString Operations::distinct_name(const QString& name) const {
  auto taken = [this](const QString& n) {
    return std::any_of(doc_->items().begin(), doc_->items().end(), [&n](const Item& i) { return i.name == n; });
  };
  if (!taken(name)) return name;
  for (int k = 2;; ++k)
    if (const QString numbered = QStringLiteral("%1 #%2").arg(name).arg(k); !taken(numbered)) return numbered;
}

bool Operations::start(const QString& title, JobRunner::Work work) {
  if (jobs_->start(title, std::move(work))) return true;
  emit error(title, QStringLiteral("Another job is running (%1); cancel it or wait.").arg(jobs_->title()));
  return false;
}

namespace {

// A file read into a new item: a mesh (with its evaluation) or an image (with the meshing defaults).
Item read_item(const QString& path, const image::ImageMeshParams& defaults, Progress& progress) {
  const std::string file = path.toStdString();
  Item item;
  item.name = QFileInfo(path).fileName();
  item.source = QFileInfo(path).absoluteFilePath();
  if (io::is_volume_path(file)) {
    item.kind = ItemKind::Volume;
    progress.stage("reading " + item.name.toStdString());
    item.volume = std::make_shared<const volume::Volume>(io::read_volume(file));
  } else if (is_mesh_path(path)) {
    item.kind = ItemKind::Mesh;
    Progress read = progress.part(0.0, 0.6);
    auto m = std::make_shared<const Mesh>(io::read_mesh(file, std::nullopt, &read));
    Progress evaluate = progress.part(0.6, 1.0);
    item.evaluation = evaluate_mesh(*m, &evaluate);
    item.mesh = std::move(m);
  } else {
    item.kind = ItemKind::Image;
    progress.stage("reading " + item.name.toStdString());
    item.image = std::make_shared<const image::Image>(io::read_image(file));
    item.params = defaults;
  }
  return item;
}

}  // namespace

bool Operations::open_file(const QString& path) {
  const image::ImageMeshParams defaults = image_defaults;
  return start("Opening " + QFileInfo(path).fileName(), [this, path, defaults](Progress& progress) -> JobRunner::Apply {
    Item item = read_item(path, defaults, progress);
    return [this, item, path] {
      const ItemId id = doc_->add_item(item, "Open " + item.name);
      emit opened(path, id);
    };
  });
}

bool Operations::open_files(const QStringList& paths) {
  if (paths.size() == 1) return open_file(paths.front());
  if (paths.isEmpty()) return false;
  const image::ImageMeshParams defaults = image_defaults;
  return start(QStringLiteral("Opening %1 files").arg(paths.size()),
               [this, paths, defaults](Progress& progress) -> JobRunner::Apply {
                 std::vector<std::pair<QString, Item>> read;
                 QStringList failed;
                 for (qsizetype k = 0; k < paths.size(); ++k) {
                   Progress part = progress.part(static_cast<double>(k) / static_cast<double>(paths.size()),
                                                 static_cast<double>(k + 1) / static_cast<double>(paths.size()));
                   try {
                     read.emplace_back(paths[k], read_item(paths[k], defaults, part));
                   } catch (const Cancelled&) {
                     throw;
                   } catch (const std::exception& e) {
                     failed << QString::fromUtf8(e.what());
                   }
                 }
                 return [this, read, failed] {
                   for (const auto& [path, item] : read) {
                     const ItemId id = doc_->add_item(item, "Open " + item.name);
                     emit opened(path, id);
                   }
                   if (!failed.isEmpty()) emit error("Open", failed.join('\n'));
                 };
               });
}

bool Operations::extract_hull(ItemId id, HullSelection selection) {
  const Item* item = doc_->find(id);
  if (!item || !item->mesh) {
    emit error("Extract hull", "Select a mesh item first.");
    return false;
  }
  if (item->mesh->cell_dimension < 1) {
    emit error("Extract hull", item->name + ": a mesh of points has no hull.");
    return false;
  }
  auto mesh = item->mesh;
  const QString name = item->name;
  const HullOptions options = hull_options(selection);
  const QString what = selection == HullSelection::Boundary     ? "hull"
                       : selection == HullSelection::Interfaces ? "region interfaces"
                                                                : "hull and interfaces";
  return start(
      "Extracting the " + what + " of " + name,
      [this, mesh, id, name, options, what](Progress& progress) -> JobRunner::Apply {
        progress.stage("finding the faces");
        Mesh found = hull(*mesh, options);
        if (found.cell_count() == 0) {
          throw InvalidMeshError(name.toStdString() +
                                 (options.interfaces && !options.boundary
                                      ? ": no faces lie between two regions (it has " +
                                            std::string(mesh->has_regions() ? "one region" : "no regions") + ")"
                                      : ": the mesh is closed, it has no boundary faces"));
        }
        progress.check();
        progress.set(0.7);
        progress.stage("measuring the hull");
        const HullReport report = hull_report(*mesh, found, options);
        const HullPairs pairs = hull_pairs(found);
        if (options.interfaces) relabel_by_pair(found, pairs);
        auto faces = std::make_shared<const Mesh>(std::move(found));
        Progress evaluate = progress.part(0.8, 1.0);
        auto evaluation = evaluate_mesh(*faces, &evaluate);
        const bool relabelled = options.interfaces;
        return [this, faces, evaluation, id, name, what, report, pairs, relabelled] {
          Item h;
          h.kind = ItemKind::Mesh;
          h.parent = doc_->find(id) ? id : 0;
          h.name = what + " of " + name;
          h.source = "faces of " + name;
          h.mesh = faces;
          h.evaluation = evaluation;
          h.derived = true;
          // Relabelled faces carry the index of their region pair: the legend names the pair.
          if (relabelled)
            for (std::size_t k = 0; k < pairs.pairs.size(); ++k) {
              const auto [a, b] = pairs.pairs[k];
              h.region_names[static_cast<Index>(k)] =
                  b < 0 ? std::to_string(a) + " | outside" : std::to_string(a) + " | " + std::to_string(b);
            }
          const ItemId hull_id = doc_->add_item(h, "Extract " + what + " of " + name);
          emit hull_extracted(id, hull_id, report, pairs);
        };
      });
}

bool Operations::remesh(ItemId id, const std::string& engine_name, const engines::MeshRequest& request) {
  const Item* item = doc_->find(id);
  if (!item || !item->mesh) {
    emit error("Remesh", "Select a tetrahedral mesh, a closed surface or a triangle mesh in the plane first.");
    return false;
  }
  auto mesh = item->mesh;
  const QString name = item->name;
  return start(QStringLiteral("Remeshing %1 with %2").arg(name, q(engine_name)),
               [this, mesh, request, engine_name, id, name](Progress& progress) -> JobRunner::Apply {
                 Progress engine = progress.part(0.0, 0.9);
                 auto result = std::make_shared<engines::MeshResult>(
                     engines::remesh(*mesh, request, engine_name, name.toStdString(), nullptr, &engine));
                 Progress evaluate = progress.part(0.9, 1.0);
                 auto evaluation = evaluate_mesh(result->mesh, &evaluate);
                 return [this, result, evaluation, id, name, engine_name] {
                   Item r;
                   r.kind = ItemKind::Mesh;
                   r.parent = doc_->find(id) ? id : 0;
                   r.name = QStringLiteral("%1 remeshed (%2)").arg(name, q(engine_name));
                   r.source = QString::fromStdString(result->report.engine + ": " + result->report.options);
                   QStringList warnings;
                   for (const std::string& w : result->report.warnings) warnings << QString::fromStdString(w);
                   if (!warnings.isEmpty()) r.source += "\nwarnings: " + warnings.join("; ");
                   r.mesh = std::make_shared<const Mesh>(std::move(result->mesh));
                   r.evaluation = evaluation;
                   r.derived = true;
                   doc_->add_item_over_parent(r, "Remesh " + name);
                   emit engine_warnings(warnings.join("; "));
                 };
               });
}

bool Operations::compare_engines(ItemId id, const engines::CompareRequest& request) {
  const Item* item = doc_->find(id);
  if (!item || !item->mesh) {
    emit error("Compare engines", "Select a tetrahedral mesh or a closed surface first.");
    return false;
  }
  auto mesh = item->mesh;
  const QString name = item->name;
  return start(
      QStringLiteral("Comparing engines on %1").arg(name),
      [this, mesh, request, id, name](Progress& progress) -> JobRunner::Apply {
        Progress meshing = progress.part(0.0, 0.9);
        auto rows = std::make_shared<std::vector<engines::EngineRow>>(engines::compare_engines(
            mesh.get(), nullptr, request, name.toStdString(), progress.cancel_flag(), &meshing));
        std::vector<std::shared_ptr<const MeshEvaluation>> evaluations;
        for (std::size_t k = 0; k < rows->size(); ++k) {
          Progress evaluate = progress.part(0.9 + 0.1 * static_cast<double>(k) / static_cast<double>(rows->size()),
                                            0.9 + 0.1 * static_cast<double>(k + 1) / static_cast<double>(rows->size()));
          evaluations.push_back((*rows)[k].mesh ? evaluate_mesh(*(*rows)[k].mesh, &evaluate) : nullptr);
        }
        return [this, rows, evaluations, id, name] {
          std::vector<ItemId> items(rows->size(), 0);
          const bool any = std::any_of(rows->begin(), rows->end(), [](const auto& r) { return r.mesh != nullptr; });
          if (any) doc_->undo_stack()->beginMacro("Compare engines on " + name);  // (no empty step)
          bool first = true;
          for (std::size_t k = 0; k < rows->size(); ++k) {
            const engines::EngineRow& row = (*rows)[k];
            if (!row.mesh) continue;
            Item r;
            r.kind = ItemKind::Mesh;
            r.parent = doc_->find(id) ? id : 0;
            r.name = QStringLiteral("%1 (%2)").arg(name, q(row.engine));
            r.source = q(row.report.engine + ": " + row.report.options);
            r.mesh = row.mesh;
            r.evaluation = evaluations[k];
            r.derived = true;
            if (first) {
              items[k] = doc_->add_item_over_parent(r, "Compare engines on " + name);
            } else {
              r.visible = false;  // the results coincide: one is shown, tick the others
              items[k] = doc_->add_item(r, "Compare engines on " + name);
            }
            first = false;
          }
          if (any) doc_->undo_stack()->endMacro();
          emit engines_compared(id, rows, items);
        };
      });
}

bool Operations::create_volume_mesh(ItemId volume_id, const volume::VolumeMeshParams& params) {
  const Item* item = doc_->find(volume_id);
  if (!item || item->kind != ItemKind::Volume || !item->volume) {
    emit error("Create mesh", "Select a 3D image first (File > Open Mesh... takes .inr, .nii, .mha, .nrrd).");
    return false;
  }
  auto image = item->volume;
  const QString name = item->name;
  return start("Meshing the 3D image " + name,
               [this, image, params, volume_id, name](Progress& progress) -> JobRunner::Apply {
                 Progress meshing = progress.part(0.0, 0.95);
                 auto result = std::make_shared<volume::VolumeMeshResult>(
                     volume::mesh_volume(*image, params, progress.cancel_flag(), &meshing));
                 Progress evaluate = progress.part(0.95, 1.0);
                 auto evaluation = evaluate_mesh(result->mesh, &evaluate);
                 return [this, result, evaluation, volume_id, name, params] {
                   if (!doc_->find(volume_id)) return;
                   Item mesh;
                   mesh.kind = ItemKind::Mesh;
                   mesh.parent = volume_id;
                   mesh.name = distinct_name(QStringLiteral("%1 mesh (%2)").arg(name, q(result->report.method)));
                   mesh.source = QStringLiteral("volume meshing of %1: %2").arg(name, q(result->report.options));
                   mesh.mesh = std::make_shared<const Mesh>(std::move(result->mesh));
                   mesh.evaluation = evaluation;
                   mesh.derived = true;
                   const ItemId id = doc_->add_item(mesh, "Mesh " + name);
                   auto report = std::make_shared<const volume::VolumeMeshReport>(std::move(result->report));
                   emit volume_meshed(volume_id, id, report);
                   QStringList warnings;
                   for (const std::string& w : report->warnings) warnings << q(w);
                   emit engine_warnings(warnings.join('\n'));
                 };
               });
}

bool Operations::create_image_mesh(ItemId image_id) {
  const Item* item = doc_->find(image_id);
  if (!item || item->kind != ItemKind::Image || !item->image) {
    emit error("Create mesh", "Select an image first (File > Open Image...).");
    return false;
  }
  const image::ImageMeshParams params = item->params;
  auto picture = item->image;
  const QString name = item->name;
  return start(
      "Image meshing " + name, [this, picture, params, image_id, name](Progress& progress) -> JobRunner::Apply {
        Progress meshing = progress.part(0.0, 0.95);
        auto result = std::make_shared<image::ImageMeshResult>(image::mesh_image(*picture, params, nullptr, &meshing));
        Progress evaluate = progress.part(0.95, 1.0);
        auto evaluation = evaluate_mesh(result->mesh, &evaluate);
        return [this, result, evaluation, image_id, name, params] {
          if (!doc_->find(image_id)) return;
          Item mesh;
          mesh.kind = ItemKind::Mesh;
          mesh.parent = image_id;
          if (params.strategy == image::Strategy::Error) {
            // (Under quality bounds the budget is an upper bound: the name gives the count made.)
            const QString target = params.vertices ? QStringLiteral("budget %1 vertices").arg(params.vertices)
                                                   : QStringLiteral("%1 dB").arg(params.psnr_db);
            mesh.name = params.vertices ? QStringLiteral("%1 mesh (%2 vertices").arg(name).arg(result->report.vertices)
                                        : QStringLiteral("%1 mesh (%2").arg(name, target);
            mesh.source = QStringLiteral("image meshing of %1: error-driven, %2, %3 colours, %4")
                              .arg(name, target, q(image::vertex_colours_name(result->report.colours)),
                                   q(image::fill_mode_name(params.remesh.mode)));
          } else {
            mesh.name = QStringLiteral("%1 mesh (%2 %").arg(name).arg(params.threshold_percent);
            mesh.source = QStringLiteral("image meshing of %1: threshold %2 %, thinning %3, %4")
                              .arg(name)
                              .arg(params.threshold_percent)
                              .arg(params.thinning_iterations)
                              .arg(q(image::fill_mode_name(params.remesh.mode)));
          }
          // The settings that tell meshes of one image apart (issue 27: two were both "shapes.png
          // mesh (4 %)"), then a number when that is not enough.
          if (params.remesh.mode != image::FillMode::Fill)
            mesh.name += QStringLiteral(", %1").arg(q(image::fill_mode_name(params.remesh.mode)));
          if (params.remesh.min_angle > 0) mesh.name += QStringLiteral(", %1°").arg(params.remesh.min_angle);
          if (params.remesh.max_area > 0) mesh.name += QStringLiteral(", area <= %1").arg(params.remesh.max_area);
          mesh.name = distinct_name(mesh.name + ")");
          mesh.mesh = std::make_shared<const Mesh>(std::move(result->mesh));
          mesh.evaluation = evaluation;
          mesh.derived = true;
          doc_->add_item(std::move(mesh), "Create image mesh");
          emit image_meshed(image_id, result->report);
          QStringList warnings;
          for (const std::string& w : result->report.warnings) warnings << QString::fromStdString(w);
          emit engine_warnings(warnings.join("; "));
        };
      });
}

bool Operations::refine_mesh(ItemId id, const refine::RefineParams& params, std::shared_ptr<const Mesh> from,
                             bool add_result) {
  const Item* item = doc_->find(id);
  if (!item || !item->mesh) {
    emit error("Refine", "Select a triangle or tetrahedral mesh first.");
    return false;
  }
  const Mesh& m = from ? *from : *item->mesh;
  if (!((m.dimension == 2 && m.cell_dimension == 2) || (m.dimension == 3 && m.cell_dimension == 3))) {
    emit error("Refine",
               item->name +
                   QStringLiteral(": refinement needs triangles in the plane or tetrahedra (this mesh has %1 in R^%2).")
                       .arg(q(std::string(cell_kind_plural(m.cell_dimension))))
                       .arg(m.dimension));
    return false;
  }
  auto mesh = from ? from : item->mesh;
  const QString name = item->name;
  refine::RefineParams p = params;
  return start(QStringLiteral("Refining %1").arg(name),
               [this, mesh, p, id, name, add_result](Progress& progress) mutable -> JobRunner::Apply {
                 // Iterations go to the GUI thread as they finish (queued: this runs on the worker).
                 QPointer<Operations> self(this);
                 p.on_iteration = [self, id](const refine::Iteration& row, std::shared_ptr<const Mesh> snapshot) {
                   if (!self) return;
                   QMetaObject::invokeMethod(
                       self,
                       [self, id, row, snapshot] {
                         if (self) emit self->refine_iteration(id, row, snapshot);
                       },
                       Qt::QueuedConnection);
                 };
                 Progress work = progress.part(0.0, 0.95);
                 auto result =
                     std::make_shared<refine::RefineResult>(refine::refine(*mesh, p, &work, name.toStdString()));
                 std::shared_ptr<const MeshEvaluation> evaluation;
                 if (result->changed && add_result) {
                   Progress evaluate = progress.part(0.95, 1.0);
                   evaluation = evaluate_mesh(result->mesh, &evaluate);
                 }
                 return [this, result, evaluation, id, name, add_result, p] {
                   ItemId added = 0;
                   if (result->changed && add_result && doc_->find(id)) {
                     Item r;
                     r.kind = ItemKind::Mesh;
                     r.parent = id;
                     r.name = QStringLiteral("%1 refined").arg(name);
                     r.source = QStringLiteral("refine (%1, boundary %2): %3 iterations, %4")
                                    .arg(q(std::string(refine::strategy_name(p.strategy))),
                                         q(std::string(refine::boundary_policy_name(p.boundary))))
                                    .arg(result->history.size() - 1)
                                    .arg(q(result->reason));
                     r.mesh = std::make_shared<const Mesh>(result->mesh);
                     r.evaluation = evaluation;
                     r.transform = doc_->find(id)->transform;
                     r.derived = true;
                     added = doc_->add_item_over_parent(r, "Refine " + name);
                   }
                   if (!result->changed) emit message(name + ": " + q(result->reason));
                   emit refined(id, result, added);
                 };
               });
}

bool Operations::create_collision_free(ItemId a, const collision::StepResult& result, const QString& name,
                                       const QString& source, ItemId b, const Transform& b_in_a) {
  const Item* ia = doc_->find(a);
  const Item* ib = b ? doc_->find(b) : nullptr;
  if (!ia || !ia->mesh || (b && (!ib || !ib->mesh))) return false;
  auto mesh_a = ia->mesh;
  auto mesh_b = ib ? ib->mesh : nullptr;
  auto tags = std::make_shared<const collision::StepResult>(result);
  return start("Collision-free " + name,
               [this, mesh_a, mesh_b, tags, b_in_a, a, name, source](Progress& progress) -> JobRunner::Apply {
                 progress.stage("removing the colliding cells");
                 Mesh free = collision::collision_free(*mesh_a, *tags);
                 progress.check();
                 if (mesh_b) {
                   progress.stage("merging with B");
                   free = collision::merge_with(free, *mesh_b, b_in_a);
                 }
                 auto made = std::make_shared<const Mesh>(std::move(free));
                 return [this, a, made, name, source] {
                   if (doc_->find(a)) add_derived_mesh(a, made, name, source);
                 };
               });
}

void Operations::export_mesh(ItemId id, const ExportTarget& target, const std::vector<Attribute>& extra) {
  const Item* item = doc_->find(id);
  if (!item || !item->mesh) throw InvalidArgumentError("select a mesh item to export");
  const Mesh* out = item->mesh.get();
  Mesh copy;
  if (!extra.empty()) {
    copy = *item->mesh;
    for (const Attribute& a : extra) copy.set_cell_attribute(a);
    out = &copy;
  }
  io::write_mesh(*out, target.path.toStdString(), target.format);
  if (std::find(saved_.begin(), saved_.end(), id) == saved_.end()) saved_.push_back(id);
}

std::vector<ItemId> Operations::unsaved_items() const {
  std::vector<ItemId> out;
  for (const Item& item : doc_->items())
    if (item.derived && std::find(saved_.begin(), saved_.end(), item.id) == saved_.end()) out.push_back(item.id);
  return out;
}

void Operations::set_image_params(ItemId id, const image::ImageMeshParams& params, int gesture) {
  doc_->set_params(id, params, gesture);
}
void Operations::set_transform(ItemId id, const Transform& transform, int gesture) {
  doc_->set_transform(id, transform, gesture);
}
void Operations::rename(ItemId id, const QString& name) { doc_->rename_item(id, name); }
ItemId Operations::duplicate(ItemId id) { return doc_->duplicate_item(id); }

ItemId Operations::add_derived_mesh(ItemId parent, std::shared_ptr<const Mesh> mesh, const QString& name,
                                    const QString& source) {
  const Item* p = doc_->find(parent);
  if (!p || !mesh) return 0;
  Item item;
  item.kind = ItemKind::Mesh;
  item.parent = parent;
  item.name = name;
  item.source = source;
  item.mesh = std::move(mesh);
  item.transform = p->transform;
  item.derived = true;
  return doc_->add_item_over_parent(item, "Add " + name);
}
void Operations::remove(ItemId id) { doc_->remove_item(id); }
void Operations::set_visible(ItemId id, bool visible) { doc_->set_visible(id, visible); }

}  // namespace amesh::app
