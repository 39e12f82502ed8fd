// What the viewports show: a mesh (built into a vtkUnstructuredGrid once, re-coloured cheaply),
// an image under it, the important-pixel overlay of image meshing, and the worst-cell marker.
// No Qt here: the same layers render in the studio's viewport and in offscreen rendering tests.
// The umbrella of the three parts:
//   palette.h         colourings, class colours, lookup tables and the legend's look
//   mesh_layer.h      MeshLayer: the mesh, its highlight, clipping and picking
//   overlay_layers.h  ImageLayer, MaskLayer, MarkerLayer: what is drawn with a mesh
#pragma once

#include "views/palette.h"
#include "views/mesh_layer.h"
#include "views/overlay_layers.h"
