// amesh: the command-line tool. Exit codes: 0 success, 1 usage error, 2 input error.
#include <iostream>
#include <string>
#include <vector>

#include "cli/args.h"
#include "cli/commands.h"
#include "core/errors.h"

namespace {

void print_overview(std::ostream& out) {
  out << "amesh: adaptive mesh generation toolkit\n\nusage: amesh COMMAND [ARGS] (amesh COMMAND --help for details)\n\ncommands:\n";
  for (const auto& c : amesh::cli::commands()) out << "  " << c.name << std::string(10 - std::string(c.name).size(), ' ') << c.summary << '\n';
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    print_overview(args.empty() ? std::cerr : std::cout);
    return args.empty() ? 1 : 0;
  }
  if (args[0] == "--version") {
    std::cout << "amesh 0.1.0\n";
    return 0;
  }
  const amesh::cli::Command* command = nullptr;
  for (const auto& c : amesh::cli::commands()) {
    if (args[0] == c.name) command = &c;
  }
  if (!command) {
    std::cerr << "amesh: unknown command '" << args[0] << "'\n\n";
    print_overview(std::cerr);
    return 1;
  }
  const std::vector<std::string> rest(args.begin() + 1, args.end());
  for (const auto& a : rest) {
    if (a == "--help" || a == "-h") {
      std::cout << command->help;
      return 0;
    }
  }
  try {
    return command->run(rest, std::cout);
  } catch (const amesh::cli::UsageError& e) {
    std::cerr << "amesh " << command->name << ": " << e.what() << "\n\n" << command->help;
    return 1;
  } catch (const amesh::Error& e) {
    std::cerr << "amesh " << command->name << ": error: " << e.what() << '\n';
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "amesh " << command->name << ": error: out of memory\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "amesh " << command->name << ": error: " << e.what() << '\n';
    return 2;
  }
}
