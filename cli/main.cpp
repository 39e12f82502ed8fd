// amesh: the command-line tool. Exit codes: 0 success, 1 usage error, 2 input error.
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "cli/args.h"
#include "cli/commands.h"
#include "cli/progress_line.h"
#include "core/errors.h"
#include "core/io/output_file.h"

namespace {

void print_overview(std::ostream& out) {
  out << "amesh: adaptive mesh generation toolkit\n\nusage: amesh COMMAND [ARGS] (amesh COMMAND --help for "
         "details)\n\ncommands:\n";
  std::size_t width = 0;  // the longest name and two spaces
  for (const auto& c : amesh::cli::commands()) width = std::max(width, std::string(c.name).size() + 2);
  for (const auto& c : amesh::cli::commands())
    out << "  " << c.name << std::string(width - std::string(c.name).size(), ' ') << c.summary << '\n';
  out << "\nEvery command takes --quiet: no progress line on stderr (shown only when stderr is a terminal).\n";
  out << "amesh --version prints the version; amesh --manpage [FILE] prints (or writes) the manual page (roff).\n";
}

// Text for roff: backslashes and hyphens escaped, a leading dot or quote protected.
std::string roff(const std::string& text) {
  std::string out;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    std::string escaped;
    for (char c : line) {
      if (c == '\\')
        escaped += "\\e";
      else if (c == '-')
        escaped += "\\-";
      else
        escaped += c;
    }
    if (!escaped.empty() && (escaped[0] == '.' || escaped[0] == '\'')) escaped = "\\&" + escaped;
    out += escaped + '\n';
  }
  return out;
}

// The manual page amesh(1), made from the same texts as --help (installed as
// share/man/man1/amesh.1; a test checks every command and option is in it).
void print_manpage(std::ostream& out) {
  out << ".TH AMESH 1 \"\" \"amesh 0.1.0\" \"Adaptive Mesh Studio\"\n"
      << ".SH NAME\namesh \\- adaptive mesh generation: quality, classification, hulls, meshing, refinement, "
         "collisions\n"
      << ".SH SYNOPSIS\n.B amesh\n.I COMMAND\n.RI [ ARGS ]\n.br\n.B amesh\n.I COMMAND\n.B \\-\\-help\n.br\n.B amesh "
         "\\-\\-version\n"
      << ".SH DESCRIPTION\nThe command-line tool of Adaptive Mesh Studio. It reads and writes ten mesh formats "
         "(see\n.BR \"amesh formats\" ),\n"
      << "measures the quality of triangle and tetrahedral meshes like VTK's Verdict, classifies their cells,\n"
      << "extracts hulls, meshes PSLGs, PLCs and images, refines meshes and previews collisions.\n"
      << "Every command takes\n.BR \\-\\-quiet :\nno progress line on standard error (shown only when it is a "
         "terminal).\n"
      << ".SH COMMANDS\n";
  for (const auto& c : amesh::cli::commands()) {
    out << ".SS " << c.name << "\n" << roff(c.summary) << ".PP\n.nf\n" << roff(c.help) << ".fi\n";
  }
  out << ".SH EXIT STATUS\n0 on success, 1 for a usage error (an unknown option, a value out of range), 2 for an "
         "input\n"
      << "error (a file that cannot be read, names the file, the line and what is wrong; a mesh an engine cannot "
         "take).\n"
      << ".SH ENVIRONMENT\n.TP\n.B AMESH_PLUGIN_DIR\nwhere the image plugin libamesh_oiio.so is looked for (only there "
         "when set).\n"
      << ".TP\n.B AMESH_WORKER\nthe engine worker program (default: lib/amesh/amesh\\-worker beside the program's "
         "folder).\n"
      << ".SH SEE ALSO\n.BR tetgen (1),\n.BR gmsh (1)\n";
}

}  // namespace

int main(int argc, char** argv) {
  amesh::io::clean_up_on_signals();  // (an interrupted write leaves no partial file)
  std::vector<std::string> args(argv + 1, argv + argc);
  if (args.empty() || args[0] == "--help" || args[0] == "-h" || args[0] == "help") {
    print_overview(args.empty() ? std::cerr : std::cout);
    return args.empty() ? 1 : 0;
  }
  if (args[0] == "--manpage") {  // [FILE]: to a file (the build writes share/man/man1/amesh.1)
    if (args.size() < 2) {
      print_manpage(std::cout);
      return 0;
    }
    std::ostringstream page;
    print_manpage(page);
    try {
      amesh::io::write_file(args[1], page.str());
    } catch (const amesh::Error& e) {
      std::cerr << "amesh: " << e.what() << '\n';
      return 2;
    }
    return 0;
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
    std::cerr << "amesh " << command->name << ": error: " << e.what();
    const std::string advice = amesh::cli::remedy_advice(e.remedy());
    if (!advice.empty()) std::cerr << " (" << advice << ')';
    std::cerr << '\n';
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "amesh " << command->name << ": error: out of memory\n";
    return 2;
  } catch (const std::filesystem::filesystem_error& e) {
    // (The file and the reason, not the library's "filesystem error: ... [path]".)
    const amesh::FileError error(e.path1().string() + ": " + e.code().message());
    std::cerr << "amesh " << command->name << ": error: " << error.what() << '\n';
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "amesh " << command->name << ": error: " << e.what() << '\n';
    return 2;
  }
}
