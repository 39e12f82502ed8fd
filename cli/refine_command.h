// amesh refine (cli/refine_command.cpp).
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace amesh::cli {

int run_refine(const std::vector<std::string>& args, std::ostream& out);
extern const char* const kRefineHelp;

}  // namespace amesh::cli
