#include "views/palette.h"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <set>
#include <string>

#include <vtkCoordinate.h>
#include <vtkLookupTable.h>
#include <vtkProperty2D.h>
#include <vtkScalarBarActor.h>
#include <vtkTextProperty.h>
#include <vtkUnsignedCharArray.h>
#include <vtkVariant.h>

#include "core/image/render.h"

namespace amesh::views {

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

void build_quality_lut(vtkLookupTable* lut, double lower, double upper, bool low_is_bad) {
  if (!(upper > lower)) upper = lower + 1.0;
  lut->SetTableRange(lower, upper);
  // Red where the quality is bad, green where it is good.
  if (low_is_bad) {
    lut->SetHueRange(0.0, 0.33);
  } else {
    lut->SetHueRange(0.33, 0.0);
  }
  lut->SetSaturationRange(0.85, 0.85);
  lut->SetValueRange(0.92, 0.92);
  lut->Build();
}

void build_class_lut(vtkLookupTable* lut, int cell_dimension) {
  const auto classes = classes_for_dimension(cell_dimension);
  lut->IndexedLookupOn();
  lut->SetNumberOfTableValues(static_cast<vtkIdType>(classes.size()));
  lut->ResetAnnotations();
  for (std::size_t k = 0; k < classes.size(); ++k) {
    const auto rgb = class_colour(classes[k]);
    lut->SetTableValue(static_cast<vtkIdType>(k), rgb[0], rgb[1], rgb[2], 1.0);
    lut->SetAnnotation(vtkVariant(static_cast<int>(classes[k])), std::string(class_name(classes[k])));
  }
}

void build_region_lut(vtkLookupTable* lut, const Mesh& mesh, const std::map<Index, std::string>& names) {
  // Regions: an indexed table over the ids present.
  if (mesh.has_regions()) {
    const std::map<Index, image::Rgba> colours = image::region_colours(mesh);
    lut->IndexedLookupOn();
    lut->SetNumberOfTableValues(static_cast<vtkIdType>(colours.size()));
    vtkIdType k = 0;
    for (const auto& [r, c] : colours) {
      lut->SetTableValue(k, c[0] / 255.0, c[1] / 255.0, c[2] / 255.0, 1.0);
      const auto name = names.find(r);
      lut->SetAnnotation(vtkVariant(r), name == names.end() ? std::to_string(r) : name->second);
      ++k;
    }
  }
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
  // Labels as numbers are written ("180", "0.75"; VTK's default "%-#6.3g" gave "180." and "0.750").
  legend->SetLabelFormat("%-6.4g");
  // Each text on a light box of its own, so that geometry behind the legend does not cover it (the
  // actor's own background panel, in VTK 9.1, is drawn over the bar and hides it).
  for (vtkTextProperty* t :
       {legend->GetTitleTextProperty(), legend->GetLabelTextProperty(), legend->GetAnnotationTextProperty()}) {
    t->SetBackgroundColor(1.0, 1.0, 1.0);
    t->SetBackgroundOpacity(0.8);
  }
}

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

}  // namespace amesh::views
