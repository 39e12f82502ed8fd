// amesh mesh and amesh remesh: the mesher engines from the command line.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace amesh::cli {

int run_mesh(const std::vector<std::string>& args, std::ostream& out);
int run_remesh(const std::vector<std::string>& args, std::ostream& out);

extern const char* const kMeshHelp;
extern const char* const kRemeshHelp;

}  // namespace amesh::cli
