// amesh collide (cli/collide_command.cpp).
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace amesh::cli {

int run_collide(const std::vector<std::string>& args, std::ostream& out);
extern const char* const kCollideHelp;

}  // namespace amesh::cli
