#include "views/mesh_layer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

#include <vtkActor.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellPicker.h>
#include <vtkDataSetSurfaceFilter.h>
#include <vtkDoubleArray.h>
#include <vtkExtractGeometry.h>
#include <vtkIdList.h>
#include <vtkIdTypeArray.h>
#include <vtkIntArray.h>
#include <vtkLookupTable.h>
#include <vtkNew.h>
#include <vtkPlane.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>

#include "core/geometry.h"
#include "core/io/vtk_grid.h"
#include "core/topology.h"
#include "views/layer_support.h"

namespace amesh::views {
namespace {

// Adds the mesh's own colours (per vertex, else per cell) to `holder` as "color_rgba". True when
// the mesh has them.
bool add_image_colours(vtkUnstructuredGrid* holder, const Mesh& mesh) {
  if (const Attribute* a = mesh.find_vertex_attribute("color"); a && a->components >= 3) {
    holder->GetPointData()->AddArray(rgba_array(*a, "color_rgba"));
    return true;
  }
  if (const Attribute* c = mesh.find_cell_attribute("color"); c && c->components >= 3) {
    holder->GetCellData()->AddArray(rgba_array(*c, "color_rgba"));
    return true;
  }
  return false;
}

// An image mesh's triangles over ignored pixels (kIgnoredAttribute) get corners of their own in
// `faces` (a 2D mesh's faces, one per cell in order) whose "color_rgba" is kIgnoredAreaColour: drawn
// as background, not in colours interpolated from the kept area's outline to the image's corners.
// Other colourings are per cell and unaffected; picking reads "mesh_cell" and is unaffected.
void detach_ignored_triangles(vtkPolyData* faces, const Mesh& mesh) {
  const Attribute* ignored = mesh.find_cell_attribute(kIgnoredAttribute);
  if (!ignored || ignored->components != 1 || ignored->values.size() != mesh.cell_count() || mesh.cell_dimension != 2)
    return;
  vtkPointData* pd = faces->GetPointData();
  if (!pd->HasArray("color_rgba") || faces->GetNumberOfPolys() != static_cast<vtkIdType>(mesh.cell_count())) return;
  std::size_t corners = 0;
  for (std::size_t c = 0; c < mesh.cell_count(); ++c)
    if (ignored->values[c] != 0) corners += static_cast<std::size_t>(mesh.vertices_per_cell());
  if (corners == 0) return;
  vtkNew<vtkPoints> points;
  points->DeepCopy(faces->GetPoints());
  vtkNew<vtkPointData> data;
  data->CopyAllocate(pd, points->GetNumberOfPoints() + static_cast<vtkIdType>(corners));
  for (vtkIdType p = 0; p < points->GetNumberOfPoints(); ++p) data->CopyData(pd, p, p);
  vtkNew<vtkCellArray> polys;
  const int k = mesh.vertices_per_cell();
  std::vector<vtkIdType> ids(static_cast<std::size_t>(k));
  std::vector<vtkIdType> own;  // the detached corners
  own.reserve(corners);
  for (std::size_t c = 0; c < mesh.cell_count(); ++c) {
    const Index* v = mesh.cells.data() + c * static_cast<std::size_t>(k);
    for (int i = 0; i < k; ++i) {
      ids[static_cast<std::size_t>(i)] = v[i];
      if (ignored->values[c] == 0) continue;
      double x[3];
      points->GetPoint(v[i], x);
      const vtkIdType copy = points->InsertNextPoint(x);
      data->CopyData(pd, v[i], copy);
      ids[static_cast<std::size_t>(i)] = copy;
      own.push_back(copy);
    }
    polys->InsertNextCell(k, ids.data());
  }
  auto* colours = vtkUnsignedCharArray::SafeDownCast(data->GetArray("color_rgba"));
  if (colours) {
    const unsigned char rgba[4] = {static_cast<unsigned char>(std::lround(255 * kIgnoredAreaColour[0])),
                                   static_cast<unsigned char>(std::lround(255 * kIgnoredAreaColour[1])),
                                   static_cast<unsigned char>(std::lround(255 * kIgnoredAreaColour[2])), 255};
    for (vtkIdType p : own)
      for (int j = 0; j < colours->GetNumberOfComponents() && j < 4; ++j) colours->SetTypedComponent(p, j, rgba[j]);
  }
  faces->SetPoints(points);
  faces->GetPointData()->ShallowCopy(data);
  faces->SetPolys(polys);
}

// The source cells of `faces` (their "mesh_cell" array) as an id list.
vtkSmartPointer<vtkIdList> source_cells(vtkPolyData* faces) {
  auto ids = vtkSmartPointer<vtkIdList>::New();
  auto* ids_of_faces = vtkIdTypeArray::SafeDownCast(faces->GetCellData()->GetArray("mesh_cell"));
  ids->SetNumberOfIds(ids_of_faces->GetNumberOfTuples());
  for (vtkIdType f = 0; f < ids_of_faces->GetNumberOfTuples(); ++f) ids->SetId(f, ids_of_faces->GetValue(f));
  return ids;
}

vtkSmartPointer<vtkPolyDataMapper> make_mesh_mapper(vtkPolyData* boundary, const Mesh& mesh) {
  auto mapper = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper->SetInputData(boundary);
  mapper->SetResolveCoincidentTopologyToPolygonOffset();
  // A surface of a volume mesh (its hull, its interfaces) coincides with the volume's boundary
  // faces: drawn a little nearer, it wins the depth test instead of flickering against them.
  if (mesh.cell_dimension == mesh.dimension - 1 && mesh.cell_dimension >= 2)
    mapper->SetRelativeCoincidentTopologyPolygonOffsetParameters(-1.0, -2.0);
  return mapper;
}

vtkSmartPointer<vtkActor> make_mesh_actor(vtkPolyDataMapper* mapper, int dimension) {
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->SetColor(MeshLayer::kSolidColour[0], MeshLayer::kSolidColour[1], MeshLayer::kSolidColour[2]);
  actor->GetProperty()->SetEdgeColor(0.15, 0.17, 0.2);
  actor->GetProperty()->SetLineWidth(1.0f);
  actor->GetProperty()->EdgeVisibilityOn();
  if (dimension == 2) actor->GetProperty()->LightingOff();
  return actor;
}

// The actor of the highlighted cells `poly`, hidden; for a 2D mesh it is lifted just above the
// mesh (`width`: the mesh's extent along x).
vtkSmartPointer<vtkActor> make_highlight_actor(vtkPolyData* poly, int dimension, double width) {
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(poly);
  mapper->ScalarVisibilityOff();
  mapper->SetResolveCoincidentTopologyToPolygonOffset();
  auto actor = vtkSmartPointer<vtkActor>::New();
  actor->SetMapper(mapper);
  actor->GetProperty()->EdgeVisibilityOn();
  actor->GetProperty()->SetLineWidth(2.0f);
  if (dimension == 2) {
    actor->GetProperty()->LightingOff();
    actor->SetPosition(0, 0, 1e-3 * std::max(1.0, width));
  }
  actor->VisibilityOff();
  return actor;
}

vtkSmartPointer<vtkCellPicker> make_picker(vtkActor* mesh, vtkActor* highlight) {
  auto picker = vtkSmartPointer<vtkCellPicker>::New();
  picker->SetTolerance(0.0005);
  picker->PickFromListOn();
  picker->AddPickList(mesh);
  picker->AddPickList(highlight);
  return picker;
}

}  // namespace

MeshLayer::MeshLayer(std::shared_ptr<const Mesh> mesh, std::shared_ptr<const std::vector<Index>> neighbours)
    : mesh_(std::move(mesh)), neighbours_(std::move(neighbours)) {
  if (mesh_->cell_dimension == 3 && (!neighbours_ || neighbours_->size() != 4 * mesh_->cell_count()))
    neighbours_ = std::make_shared<const std::vector<Index>>(cell_neighbours(*mesh_));
  holder_ = io::mesh_to_grid(*mesh_, false);
  holder_->GetPoints()->GetBounds(bounds_.data());
  has_colours_ = add_image_colours(holder_, *mesh_);
  plane_ = vtkSmartPointer<vtkPlane>::New();
  clip_ = vtkSmartPointer<vtkExtractGeometry>::New();
  clip_->SetImplicitFunction(plane_);
  clip_->ExtractInsideOn();
  clip_->ExtractBoundaryCellsOn();
  // Clipped, VTK extracts the surface of the kept cells; unclipped, the boundary faces come from
  // the neighbours (a sweep over the cells instead of VTK's surface filter).
  surface_ = vtkSmartPointer<vtkDataSetSurfaceFilter>::New();
  surface_->SetInputConnection(clip_->GetOutputPort());
  boundary_ = outline(nullptr);
  boundary_source_ = source_cells(boundary_);
  boundary_->GetPointData()->ShallowCopy(holder_->GetPointData());
  detach_ignored_triangles(boundary_, *mesh_);
  for (int a = 0; a < holder_->GetCellData()->GetNumberOfArrays(); ++a) {
    const char* name = holder_->GetCellData()->GetArrayName(a);
    if (name) gather_to_boundary(name);
  }
  mapper_ = make_mesh_mapper(boundary_, *mesh_);
  actor_ = make_mesh_actor(mapper_, mesh_->dimension);

  highlight_poly_ = vtkSmartPointer<vtkPolyData>::New();
  highlight_actor_ = make_highlight_actor(highlight_poly_, mesh_->dimension, bounds()[1] - bounds()[0]);
  set_highlight_colour(kHighlightColour, kHighlightEdges);

  quality_lut_ = vtkSmartPointer<vtkLookupTable>::New();
  quality_lut_->SetNanColor(0.5, 0.5, 0.5, 1.0);
  class_lut_ = vtkSmartPointer<vtkLookupTable>::New();
  region_lut_ = vtkSmartPointer<vtkLookupTable>::New();
  legend_ = vtkSmartPointer<vtkScalarBarActor>::New();
  style_legend(legend_);
  legend_->VisibilityOff();
  picker_ = make_picker(actor_, highlight_actor_);
  build_region_lut(region_lut_, *mesh_);
  rebuild_colouring();
}

MeshLayer::~MeshLayer() = default;

void MeshLayer::add_to(vtkRenderer* renderer) {
  renderer->AddActor(actor_);
  renderer->AddActor(highlight_actor_);
  renderer->AddViewProp(legend_);
}

void MeshLayer::remove_from(vtkRenderer* renderer) {
  renderer->RemoveActor(actor_);
  renderer->RemoveActor(highlight_actor_);
  renderer->RemoveViewProp(legend_);
}

void MeshLayer::set_visible(bool visible) {
  if (visible == visible_ && actor_->GetVisibility() == (visible ? 1 : 0))
    return;  // Scene::sync calls this on every change
  visible_ = visible;
  actor_->SetVisibility(visible);
  highlight_actor_->SetVisibility(visible && drawn_highlight_ > 0);
  rebuild_colouring();
}

void MeshLayer::set_quality(const std::vector<double>& values, double lower, double upper, const std::string& title,
                            bool low_is_bad) {
  vtkNew<vtkDoubleArray> q;
  q->SetName("quality");
  q->SetNumberOfTuples(static_cast<vtkIdType>(values.size()));
  for (std::size_t i = 0; i < values.size(); ++i) {
    const double v = values[i];
    q->SetValue(static_cast<vtkIdType>(i), std::isfinite(v) ? v : std::numeric_limits<double>::quiet_NaN());
  }
  holder_->GetCellData()->RemoveArray("quality");
  holder_->GetCellData()->AddArray(q);
  if (grid_) {
    grid_->GetCellData()->RemoveArray("quality");
    grid_->GetCellData()->AddArray(q);
    grid_->Modified();
  }
  gather_to_boundary("quality");
  build_quality_lut(quality_lut_, lower, upper, low_is_bad);
  quality_title_ = title;
  has_quality_ = true;
  rebuild_colouring();
}

void MeshLayer::set_classes(const Classification& classification) {
  vtkNew<vtkIntArray> c;
  c->SetName("class");
  c->SetNumberOfTuples(static_cast<vtkIdType>(classification.classes.size()));
  for (std::size_t i = 0; i < classification.classes.size(); ++i)
    c->SetValue(static_cast<vtkIdType>(i), static_cast<int>(classification.classes[i]));
  holder_->GetCellData()->RemoveArray("class");
  holder_->GetCellData()->AddArray(c);
  if (grid_) {
    grid_->GetCellData()->RemoveArray("class");
    grid_->GetCellData()->AddArray(c);
    grid_->Modified();
  }
  gather_to_boundary("class");
  build_class_lut(class_lut_, classification.cell_dimension);
  has_classes_ = true;
  rebuild_colouring();
}

void MeshLayer::set_colouring(Colouring colouring) {
  colouring_ = colouring;
  rebuild_colouring();
}

void MeshLayer::set_region_names(const std::map<Index, std::string>& names) {
  region_lut_->ResetAnnotations();
  build_region_lut(region_lut_, *mesh_, names);
  rebuild_colouring();
}

void MeshLayer::set_region_colours(const std::map<Index, std::array<double, 3>>& colours) {
  for (const auto& [region, rgb] : colours) {
    const vtkIdType k = region_lut_->GetAnnotatedValueIndex(vtkVariant(static_cast<int>(region)));
    if (k >= 0) region_lut_->SetTableValue(k, rgb[0], rgb[1], rgb[2], 1.0);
  }
  region_lut_->Modified();
  rebuild_colouring();
}

bool MeshLayer::can_colour(Colouring c) const {
  switch (c) {
    case Colouring::Solid:
      return true;
    case Colouring::Quality:
      return has_quality_;
    case Colouring::Class:
      return has_classes_;
    case Colouring::ImageColour:
      return has_colours_;
    case Colouring::Region:
      return mesh_->has_regions();
  }
  return false;
}

void MeshLayer::rebuild_colouring() {
  const Colouring c = can_colour(colouring_) ? colouring_ : Colouring::Solid;
  mapper_->SetColorModeToMapScalars();
  legend_->VisibilityOff();
  switch (c) {
    case Colouring::Solid:
      mapper_->ScalarVisibilityOff();
      break;
    case Colouring::Quality:
      mapper_->ScalarVisibilityOn();
      mapper_->SetScalarModeToUseCellFieldData();
      mapper_->SelectColorArray("quality");
      mapper_->SetLookupTable(quality_lut_);
      mapper_->UseLookupTableScalarRangeOn();
      legend_->SetLookupTable(quality_lut_);
      legend_->SetTitle(quality_title_.c_str());
      legend_->SetDrawAnnotations(false);
      legend_->SetVisibility(visible_ && legend_allowed_);
      break;
    case Colouring::Class:
      mapper_->ScalarVisibilityOn();
      mapper_->SetScalarModeToUseCellFieldData();
      mapper_->SelectColorArray("class");
      mapper_->SetLookupTable(class_lut_);
      mapper_->UseLookupTableScalarRangeOn();
      legend_->SetLookupTable(class_lut_);
      legend_->SetTitle("class");
      legend_->SetDrawAnnotations(true);
      legend_->SetVisibility(visible_ && legend_allowed_);
      break;
    case Colouring::ImageColour:
      mapper_->ScalarVisibilityOn();
      mapper_->SetScalarMode(holder_->GetPointData()->HasArray("color_rgba") ? VTK_SCALAR_MODE_USE_POINT_FIELD_DATA
                                                                             : VTK_SCALAR_MODE_USE_CELL_FIELD_DATA);
      mapper_->SelectColorArray("color_rgba");
      mapper_->SetColorModeToDirectScalars();
      break;
    case Colouring::Region:
      mapper_->ScalarVisibilityOn();
      mapper_->SetScalarModeToUseCellFieldData();
      mapper_->SelectColorArray("region");
      mapper_->SetLookupTable(region_lut_);
      mapper_->UseLookupTableScalarRangeOn();
      legend_->SetLookupTable(region_lut_);
      legend_->SetTitle("region");
      legend_->SetDrawAnnotations(true);
      legend_->SetVisibility(visible_ && legend_allowed_);
      break;
  }
  mapper_->Modified();
}

void MeshLayer::set_edges(bool on) { actor_->GetProperty()->SetEdgeVisibility(on); }
bool MeshLayer::edges() const { return actor_->GetProperty()->GetEdgeVisibility() != 0; }
bool MeshLayer::wireframe() const { return actor_->GetProperty()->GetRepresentation() == VTK_WIREFRAME; }
void MeshLayer::set_point_size(double pixels) {
  actor_->GetProperty()->SetPointSize(static_cast<float>(std::clamp(pixels, 1.0, 50.0)));
}
double MeshLayer::point_size() const { return actor_->GetProperty()->GetPointSize(); }

void MeshLayer::set_wireframe(bool on) {
  if (on) {
    actor_->GetProperty()->SetRepresentationToWireframe();
  } else {
    actor_->GetProperty()->SetRepresentationToSurface();
  }
}

void MeshLayer::set_opacity(double opacity) {
  opacity_ = std::clamp(opacity, 0.0, 1.0);
  // With a highlight a 3D mesh is dimmed so that highlighted cells inside show through. A 2D
  // mesh is not: its highlighted cells are drawn above it, and a translucent mesh of fine
  // triangles renders as a grey, striped pattern in which an image mesh's colours are lost.
  const bool dim = !highlight_.empty() && mesh_->dimension == 3;
  actor_->GetProperty()->SetOpacity(dim ? std::min(opacity_, 0.18) : opacity_);
}

void MeshLayer::set_solid_colour(double r, double g, double b) { actor_->GetProperty()->SetColor(r, g, b); }

void MeshLayer::set_highlight_edges(bool on) {
  highlight_edges_ = on;
  highlight_actor_->GetProperty()->SetEdgeVisibility(!dots_ && highlight_edges_);
}

void MeshLayer::set_highlight_colour(const std::array<double, 3>& fill, const std::array<double, 3>& edges) {
  highlight_actor_->GetProperty()->SetColor(fill[0], fill[1], fill[2]);
  highlight_actor_->GetProperty()->SetEdgeColor(edges[0], edges[1], edges[2]);
}

void MeshLayer::set_highlight(const std::vector<Index>& cells) {
  highlight_ = cells;
  update_highlight_cells();
  set_opacity(opacity_);
}

bool MeshLayer::kept_by_clip(Index c) const {
  if (!clip_on_) return true;
  if (c < 0 || static_cast<std::size_t>(c) >= mesh_->cell_count()) return false;
  const int k = mesh_->vertices_per_cell(), d = mesh_->dimension;
  for (int i = 0; i < k; ++i) {
    const Index v =
        mesh_->cells[static_cast<std::size_t>(c) * static_cast<std::size_t>(k) + static_cast<std::size_t>(i)];
    const double x = clip_axis_ < d ? mesh_->points[static_cast<std::size_t>(v) * static_cast<std::size_t>(d) +
                                                    static_cast<std::size_t>(clip_axis_)]
                                    : 0.0;
    if (x <= clip_at_) return true;
  }
  return false;
}

void MeshLayer::update_highlight_cells() {
  // The clip keeps whole cells with a vertex on the negative side of the plane (vtkExtractGeometry
  // with boundary cells): the highlight keeps the same ones.
  std::vector<Index> kept;
  kept.reserve(highlight_.size());
  for (Index c : highlight_)
    if (c >= 0 && static_cast<std::size_t>(c) < mesh_->cell_count() && kept_by_clip(c)) kept.push_back(c);
  drawn_highlight_ = kept.size();
  dots_ = kept.size() > kDotsAbove;
  vtkSmartPointer<vtkPolyData> faces;
  if (dots_) {
    faces = vtkSmartPointer<vtkPolyData>::New();
    vtkNew<vtkPoints> centres;
    centres->SetNumberOfPoints(static_cast<vtkIdType>(kept.size()));
    vtkNew<vtkIdTypeArray> source;
    source->SetName("mesh_cell");
    source->SetNumberOfTuples(static_cast<vtkIdType>(kept.size()));
    for (std::size_t i = 0; i < kept.size(); ++i) {
      const auto c = cell_barycentre(*mesh_, static_cast<std::size_t>(kept[i]));
      centres->SetPoint(static_cast<vtkIdType>(i), c[0], c[1], mesh_->dimension == 3 ? c[2] : 0.0);
      source->SetValue(static_cast<vtkIdType>(i), kept[i]);
    }
    faces->SetPoints(centres);
    faces->SetVerts(one_vertex_per_point(static_cast<vtkIdType>(kept.size())));
    faces->GetCellData()->AddArray(source);
  } else {
    faces = outline(&kept);
  }
  highlight_actor_->GetProperty()->SetEdgeVisibility(!dots_ && highlight_edges_);
  highlight_actor_->GetProperty()->SetPointSize(dots_ ? 3.0f : 1.0f);
  highlight_poly_->ShallowCopy(faces);
  highlight_poly_->Modified();
  highlight_actor_->SetVisibility(visible_ && drawn_highlight_ > 0);
}

vtkSmartPointer<vtkPolyData> MeshLayer::outline(const std::vector<Index>* cells) {
  const int p = mesh_->cell_dimension, k = mesh_->vertices_per_cell();
  const std::size_t n = mesh_->cell_count();
  const Index* cv = mesh_->cells.data();
  vtkNew<vtkIdTypeArray> connectivity, offsets, source;
  source->SetName("mesh_cell");
  offsets->InsertNextValue(0);
  auto add = [&](const Index* ids, int count, std::size_t cell) {
    for (int i = 0; i < count; ++i) connectivity->InsertNextValue(ids[i]);
    offsets->InsertNextValue(connectivity->GetNumberOfTuples());
    source->InsertNextValue(static_cast<vtkIdType>(cell));
  };
  if (p == 3) {
    // Faces (opposite vertex i) whose neighbour is outside the set; the set's membership marks
    // live in in_set_ (all cells when `cells` is null).
    const std::vector<Index>& nb = *neighbours_;
    if (cells) {
      in_set_.assign(n, 0);
      for (Index c : *cells) in_set_[static_cast<std::size_t>(c)] = 1;
    }
    auto visit = [&](std::size_t c) {
      const Index* v = cv + 4 * c;
      for (int i = 0; i < 4; ++i) {
        const Index other = nb[4 * c + static_cast<std::size_t>(i)];
        if (other >= 0 && (!cells || in_set_[static_cast<std::size_t>(other)])) continue;
        // The face opposite vertex i, oriented outwards.
        static constexpr int face[4][3] = {{1, 2, 3}, {0, 3, 2}, {0, 1, 3}, {0, 2, 1}};
        const Index f[3] = {v[face[i][0]], v[face[i][1]], v[face[i][2]]};
        add(f, 3, c);
      }
    };
    if (cells) {
      for (Index c : *cells) visit(static_cast<std::size_t>(c));
    } else {
      for (std::size_t c = 0; c < n; ++c) visit(c);
    }
  } else if (cells) {
    for (Index c : *cells)
      add(cv + static_cast<std::size_t>(c) * static_cast<std::size_t>(k), k, static_cast<std::size_t>(c));
  } else {
    for (std::size_t c = 0; c < n; ++c) add(cv + c * static_cast<std::size_t>(k), k, c);
  }
  vtkNew<vtkCellArray> array;
  array->SetData(offsets, connectivity);
  auto poly = vtkSmartPointer<vtkPolyData>::New();
  poly->SetPoints(holder_->GetPoints());
  if (p >= 2) {
    poly->SetPolys(array);
  } else if (p == 1) {
    poly->SetLines(array);
  } else {
    poly->SetVerts(array);
  }
  poly->GetCellData()->AddArray(source);
  return poly;
}

vtkUnstructuredGrid* MeshLayer::grid() {
  if (!grid_) {
    grid_ = vtkSmartPointer<vtkUnstructuredGrid>::New();
    grid_->SetPoints(holder_->GetPoints());
    io::add_cells(grid_, *mesh_);
    grid_->GetPointData()->ShallowCopy(holder_->GetPointData());
    grid_->GetCellData()->ShallowCopy(holder_->GetCellData());
    const auto cells = static_cast<vtkIdType>(mesh_->cell_count());
    vtkNew<vtkIdTypeArray> ids;  // which cell of the mesh a clipped face came from
    ids->SetName("mesh_cell");
    ids->SetNumberOfTuples(cells);
    for (vtkIdType c = 0; c < cells; ++c) ids->SetValue(c, c);
    grid_->GetCellData()->AddArray(ids);
  }
  return grid_;
}

void MeshLayer::gather_to_boundary(const char* name) {
  vtkDataArray* from = holder_->GetCellData()->GetArray(name);
  if (!from || !boundary_ || !boundary_source_) return;
  vtkSmartPointer<vtkDataArray> to = vtkSmartPointer<vtkDataArray>::Take(from->NewInstance());
  to->SetName(name);
  to->SetNumberOfComponents(from->GetNumberOfComponents());
  to->SetNumberOfTuples(boundary_source_->GetNumberOfIds());  // GetTuples writes into allocated tuples
  from->GetTuples(boundary_source_, to);
  boundary_->GetCellData()->RemoveArray(name);
  boundary_->GetCellData()->AddArray(to);
  boundary_->Modified();
}

void MeshLayer::set_transform(const Transform& t) {
  if (place(actor_, transform_, t)) highlight_actor_->SetUserMatrix(actor_->GetUserMatrix());
}

void MeshLayer::set_legend_allowed(bool allowed) {
  if (legend_allowed_ == allowed) return;
  legend_allowed_ = allowed;
  rebuild_colouring();
}

void MeshLayer::set_clip(bool on, int axis, double fraction) {
  clip_on_ = on;
  const auto b = bounds();
  double origin[3] = {(b[0] + b[1]) / 2, (b[2] + b[3]) / 2, (b[4] + b[5]) / 2};
  double normal[3] = {0, 0, 0};
  axis = std::clamp(axis, 0, 2);
  origin[axis] = b[2 * axis] + std::clamp(fraction, 0.0, 1.0) * (b[2 * axis + 1] - b[2 * axis]);
  normal[axis] = 1.0;
  plane_->SetOrigin(origin);
  plane_->SetNormal(normal);
  clip_axis_ = axis;
  clip_at_ = origin[axis];
  update_highlight_cells();
  if (on) {
    clip_->SetInputData(grid());
    mapper_->SetInputConnection(surface_->GetOutputPort());
    surface_->Modified();
  } else {
    mapper_->SetInputData(boundary_);
  }
}

std::optional<Index> MeshLayer::pick(vtkRenderer* renderer, int x, int y, std::array<double, 3>* position) const {
  if (!visible_) return std::nullopt;
  if (!picker_->Pick(x, y, 0.0, renderer)) return std::nullopt;
  vtkDataSet* data = picker_->GetDataSet();
  const vtkIdType cell = picker_->GetCellId();
  if (!data || cell < 0) return std::nullopt;
  auto* ids = vtkIdTypeArray::SafeDownCast(data->GetCellData()->GetArray("mesh_cell"));
  if (!ids || cell >= ids->GetNumberOfTuples()) return std::nullopt;
  if (position) picker_->GetPickPosition(position->data());
  return static_cast<Index>(ids->GetValue(cell));
}

std::array<double, 6> MeshLayer::bounds() const { return bounds_; }

std::array<double, 6> MeshLayer::world_bounds() const { return transform_.apply_to_box(bounds()); }

std::array<double, 3> MeshLayer::cell_centre(Index cell) const {
  const auto c = cell_barycentre(*mesh_, static_cast<std::size_t>(cell));
  return transform_.apply({c[0], c[1], mesh_->dimension == 3 ? c[2] : 0.0});
}

double MeshLayer::cell_size(Index cell) const {
  const int k = mesh_->vertices_per_cell(), d = mesh_->dimension;
  double longest = 0;
  for (int i = 0; i < k; ++i) {
    for (int j = i + 1; j < k; ++j) {
      double s = 0;
      for (int a = 0; a < d; ++a) {
        const double diff =
            mesh_->points[static_cast<std::size_t>(mesh_->cells[static_cast<std::size_t>(cell * k + i)] * d + a)] -
            mesh_->points[static_cast<std::size_t>(mesh_->cells[static_cast<std::size_t>(cell * k + j)] * d + a)];
        s += diff * diff;
      }
      longest = std::max(longest, std::sqrt(s));
    }
  }
  return longest;
}

vtkScalarBarActor* MeshLayer::legend() const { return legend_; }

}  // namespace amesh::views
