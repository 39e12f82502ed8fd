// The colours of the views: the colourings a mesh layer offers, the class colours (the same in the
// 3D view and the charts), the lookup tables behind the quality, class and region colourings, the
// legend's look, and a mesh's own colours as a VTK RGBA array. No Qt here.
#pragma once

#include <array>
#include <map>
#include <string>

#include <vtkSmartPointer.h>

#include "core/classify.h"
#include "core/mesh.h"

class vtkLookupTable;
class vtkScalarBarActor;
class vtkUnsignedCharArray;

namespace amesh::views {

enum class Colouring { Solid, Quality, Class, ImageColour, Region };
const char* colouring_label(Colouring c);

// RGB (0..1) of class c, the same in the 3D view and the charts.
std::array<double, 3> class_colour(CellClass c);

// The highlight's colour (and its edges'), the same in the 3D view and the charts: a cyan that no
// class, no quality colour and no region colour near it uses (it was an orange close to the
// dagger class's).
inline constexpr std::array<double, 3> kHighlightColour{0.0, 0.95, 1.0}, kHighlightEdges{0.0, 0.35, 0.45};

// Triangles of an image mesh over ignored pixels (kIgnoredAttribute), in the image's colours: the
// white that `amesh render` leaves there too.
inline constexpr std::array<double, 3> kIgnoredAreaColour{1.0, 1.0, 1.0};

// The quality table over [lower, upper] (lower + 1 when the range is empty): red where the
// quality is bad, green where it is good.
void build_quality_lut(vtkLookupTable* lut, double lower, double upper, bool low_is_bad);
// An indexed table over the classes cells of dimension `cell_dimension` can get, annotated with
// their names, in their class colours.
void build_class_lut(vtkLookupTable* lut, int cell_dimension);
// An indexed table over the region ids present in `mesh`, in the region palette (untouched when
// the mesh has no regions).
// `names`: the legend's label of a region id (default: the id).
void build_region_lut(vtkLookupTable* lut, const Mesh& mesh, const std::map<Index, std::string>& names = {});
// The legend's place, size and fonts in the viewport.
void style_legend(vtkScalarBarActor* legend);
// The colour attribute `a` (RGB or RGBA, 0..255) as bytes, RGBA, opaque when it has no alpha.
vtkSmartPointer<vtkUnsignedCharArray> rgba_array(const Attribute& a, const char* name);

}  // namespace amesh::views
