#include "views/layers.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>

#include <vtkActor.h>
#include <vtkActor2D.h>
#include <vtkCoordinate.h>
#include <vtkPolyDataMapper2D.h>
#include <vtkProperty2D.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellPicker.h>
#include <vtkDataSetSurfaceFilter.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkExtractGeometry.h>
#include <vtkIdList.h>
#include <vtkIdTypeArray.h>
#include <vtkImageActor.h>
#include <vtkProp3D.h>
#include <vtkImageData.h>
#include <vtkImageMapper3D.h>
#include <vtkIntArray.h>
#include <vtkLookupTable.h>
#include <vtkMatrix4x4.h>
#include <vtkPlane.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkScalarBarActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>
#include <vtkUnstructuredGrid.h>

#include "core/geometry.h"
#include "core/image/render.h"
#include "core/io/vtk_grid.h"
#include "core/topology.h"

namespace amesh::views {
namespace {

vtkSmartPointer<vtkUnsignedCharArray> rgba_array(const Attribute& a, const char* name) {
  auto out = vtkSmartPointer<vtkUnsignedCharArray>::New();
  out->SetName(name);
  out->SetNumberOfComponents(4);
  const std::size_t n = a.values.size() / static_cast<std::size_t>(a.components);
  out->SetNumberOfTuples(static_cast<vtkIdType>(n));
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 4; ++k) {
      const double v =
          k < a.components ? a.values[i * static_cast<std::size_t>(a.components) + static_cast<std::size_t>(k)] : 255.0;
      out->SetTypedComponent(static_cast<vtkIdType>(i), k,
                             static_cast<unsigned char>(std::lround(std::clamp(v, 0.0, 255.0))));
    }
  }
  return out;
}

void style_legend(vtkScalarBarActor* legend) {
  legend->SetNumberOfLabels(5);
  legend->SetMaximumWidthInPixels(150);
  legend->SetMaximumHeightInPixels(320);
  legend->GetPositionCoordinate()->SetValue(0.86, 0.1);
  legend->SetWidth(0.13);
  legend->SetHeight(0.7);
  for (vtkTextProperty* t :
       {legend->GetTitleTextProperty(), legend->GetLabelTextProperty(), legend->GetAnnotationTextProperty()}) {
    t->SetColor(0.1, 0.1, 0.12);
    t->ShadowOff();
    t->ItalicOff();
    t->BoldOff();
    t->SetFontSize(12);
  }
  legend->UnconstrainedFontSizeOn();
}

vtkSmartPointer<vtkMatrix4x4> to_matrix(const Transform& t) {
  auto m = vtkSmartPointer<vtkMatrix4x4>::New();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) m->SetElement(r, c, t.m[static_cast<std::size_t>(4 * r + c)]);
  return m;
}

// Places `prop` by `t` unless it is there already (Scene::sync calls this on every change);
// `current` is the layer's record of its placement. True when the placement changed.
bool place(vtkProp3D* prop, Transform& current, const Transform& t) {
  if (t == current && prop->GetUserMatrix()) return false;
  current = t;
  prop->SetUserMatrix(to_matrix(t));
  return true;
}

// Vertex cells 0, 1, ..., n-1: one per point (dots).
vtkSmartPointer<vtkCellArray> one_vertex_per_point(vtkIdType n) {
  vtkNew<vtkIdTypeArray> connectivity, offsets;
  connectivity->SetNumberOfTuples(n);
  offsets->SetNumberOfTuples(n + 1);
  for (vtkIdType i = 0; i < n; ++i) {
    connectivity->SetValue(i, i);
    offsets->SetValue(i, i);
  }
  offsets->SetValue(n, n);
  auto verts = vtkSmartPointer<vtkCellArray>::New();
  verts->SetData(offsets, connectivity);
  return verts;
}

}  // namespace

const char* colouring_label(Colouring c) {
  switch (c) {
    case Colouring::Solid:
      return "solid";
    case Colouring::Quality:
      return "quality";
    case Colouring::Class:
      return "class";
    case Colouring::ImageColour:
      return "image colour";
    case Colouring::Region:
      return "region";
  }
  return "solid";
}

std::array<double, 3> class_colour(CellClass c) {
  switch (c) {
    case CellClass::Round:
      return {0.55, 0.75, 0.55};
    case CellClass::Dagger:
      return {0.90, 0.33, 0.20};
    case CellClass::Blade:
      return {0.58, 0.40, 0.74};
    case CellClass::Wedge:
      return {0.95, 0.65, 0.15};
    case CellClass::Slat:
      return {0.55, 0.35, 0.25};
    case CellClass::Needle:
      return {0.85, 0.20, 0.45};
    case CellClass::Spindle:
      return {0.25, 0.60, 0.80};
    case CellClass::Spade:
      return {0.15, 0.45, 0.45};
    case CellClass::Cap:
      return {0.95, 0.85, 0.25};
    case CellClass::Sliver:
      return {0.80, 0.10, 0.10};
  }
  return {0.5, 0.5, 0.5};
}

MeshLayer::MeshLayer(std::shared_ptr<const Mesh> mesh, std::shared_ptr<const std::vector<Index>> neighbours)
    : mesh_(std::move(mesh)), neighbours_(std::move(neighbours)) {
  if (mesh_->cell_dimension == 3 && (!neighbours_ || neighbours_->size() != 4 * mesh_->cell_count()))
    neighbours_ = std::make_shared<const std::vector<Index>>(cell_neighbours(*mesh_));
  holder_ = io::mesh_to_grid(*mesh_, false);
  holder_->GetPoints()->GetBounds(bounds_.data());
  if (const Attribute* a = mesh_->find_vertex_attribute("color"); a && a->components >= 3) {
    holder_->GetPointData()->AddArray(rgba_array(*a, "color_rgba"));
    has_colours_ = true;
  } else if (const Attribute* c = mesh_->find_cell_attribute("color"); c && c->components >= 3) {
    holder_->GetCellData()->AddArray(rgba_array(*c, "color_rgba"));
    has_colours_ = true;
  }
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
  boundary_source_ = vtkSmartPointer<vtkIdList>::New();
  {
    auto* ids_of_faces = vtkIdTypeArray::SafeDownCast(boundary_->GetCellData()->GetArray("mesh_cell"));
    boundary_source_->SetNumberOfIds(ids_of_faces->GetNumberOfTuples());
    for (vtkIdType f = 0; f < ids_of_faces->GetNumberOfTuples(); ++f)
      boundary_source_->SetId(f, ids_of_faces->GetValue(f));
  }
  boundary_->GetPointData()->ShallowCopy(holder_->GetPointData());
  for (int a = 0; a < holder_->GetCellData()->GetNumberOfArrays(); ++a) {
    const char* name = holder_->GetCellData()->GetArrayName(a);
    if (name) gather_to_boundary(name);
  }
  mapper_ = vtkSmartPointer<vtkPolyDataMapper>::New();
  mapper_->SetInputData(boundary_);
  mapper_->SetResolveCoincidentTopologyToPolygonOffset();
  // A surface of a volume mesh (its hull, its interfaces) coincides with the volume's boundary
  // faces: drawn a little nearer, it wins the depth test instead of flickering against them.
  if (mesh_->cell_dimension == mesh_->dimension - 1 && mesh_->cell_dimension >= 2)
    mapper_->SetRelativeCoincidentTopologyPolygonOffsetParameters(-1.0, -2.0);
  actor_ = vtkSmartPointer<vtkActor>::New();
  actor_->SetMapper(mapper_);
  actor_->GetProperty()->SetColor(kSolidColour[0], kSolidColour[1], kSolidColour[2]);
  actor_->GetProperty()->SetEdgeColor(0.15, 0.17, 0.2);
  actor_->GetProperty()->SetLineWidth(1.0f);
  actor_->GetProperty()->EdgeVisibilityOn();
  if (mesh_->dimension == 2) actor_->GetProperty()->LightingOff();

  highlight_poly_ = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPolyDataMapper> hmapper;
  hmapper->SetInputData(highlight_poly_);
  hmapper->ScalarVisibilityOff();
  hmapper->SetResolveCoincidentTopologyToPolygonOffset();
  highlight_actor_ = vtkSmartPointer<vtkActor>::New();
  highlight_actor_->SetMapper(hmapper);
  set_highlight_colour(kHighlightColour, kHighlightEdges);
  highlight_actor_->GetProperty()->EdgeVisibilityOn();
  highlight_actor_->GetProperty()->SetLineWidth(2.0f);
  if (mesh_->dimension == 2) {
    highlight_actor_->GetProperty()->LightingOff();
    highlight_actor_->SetPosition(0, 0, 1e-3 * std::max(1.0, bounds()[1] - bounds()[0]));
  }
  highlight_actor_->VisibilityOff();

  quality_lut_ = vtkSmartPointer<vtkLookupTable>::New();
  quality_lut_->SetNanColor(0.5, 0.5, 0.5, 1.0);
  class_lut_ = vtkSmartPointer<vtkLookupTable>::New();
  region_lut_ = vtkSmartPointer<vtkLookupTable>::New();
  legend_ = vtkSmartPointer<vtkScalarBarActor>::New();
  style_legend(legend_);
  legend_->VisibilityOff();
  picker_ = vtkSmartPointer<vtkCellPicker>::New();
  picker_->SetTolerance(0.0005);
  picker_->PickFromListOn();
  picker_->AddPickList(actor_);
  picker_->AddPickList(highlight_actor_);

  // Regions: an indexed table over the ids present.
  if (mesh_->has_regions()) {
    const std::set<Index> ids_present(mesh_->regions.begin(), mesh_->regions.end());
    region_lut_->IndexedLookupOn();
    region_lut_->SetNumberOfTableValues(static_cast<vtkIdType>(ids_present.size()));
    vtkIdType k = 0;
    for (const Index r : ids_present) {
      const image::Rgba c = image::region_palette(static_cast<std::size_t>(k));
      region_lut_->SetTableValue(k, c[0] / 255.0, c[1] / 255.0, c[2] / 255.0, 1.0);
      region_lut_->SetAnnotation(vtkVariant(r), std::to_string(r));
      ++k;
    }
  }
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
  if (!(upper > lower)) upper = lower + 1.0;
  quality_lut_->SetTableRange(lower, upper);
  // Red where the quality is bad, green where it is good.
  if (low_is_bad) {
    quality_lut_->SetHueRange(0.0, 0.33);
  } else {
    quality_lut_->SetHueRange(0.33, 0.0);
  }
  quality_lut_->SetSaturationRange(0.85, 0.85);
  quality_lut_->SetValueRange(0.92, 0.92);
  quality_lut_->Build();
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
  const auto classes = classes_for_dimension(classification.cell_dimension);
  class_lut_->IndexedLookupOn();
  class_lut_->SetNumberOfTableValues(static_cast<vtkIdType>(classes.size()));
  class_lut_->ResetAnnotations();
  for (std::size_t k = 0; k < classes.size(); ++k) {
    const auto rgb = class_colour(classes[k]);
    class_lut_->SetTableValue(static_cast<vtkIdType>(k), rgb[0], rgb[1], rgb[2], 1.0);
    class_lut_->SetAnnotation(vtkVariant(static_cast<int>(classes[k])), std::string(class_name(classes[k])));
  }
  has_classes_ = true;
  rebuild_colouring();
}

void MeshLayer::set_colouring(Colouring colouring) {
  colouring_ = colouring;
  rebuild_colouring();
}

void MeshLayer::rebuild_colouring() {
  Colouring c = colouring_;
  if (c == Colouring::Quality && !has_quality_) c = Colouring::Solid;
  if (c == Colouring::Class && !has_classes_) c = Colouring::Solid;
  if (c == Colouring::ImageColour && !has_colours_) c = Colouring::Solid;
  if (c == Colouring::Region && !mesh_->has_regions()) c = Colouring::Solid;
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

void MeshLayer::set_wireframe(bool on) {
  if (on) {
    actor_->GetProperty()->SetRepresentationToWireframe();
  } else {
    actor_->GetProperty()->SetRepresentationToSurface();
  }
}

void MeshLayer::set_opacity(double opacity) {
  opacity_ = opacity;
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

ImageLayer::ImageLayer(const image::Image& image) {
  // Drawn opaque (RGB), transparent pixels composited over a light checkerboard as image editors
  // show them: a translucent image needs depth peeling (several passes per frame), and VTK 9.1
  // blends an RGBA image without peeling with wrong colours.
  const int channels = 3;
  vtkNew<vtkImageData> data;
  data->SetDimensions(image.width, image.height, 1);
  data->SetOrigin(0.5, 0.5, 0.0);
  data->SetSpacing(1.0, 1.0, 1.0);
  data->AllocateScalars(VTK_UNSIGNED_CHAR, channels);
  auto* out = static_cast<unsigned char*>(data->GetScalarPointer());
  for (int j = 0; j < image.height; ++j) {
    const int row = image.height - 1 - j;  // VTK's rows go up
    for (int x = 0; x < image.width; ++x) {
      const image::Rgba p = image.at(x, row);
      unsigned char* q =
          out + static_cast<std::size_t>(channels) *
                    (static_cast<std::size_t>(j) * static_cast<std::size_t>(image.width) + static_cast<std::size_t>(x));
      const float alpha = std::clamp(p[3], 0.0f, 255.0f) / 255.0f;
      const float board = ((x / 8 + j / 8) % 2 == 0) ? 238.0f : 212.0f;
      for (int k = 0; k < channels; ++k) {
        const float v = alpha * std::clamp(p[k], 0.0f, 255.0f) + (1.0f - alpha) * board;
        q[k] = static_cast<unsigned char>(std::lround(v));
      }
    }
  }
  actor_ = vtkSmartPointer<vtkImageActor>::New();
  actor_->GetMapper()->SetInputData(data);
  actor_->SetPosition(0, 0, -0.02);
  actor_->InterpolateOff();
}

ImageLayer::~ImageLayer() = default;
void ImageLayer::add_to(vtkRenderer* renderer) { renderer->AddActor(actor_); }
void ImageLayer::remove_from(vtkRenderer* renderer) { renderer->RemoveActor(actor_); }
void ImageLayer::set_visible(bool visible) { actor_->SetVisibility(visible); }
void ImageLayer::set_transform(const Transform& t) { place(actor_, transform_, t); }

MaskLayer::MaskLayer() {
  data_ = vtkSmartPointer<vtkPolyData>::New();
  vtkNew<vtkPolyDataMapper> mapper;
  mapper->SetInputData(data_);
  mapper->ScalarVisibilityOff();
  actor_ = vtkSmartPointer<vtkActor>::New();
  actor_->SetMapper(mapper);
  actor_->GetProperty()->SetColor(0.9, 0.05, 0.1);
  actor_->GetProperty()->SetPointSize(2.0f);
  actor_->GetProperty()->LightingOff();
  actor_->SetPosition(0, 0, 0.05);
  actor_->VisibilityOff();
}

MaskLayer::~MaskLayer() = default;
void MaskLayer::add_to(vtkRenderer* renderer) { renderer->AddActor(actor_); }
void MaskLayer::remove_from(vtkRenderer* renderer) { renderer->RemoveActor(actor_); }
void MaskLayer::set_visible(bool visible) {
  shown_ = visible;
  actor_->SetVisibility(shown_ && count_ > 0);
}
void MaskLayer::set_transform(const Transform& t) { place(actor_, transform_, t); }

void MaskLayer::set_mask(const std::vector<std::uint8_t>& mask, int width, int height) {
  if (width <= 0 || height <= 0 || mask.size() != static_cast<std::size_t>(width) * static_cast<std::size_t>(height)) {
    clear();
    return;
  }
  std::size_t n = 0;
  for (const std::uint8_t m : mask) n += m != 0;
  vtkNew<vtkFloatArray> xyz;
  xyz->SetNumberOfComponents(3);
  xyz->SetNumberOfTuples(static_cast<vtkIdType>(n));
  float* out = xyz->GetPointer(0);
  const auto w = static_cast<std::size_t>(width);
  for (int row = 0; row < height; ++row) {
    const std::uint8_t* src = mask.data() + static_cast<std::size_t>(row) * w;
    const float y = static_cast<float>(height - row) - 0.5f;
    for (std::size_t x = 0; x < w; ++x) {
      if (!src[x]) continue;
      *out++ = static_cast<float>(x) + 0.5f;
      *out++ = y;
      *out++ = 0.0f;
    }
  }
  vtkNew<vtkPoints> points;
  points->SetData(xyz);
  data_->SetPoints(points);
  data_->SetVerts(one_vertex_per_point(static_cast<vtkIdType>(n)));
  data_->Modified();
  count_ = n;
  actor_->SetVisibility(shown_ && n > 0);
}

void MaskLayer::set_points(const std::vector<double>& xy) {
  const std::size_t n = xy.size() / 2;
  vtkNew<vtkFloatArray> xyz;
  xyz->SetNumberOfComponents(3);
  xyz->SetNumberOfTuples(static_cast<vtkIdType>(n));
  float* out = xyz->GetPointer(0);
  for (std::size_t i = 0; i < n; ++i) {
    *out++ = static_cast<float>(xy[2 * i]);
    *out++ = static_cast<float>(xy[2 * i + 1]);
    *out++ = 0.0f;
  }
  vtkNew<vtkPoints> points;
  points->SetData(xyz);
  data_->SetPoints(points);
  data_->SetVerts(one_vertex_per_point(static_cast<vtkIdType>(n)));
  data_->Modified();
  count_ = n;
  actor_->SetVisibility(shown_ && n > 0);
}

void MaskLayer::clear() {
  count_ = 0;
  actor_->VisibilityOff();
}

MarkerLayer::MarkerLayer() {
  // A ring of radius 14 px and a cross through it, in pixels around the marked point.
  vtkNew<vtkPoints> points;
  vtkNew<vtkCellArray> lines;
  const int n = 32;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * 3.14159265358979323846 * i / n;
    points->InsertNextPoint(14 * std::cos(a), 14 * std::sin(a), 0);
  }
  std::vector<vtkIdType> ring(n + 1);
  for (int i = 0; i <= n; ++i) ring[static_cast<std::size_t>(i)] = i % n;
  lines->InsertNextCell(n + 1, ring.data());
  const double arms[4][2] = {{-22, 0}, {-7, 0}, {7, 0}, {22, 0}};
  for (int axis = 0; axis < 2; ++axis) {
    for (int seg = 0; seg < 2; ++seg) {
      vtkIdType ids[2];
      for (int e = 0; e < 2; ++e) {
        const double* a = arms[2 * seg + e];
        ids[e] = points->InsertNextPoint(axis == 0 ? a[0] : 0, axis == 0 ? 0 : a[0], 0);
      }
      lines->InsertNextCell(2, ids);
    }
  }
  vtkNew<vtkPolyData> shape;
  shape->SetPoints(points);
  shape->SetLines(lines);
  vtkNew<vtkPolyDataMapper2D> mapper;
  mapper->SetInputData(shape);
  actor_ = vtkSmartPointer<vtkActor2D>::New();
  actor_->SetMapper(mapper);
  actor_->GetPositionCoordinate()->SetCoordinateSystemToWorld();
  actor_->GetProperty()->SetColor(1.0, 0.0, 0.85);
  actor_->GetProperty()->SetLineWidth(2.5f);
  actor_->VisibilityOff();
}

MarkerLayer::~MarkerLayer() = default;
void MarkerLayer::add_to(vtkRenderer* renderer) { renderer->AddViewProp(actor_); }
void MarkerLayer::remove_from(vtkRenderer* renderer) { renderer->RemoveViewProp(actor_); }
void MarkerLayer::set_position(const std::array<double, 3>& p) {
  actor_->GetPositionCoordinate()->SetValue(p[0], p[1], p[2]);
}
void MarkerLayer::set_visible(bool visible) { actor_->SetVisibility(visible); }
bool MarkerLayer::visible() const { return actor_->GetVisibility() != 0; }

}  // namespace amesh::views
