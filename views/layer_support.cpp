#include "views/layer_support.h"

#include <cstddef>

#include <vtkCellArray.h>
#include <vtkIdTypeArray.h>
#include <vtkMatrix4x4.h>
#include <vtkNew.h>
#include <vtkProp3D.h>

namespace amesh::views {
namespace {

vtkSmartPointer<vtkMatrix4x4> to_matrix(const Transform& t) {
  auto m = vtkSmartPointer<vtkMatrix4x4>::New();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 4; ++c) m->SetElement(r, c, t.m[static_cast<std::size_t>(4 * r + c)]);
  return m;
}

}  // namespace

bool place(vtkProp3D* prop, Transform& current, const Transform& t) {
  if (t == current && prop->GetUserMatrix()) return false;
  current = t;
  prop->SetUserMatrix(to_matrix(t));
  return true;
}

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

}  // namespace amesh::views
