#include "core/plc.h"

#include "core/errors.h"

namespace amesh {

Plc plc_from_surface(const Mesh& surface) {
  if (surface.cell_dimension != 2 || surface.dimension != 3) {
    throw InvalidMeshError("a PLC is made from a triangle surface in R^3");
  }
  Plc plc;
  plc.dimension = 3;
  plc.points = surface.points;
  plc.facets.reserve(surface.cell_count());
  for (std::size_t c = 0; c < surface.cell_count(); ++c) {
    PlcFacet f;
    f.polygons.push_back({surface.cells[3 * c], surface.cells[3 * c + 1], surface.cells[3 * c + 2]});
    f.marker = surface.has_regions() ? surface.regions[c] : 0;
    plc.facets.push_back(std::move(f));
  }
  return plc;
}

}  // namespace amesh
