#include "core/io/vtk_grid.h"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCellTypes.h>
#include <vtkDataArray.h>
#include <vtkDoubleArray.h>
#include <vtkIdList.h>
#include <vtkIdTypeArray.h>
#include <vtkIntArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>

#include <cmath>

#include "core/errors.h"
#include "core/io/formats.h"

namespace amesh::io {
namespace {

constexpr int kVtkType[] = {VTK_VERTEX, VTK_LINE, VTK_TRIANGLE, VTK_TETRA};

vtkSmartPointer<vtkDoubleArray> to_array(const Attribute& a) {
  auto array = vtkSmartPointer<vtkDoubleArray>::New();
  array->SetName(a.name.c_str());
  array->SetNumberOfComponents(a.components);
  array->SetNumberOfTuples(static_cast<vtkIdType>(a.values.size() / static_cast<std::size_t>(a.components)));
  std::copy(a.values.begin(), a.values.end(), array->GetPointer(0));
  return array;
}

Attribute from_array(vtkDataArray* array, const std::vector<vtkIdType>* subset) {
  Attribute a;
  a.name = array->GetName() ? array->GetName() : "array";
  a.components = array->GetNumberOfComponents();
  const vtkIdType n = subset ? static_cast<vtkIdType>(subset->size()) : array->GetNumberOfTuples();
  a.values.reserve(static_cast<std::size_t>(n * a.components));
  for (vtkIdType i = 0; i < n; ++i) {
    const vtkIdType t = subset ? (*subset)[static_cast<std::size_t>(i)] : i;
    for (int c = 0; c < a.components; ++c) a.values.push_back(array->GetComponent(t, c));
  }
  return a;
}

}  // namespace

void add_cells(vtkUnstructuredGrid* grid, const Mesh& mesh) {
  // One cell type: the offsets and the connectivity are written straight into VTK's arrays
  // (InsertNextCell per cell took a quarter of a second for a million tetrahedra).
  const auto k = static_cast<std::size_t>(mesh.vertices_per_cell());
  const std::size_t n = mesh.cell_count();
  vtkNew<vtkIdTypeArray> offsets, connectivity;
  offsets->SetNumberOfValues(static_cast<vtkIdType>(n + 1));
  connectivity->SetNumberOfValues(static_cast<vtkIdType>(n * k));
  vtkIdType* o = offsets->GetPointer(0);
  vtkIdType* c = connectivity->GetPointer(0);
  for (std::size_t i = 0; i <= n; ++i) o[i] = static_cast<vtkIdType>(i * k);
  for (std::size_t i = 0; i < n * k; ++i) c[i] = mesh.cells[i];
  vtkNew<vtkCellArray> cells;
  cells->SetData(offsets, connectivity);
  grid->SetCells(kVtkType[mesh.cell_dimension], cells);
}

vtkSmartPointer<vtkUnstructuredGrid> mesh_to_grid(const Mesh& mesh, bool with_cells) {
  auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
  auto points = vtkSmartPointer<vtkPoints>::New();
  points->SetDataTypeToDouble();
  const std::size_t nv = mesh.vertex_count();
  points->SetNumberOfPoints(static_cast<vtkIdType>(nv));
  const auto d = static_cast<std::size_t>(mesh.dimension);
  auto* xyz = static_cast<double*>(points->GetVoidPointer(0));
  for (std::size_t v = 0; v < nv; ++v) {
    xyz[3 * v] = mesh.points[v * d];
    xyz[3 * v + 1] = mesh.points[v * d + 1];
    xyz[3 * v + 2] = d == 3 ? mesh.points[v * d + 2] : 0.0;
  }
  grid->SetPoints(points);
  if (with_cells) add_cells(grid, mesh);
  const std::size_t n = mesh.cell_count();
  if (mesh.has_regions()) {
    auto regions = vtkSmartPointer<vtkIntArray>::New();
    regions->SetName("region");
    regions->SetNumberOfTuples(static_cast<vtkIdType>(n));
    std::copy(mesh.regions.begin(), mesh.regions.end(), regions->GetPointer(0));
    grid->GetCellData()->AddArray(regions);
  }
  for (const Attribute& a : mesh.cell_attributes) grid->GetCellData()->AddArray(to_array(a));
  for (const Attribute& a : mesh.vertex_attributes) grid->GetPointData()->AddArray(to_array(a));
  return grid;
}

Mesh grid_to_mesh(vtkUnstructuredGrid* grid, const std::string& source) {
  if (!grid) throw ParseError(source, 0, -1, "no unstructured grid in the file");
  const vtkIdType nc = grid->GetNumberOfCells();
  CellSoup soup;
  const vtkIdType nv = grid->GetNumberOfPoints();
  soup.points.resize(static_cast<std::size_t>(nv) * 3);
  for (vtkIdType v = 0; v < nv; ++v) {
    grid->GetPoint(v, soup.points.data() + 3 * v);
    for (int c = 0; c < 3; ++c) {
      if (!std::isfinite(soup.points[static_cast<std::size_t>(3 * v + c)])) {
        throw ParseError(source, 0, -1, "point " + std::to_string(v) + " has a non-finite coordinate");
      }
    }
  }
  std::array<std::vector<vtkIdType>, 4> kept;
  auto ids = vtkSmartPointer<vtkIdList>::New();
  for (vtkIdType c = 0; c < nc; ++c) {
    const int type = grid->GetCellType(c);
    int p = -1;
    for (int i = 0; i < 4; ++i)
      if (kVtkType[i] == type) p = i;
    if (p < 0) {
      throw ParseError(source, 0, -1,
                       "cell " + std::to_string(c) + " has VTK cell type " + std::to_string(type) + " (" +
                           vtkCellTypes::GetClassNameFromTypeId(type) +
                           "), which is not supported (vertex, line, triangle, tetrahedron)");
    }
    grid->GetCellPoints(c, ids);
    if (ids->GetNumberOfIds() != p + 1)
      throw ParseError(source, 0, -1, "cell " + std::to_string(c) + " has the wrong number of points");
    for (vtkIdType i = 0; i < ids->GetNumberOfIds(); ++i) {
      const vtkIdType v = ids->GetId(i);
      if (v < 0 || v >= nv)
        throw ParseError(source, 0, -1,
                         "cell " + std::to_string(c) + " refers to point " + std::to_string(v) + ", but there are " +
                             std::to_string(nv));
      if (p > 0) soup.cells[static_cast<std::size_t>(p)].push_back(static_cast<Index>(v));
    }
    kept[static_cast<std::size_t>(p)].push_back(c);
  }
  Mesh m = finish_soup(std::move(soup), source, true);
  const auto& subset = kept[static_cast<std::size_t>(m.cell_dimension)];
  vtkCellData* cd = grid->GetCellData();
  std::vector<Attribute> cell_attributes, vertex_attributes;
  for (int i = 0; i < cd->GetNumberOfArrays(); ++i) {
    vtkDataArray* array = cd->GetArray(i);
    if (!array) continue;  // string arrays and the like
    Attribute a = from_array(array, &subset);
    if (a.name == "region" && a.components == 1) {
      m.regions.reserve(a.values.size());
      for (std::size_t c = 0; c < a.values.size(); ++c)
        m.regions.push_back(region_id(a.values[c], source, static_cast<std::size_t>(subset[c])));
    } else {
      cell_attributes.push_back(std::move(a));
    }
  }
  vtkPointData* pd = grid->GetPointData();
  for (int i = 0; i < pd->GetNumberOfArrays(); ++i) {
    if (vtkDataArray* array = pd->GetArray(i)) vertex_attributes.push_back(from_array(array, nullptr));
  }
  m.set_cell_attributes(std::move(cell_attributes));
  m.set_vertex_attributes(std::move(vertex_attributes));
  return m;
}

}  // namespace amesh::io
