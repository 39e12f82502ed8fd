// amesh image and amesh render: image meshing from the command line, and pictures of 2D meshes.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace amesh::cli {

int run_image(const std::vector<std::string>& args, std::ostream& out);
int run_render(const std::vector<std::string>& args, std::ostream& out);

extern const char* const kImageHelp;
extern const char* const kRenderHelp;

}  // namespace amesh::cli
