// amesh: the command-line tool. Exit codes: 0 success, 1 usage error, 2 input error.
#include <unistd.h>

#include <algorithm>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "cli/args.h"
#include "cli/commands.h"
#include "cli/progress_line.h"
#include "core/errors.h"

namespace {

void print_overview(std::ostream& out) {
  out << "amesh: adaptive mesh generation toolkit\n\nusage: amesh COMMAND [ARGS] (amesh COMMAND --help for details)\n\ncommands:\n";
  for (const auto& c : amesh::cli::commands()) out << "  " << c.name << std::string(10 - std::string(c.name).size(), ' ') << c.summary << '\n';
  out << "\nEvery command takes --quiet: no progress line on stderr (shown only when stderr is a terminal).\n";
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
  std::vector<std::string> rest(args.begin() + 1, args.end());
  // --quiet (any command): no progress line; without it the line shows when stderr is a terminal.
  const auto quiet = std::find(rest.begin(), rest.end(), std::string("--quiet"));
  const bool is_quiet = quiet != rest.end();
  if (is_quiet) rest.erase(quiet);
  amesh::cli::enable_progress_line(!is_quiet && isatty(STDERR_FILENO));
  struct EndLine {
    ~EndLine() { amesh::cli::end_progress_line(); }
  } end_line;
  for (const auto& a : rest) {
    if (a == "--help" || a == "-h") {
      std::cout << command->help;
      return 0;
    }
  }
  // The output waits until the work is done, so that the progress line is cleared first.
  std::ostringstream out;
  try {
    const int code = command->run(rest, out);
    amesh::cli::end_progress_line();
    std::cout << out.str();
    return code;
  } catch (const amesh::cli::UsageError& e) {
    amesh::cli::end_progress_line();
    std::cout << out.str();
    std::cerr << "amesh " << command->name << ": " << e.what() << "\n\n" << command->help;
    return 1;
  } catch (const amesh::Error& e) {
    amesh::cli::end_progress_line();
    std::cout << out.str();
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
