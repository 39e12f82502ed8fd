// The image-meshing report as a report tree (core/report_tree.h): the one schema that
// `amesh image --json`, Python's image_mesh and the studio use (docs/reports.md).
#pragma once

#include "core/image/image_mesher.h"
#include "core/report_tree.h"

namespace amesh::image {

// "#RRGGBBAA" with each channel rounded to 0..255.
std::string colour_text(const Rgba& c);
report::Node report_node(const ImageMeshReport& r);

}  // namespace amesh::image
