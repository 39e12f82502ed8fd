// How the Image Meshing panel words its numbers and an image mesh's report: the rows of the
// report table (name, value), shared by the live preview and "Create mesh".
#pragma once

#include <QString>

#include <utility>
#include <vector>

#include "core/image/image_mesher.h"

namespace amesh::app {

// English digits: a fixed number of decimals, or a count with group separators.
QString format_number(double v, int digits = 1);
QString format_count(std::size_t v);

std::vector<std::pair<QString, QString>> report_rows(const image::ImageMeshReport& r);

}  // namespace amesh::app
