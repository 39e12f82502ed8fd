// amesh compare-engines: one input, every engine that takes it, one table (core/engines/compare.h).
#include "cli/compare_command.h"

#include <algorithm>
#include <filesystem>
#include <iomanip>
#include <set>
#include <sstream>

#include "cli/args.h"
#include "cli/json.h"
#include "cli/progress_line.h"
#include "cli/report.h"
#include "core/engines/compare.h"
#include "core/io/mesh_io.h"
#include "core/io/output_file.h"
#include "core/io/poly_io.h"
#include "core/io/text_reader.h"
#include "core/numbers.h"

namespace amesh::cli {

const char* const kCompareEnginesHelp =
    "usage: amesh compare-engines IN [--engines E,...] [--max-volume V | --max-area A] [--radius-edge R]\n"
    "                             [--min-dihedral DEG] [--min-angle DEG] [--option ENGINE:NAME=VALUE]...\n"
    "                             [--save DIR] [--time-limit S] [--max-cells N] [--format F] [--json | --csv]\n"
    "  Meshes IN with every engine that takes it (default: all engines of its dimension; a .poly as\n"
    "  amesh mesh does, a mesh or closed surface as amesh remesh does) with the same bounds, and\n"
    "  prints one row per engine: cells, vertices, smallest and largest angle (dihedral angles of\n"
    "  tetrahedra), worst shape, the classes of the bad cells, seconds and the worker's peak memory.\n"
    "  An engine that cannot take the input or a bound says why in its row; the others still run.\n"
    "  --option ENGINE:NAME=VALUE  one engine's own setting, e.g. gmsh:algorithm=10 (repeatable)\n"
    "  --save DIR      writes each engine's mesh as DIR/<input name>-<engine>.vtu\n"
    "  --format F      reads IN in format F (amesh formats lists them) whatever its extension\n"
    "  Exit status 0 when at least one engine meshed the input, 2 when none did.\n";

namespace {

const std::set<std::string> kFlags{"--json", "--csv"};
const std::set<std::string> kValued{"--engines",      "--max-volume", "--max-area", "--radius-edge",
                                    "--min-dihedral", "--min-angle",  "--option",   "--save",
                                    "--time-limit",   "--max-cells",  "--format"};

std::vector<std::string> split(const std::string& list) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(list);
  while (std::getline(in, item, ','))
    if (!item.empty()) out.push_back(item);
  return out;
}

std::string bad_classes(const engines::EngineRow& row, const char* separator) {
  std::string text;
  for (const ClassCount& c : row.classes)
    if (c.count)
      text += (text.empty() ? "" : separator) + std::string(class_name(c.cell_class)) + " " + std::to_string(c.count);
  return text.empty() ? "none" : text;
}

std::string megabytes(std::size_t bytes) {
  if (!bytes) return "in process";
  std::ostringstream o;
  o << std::fixed << std::setprecision(1) << static_cast<double>(bytes) / (1024.0 * 1024.0) << " MB";
  return o.str();
}

std::string csv_field(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (const char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

}  // namespace

int run_compare_engines(const std::vector<std::string>& argv, std::ostream& out) {
  const Args args(argv, kFlags, kValued);
  args.require_positional(1, "IN");
  const std::string& path = args.positional()[0];
  if (args.flag("--json") && args.flag("--csv")) throw UsageError("--json and --csv exclude each other");
  const std::string ext = io::lower(std::filesystem::path(path).extension().string());
  std::optional<Plc> plc;
  std::optional<Mesh> mesh;
  if (ext == ".poly" || ext == ".node") {
    plc = io::read_poly(path);
  } else {
    mesh = io::read_mesh(path, format_option(args, "--format"), progress_line());
  }
  const int dimension = plc ? plc->dimension : mesh->dimension;
  engines::CompareRequest request;
  if (const auto list = args.value("--engines")) {
    request.engines = split(*list);
    if (request.engines.empty()) throw UsageError("--engines needs a list of engines, e.g. tetgen,netgen");
    for (std::size_t i = 0; i < request.engines.size(); ++i)
      for (std::size_t j = 0; j < i; ++j)
        if (request.engines[i] == request.engines[j])
          throw UsageError("--engines names " + request.engines[i] + " twice");
    for (const std::string& e : request.engines) {
      try {
        (void)engines::make_engine(e);
      } catch (const InvalidArgumentError& error) {
        throw UsageError(error);
      }
    }
  }
  engines::MeshRequest& b = request.bounds;
  b.min_angle = args.real("--min-angle", 0.0, 0.0, 60.0);
  b.radius_edge = args.real("--radius-edge", 0.0, 1.0, 1e9);
  b.min_dihedral = args.real("--min-dihedral", 0.0, 0.0, 70.0);
  b.time_limit = args.real("--time-limit", 0.0, 0.0, 1e9);
  b.max_cells = static_cast<std::size_t>(args.whole(
      "--max-cells", static_cast<std::int64_t>(engines::MeshRequest::kDefaultMaxCells), 0, 1'000'000'000'000));
  const double area = args.real("--max-area", 0.0, 0.0, 1e300), volume = args.real("--max-volume", 0.0, 0.0, 1e300);
  if (area > 0 && dimension == 3) throw UsageError("--max-area is for 2D input (use --max-volume)");
  if (volume > 0 && dimension == 2) throw UsageError("--max-volume is for 3D input (use --max-area)");
  b.max_size = dimension == 2 ? area : volume;
  for (const std::string& kv : args.values("--option")) {
    const auto colon = kv.find(':'), eq = kv.find('=');
    if (colon == std::string::npos || eq == std::string::npos || colon == 0 || eq < colon + 2)
      throw UsageError("--option needs ENGINE:NAME=VALUE, not '" + kv + "'");
    const std::string engine = kv.substr(0, colon), name = kv.substr(colon + 1, eq - colon - 1);
    try {
      const auto known = engines::make_engine(engine)->capabilities().options;
      if (std::find(known.begin(), known.end(), name) == known.end()) {
        std::string list;
        for (const std::string& k : known) list += (list.empty() ? "" : ", ") + k;
        throw UsageError("--option " + kv + ": engine " + engine + " has no option '" + name +
                         "' (it takes: " + (list.empty() ? std::string("none") : list) + ")");
      }
      if (!request.engines.empty() &&
          std::find(request.engines.begin(), request.engines.end(), engine) == request.engines.end())
        throw UsageError("--option " + kv + ": engine " + engine + " is not among --engines");
      request.engine_options[engine][name] = parse_real(kv.substr(eq + 1), "--option " + engine + ":" + name);
    } catch (const InvalidArgumentError& e) {
      throw UsageError(e);
    }
  }
  const auto save = args.value("--save");
  if (save && !std::filesystem::is_directory(*save)) throw UsageError("--save " + *save + ": not a folder");
  const std::vector<engines::EngineRow> rows =
      engines::compare_engines(mesh ? &*mesh : nullptr, plc ? &*plc : nullptr, request, path, nullptr, progress_line());
  end_progress_line();
  bool any = false;
  const std::string stem = std::filesystem::path(path).stem().string();
  for (const auto& row : rows) {
    any = any || row.outcome == engines::EngineRow::Outcome::Meshed;
    if (save && row.mesh)
      io::write_mesh(*row.mesh, (std::filesystem::path(*save) / (stem + "-" + row.engine + ".vtu")).string());
  }
  const char* angle = dimension == 3 ? "dihedral" : "angle";
  if (args.flag("--json")) {
    Json j;
    j.begin_object().key("input").value(path).key("dimension").value(static_cast<long long>(dimension));
    j.key("engines").begin_array();
    for (const auto& row : rows) {
      j.begin_object()
          .key("engine")
          .value(row.engine)
          .key("outcome")
          .value(std::string(engines::outcome_name(row.outcome)));
      if (row.outcome != engines::EngineRow::Outcome::Meshed) {
        j.key("why").value(row.why).end_object();
        continue;
      }
      j.key("options").value(row.report.options);
      j.key("cells").value(static_cast<unsigned long long>(row.cells));
      j.key("vertices").value(static_cast<unsigned long long>(row.vertices));
      j.key(std::string("min_") + angle).value(row.min_angle).key(std::string("max_") + angle).value(row.max_angle);
      j.key("min_shape").value(row.min_shape);
      j.key("bad_classes").begin_object();
      for (const ClassCount& c : row.classes)
        j.key(std::string(class_name(c.cell_class))).value(static_cast<unsigned long long>(c.count));
      j.end_object();
      j.key("seconds").value(row.seconds);
      j.key("peak_bytes").value(static_cast<unsigned long long>(row.peak_bytes));
      j.key("warnings").begin_array();
      for (const auto& w : row.report.warnings) j.value(w);
      j.end_array().end_object();
    }
    j.end_array().end_object();
    out << j.str() << '\n';
    return any ? 0 : 2;
  }
  if (args.flag("--csv")) {
    out << "engine,outcome,cells,vertices,min_" << angle << ",max_" << angle
        << ",min_shape,bad_classes,seconds,peak_bytes,why\n";
    for (const auto& row : rows) {
      const bool ok = row.outcome == engines::EngineRow::Outcome::Meshed;
      out << csv_field(row.engine) << ',' << engines::outcome_name(row.outcome) << ',';
      if (ok)
        out << row.cells << ',' << row.vertices << ',' << number_text(row.min_angle) << ','
            << number_text(row.max_angle) << ',' << number_text(row.min_shape) << ','
            << csv_field(bad_classes(row, "; ")) << ',' << number_text(row.seconds) << ',' << row.peak_bytes << ",\n";
      else
        out << ",,,,,,,," << csv_field(row.why) << '\n';
    }
    return any ? 0 : 2;
  }
  out << path << ": " << rows.size() << " engines\n";
  out << "  " << std::left << std::setw(8) << "engine" << std::right << std::setw(10) << "cells" << std::setw(10)
      << "vertices" << std::setw(18) << (std::string(angle) + " (deg)") << std::setw(11) << "min shape" << std::setw(10)
      << "seconds" << std::setw(13) << "peak memory"
      << "  bad cells\n";
  for (const auto& row : rows) {
    out << "  " << std::left << std::setw(8) << row.engine << std::right;
    if (row.outcome != engines::EngineRow::Outcome::Meshed) {
      out << "  " << engines::outcome_name(row.outcome) << ": " << row.why << '\n';
      continue;
    }
    out << std::setw(10) << row.cells << std::setw(10) << row.vertices << std::setw(18)
        << (fixed(row.min_angle, 2) + " .. " + fixed(row.max_angle, 1)) << std::setw(11) << fixed(row.min_shape, 4)
        << std::setw(10) << fixed(row.seconds, 3) << std::setw(13) << megabytes(row.peak_bytes) << "  "
        << bad_classes(row, ", ") << '\n';
  }
  for (const auto& row : rows)
    for (const auto& w : row.report.warnings) out << "  warning (" << row.engine << "): " << w << '\n';
  return any ? 0 : 2;
}

}  // namespace amesh::cli
