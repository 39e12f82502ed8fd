#include "core/engines/versions.h"

#include <CGAL/version.h>

namespace amesh::engines {

std::string cgal_version() { return CGAL_VERSION_STR; }
std::string tetgen_version() { return "1.5 (libtet)"; }
std::string amesh_version() { return AMESH_VERSION; }

}  // namespace amesh::engines
