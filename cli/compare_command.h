// amesh compare-engines (cli/compare_command.cpp).
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace amesh::cli {

int run_compare_engines(const std::vector<std::string>& args, std::ostream& out);
extern const char* const kCompareEnginesHelp;

}  // namespace amesh::cli
