// Versions of the engines built in (Help > About, amesh --version).
#pragma once

#include <string>

namespace amesh::engines {

std::string cgal_version();
std::string tetgen_version();  // TetGen 1.5 defines no version macro: the Debian package's series
std::string amesh_version();

}  // namespace amesh::engines
