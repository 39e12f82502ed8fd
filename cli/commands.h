// The amesh subcommands. Each takes its arguments (after the command name), writes to `out`,
// and returns the exit code; errors propagate as exceptions that main() maps to exit codes.
#pragma once

#include <ostream>
#include <string>
#include <vector>

namespace amesh::cli {

struct Command {
  const char* name;
  const char* summary;
  const char* help;
  int (*run)(const std::vector<std::string>& args, std::ostream& out);
};

const std::vector<Command>& commands();

}  // namespace amesh::cli
