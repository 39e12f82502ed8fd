// What the layers (mesh_layer.h, overlay_layers.h) share to build their VTK data: placing a prop
// by a Transform, and one vertex cell per point for dots. Internal to views/ (not in layers.h).
#pragma once

#include <vtkSmartPointer.h>
#include <vtkType.h>

#include "core/transform.h"

class vtkCellArray;
class vtkProp3D;

namespace amesh::views {

// Places `prop` by `t` unless it is there already (Scene::sync calls this on every change);
// `current` is the layer's record of its placement. True when the placement changed.
bool place(vtkProp3D* prop, Transform& current, const Transform& t);

// Vertex cells 0, 1, ..., n-1: one per point (dots).
vtkSmartPointer<vtkCellArray> one_vertex_per_point(vtkIdType n);

}  // namespace amesh::views
