#include "cli/report.h"

#include "core/numbers.h"
#include "core/geometry.h"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <map>
#include <sstream>

#include "core/errors.h"
#include "core/io/mesh_io.h"

namespace amesh::cli {

std::string fixed(double x, int digits) {
  if (!std::isfinite(x)) return x > 0 ? "inf" : (x < 0 ? "-inf" : "nan");
  if (std::fabs(x) >= 1e9) return number_text(x);  // (not hundreds of digits)
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << x;
  return s.str();
}

std::string plural_cells(const Mesh& m) { return std::string(cell_kind_plural(m.cell_dimension)); }

void print_bar_row(std::ostream& out, const std::string& label, std::int64_t count, std::int64_t total,
                   std::int64_t peak) {
  const int width =
      peak > 0 ? static_cast<int>(std::lround(40.0 * static_cast<double>(count) / static_cast<double>(peak))) : 0;
  const double percent = total > 0 ? 100.0 * static_cast<double>(count) / static_cast<double>(total) : 0.0;
  out << "  " << std::left << std::setw(20) << label << std::right << std::setw(10) << count << std::setw(8)
      << fixed(percent, 1) << " %  " << std::string(static_cast<std::size_t>(width), '#') << '\n';
}

void print_histogram(std::ostream& out, const Histogram& h, int digits) {
  std::int64_t total = h.below + h.above;
  std::int64_t peak = 0;
  for (auto c : h.counts) {
    total += c;
    peak = std::max(peak, c);
  }
  if (h.below > 0) print_bar_row(out, "< " + fixed(h.lower, digits), h.below, total, peak);
  for (std::size_t i = 0; i < h.counts.size(); ++i) {
    const double lo = h.lower + static_cast<double>(i) * h.bin_width();
    const double hi = lo + h.bin_width();
    const bool last = i + 1 == h.counts.size();
    print_bar_row(out, "[" + fixed(lo, digits) + ", " + fixed(hi, digits) + (last ? "]" : ")"), h.counts[i], total,
                  peak);
  }
  if (h.above > 0) print_bar_row(out, "> " + fixed(h.upper, digits), h.above, total, peak);
}

void histogram_json(Json& j, const Histogram& h) {
  j.begin_object();
  j.key("lower").value(h.lower);
  j.key("upper").value(h.upper);
  j.key("bin_width").value(h.bin_width());
  j.key("counts").begin_array();
  for (auto c : h.counts) j.value(static_cast<long long>(c));
  j.end_array();
  j.key("below").value(static_cast<long long>(h.below));
  j.key("above").value(static_cast<long long>(h.above));
  j.end_object();
}

void classes_json(Json& j, const Classification& c) {
  j.key("classes").begin_array();
  for (const ClassCount& k : class_counts(c)) {
    j.begin_object();
    j.key("class").value(std::string(class_name(k.cell_class)));
    j.key("count").value(static_cast<unsigned long long>(k.count));
    j.key("percent").value(k.percent);
    j.end_object();
  }
  j.end_array();
  j.key("degenerate").value(static_cast<unsigned long long>(degenerate_count(c)));
}

void print_classes(std::ostream& out, const Classification& c) {
  const auto counts = class_counts(c);
  std::int64_t peak = 0;
  for (const auto& k : counts) peak = std::max<std::int64_t>(peak, static_cast<std::int64_t>(k.count));
  // Mean degree per class tells how pronounced the class is.
  std::map<CellClass, std::pair<double, std::size_t>> degree;
  for (std::size_t i = 0; i < c.classes.size(); ++i) {
    auto& d = degree[c.classes[i]];
    d.first += c.degrees[i];
    ++d.second;
  }
  out << "  " << std::left << std::setw(20) << "class" << std::right << std::setw(10) << "cells" << std::setw(10)
      << "share"
      << "  mean degree\n";
  for (const auto& k : counts) {
    const auto& d = degree[k.cell_class];
    out << "  " << std::left << std::setw(20) << class_name(k.cell_class) << std::right << std::setw(10) << k.count
        << std::setw(8) << fixed(k.percent, 1) << " %  "
        << (d.second ? fixed(d.first / static_cast<double>(d.second), 1) + " %" : std::string("-")) << '\n';
  }
  out << "  degenerate (zero measure): " << degenerate_count(c) << '\n';
}

std::string mesh_headline(const std::string& path, const Mesh& m) {
  std::ostringstream s;
  s << path << ": " << m.cell_count() << ' ' << plural_cells(m) << ", " << m.vertex_count() << " vertices in R^"
    << m.dimension;
  return s.str();
}

void describe_cell(std::ostream& out, const Mesh& m, std::size_t cell, const CellEvaluation& e) {
  const auto k = static_cast<std::size_t>(m.vertices_per_cell());
  const auto d = static_cast<std::size_t>(m.dimension);
  out << "  worst cell " << cell;
  if (m.has_regions()) out << " (region " << m.regions[cell] << ")";
  out << ": class " << class_name(e.classification.classes[cell]) << " " << fixed(e.classification.degrees[cell], 1)
      << " %" << (e.classification.degenerate[cell] ? ", degenerate" : "") << "; "
      << (m.cell_dimension == 3 ? "dihedral" : "angles") << ' ' << fixed(e.min_angle[cell], 2) << " .. "
      << fixed(e.max_angle[cell], 2) << " deg\n";
  for (std::size_t i = 0; i < k; ++i) {
    const auto v = static_cast<std::size_t>(m.cells[cell * k + i]);
    out << "    vertex " << v << " (";
    for (std::size_t x = 0; x < d; ++x) out << (x ? ", " : "") << m.points[v * d + x];
    out << ")\n";
  }
}

std::optional<io::MeshFormat> format_option(const Args& args, const char* name) {
  const auto v = args.value(name);
  if (!v) return std::nullopt;
  try {
    return io::parse_format_name(*v);
  } catch (const InvalidArgumentError& e) {
    throw UsageError(e);
  }
}

}  // namespace amesh::cli

namespace amesh::cli {

std::string orientation_note(const Mesh& m) {
  const OrientationCount o = count_orientations(m);
  if (o.consistently_flipped())
    return "  note: every cell is negatively oriented (consistently flipped): evaluated as its mirror, hull facing "
           "outward\n";
  if (o.mixed())
    return "  warning: " + std::to_string(std::min(o.negative, o.positive)) + " of " + std::to_string(m.cell_count()) +
           " cells are inverted (oriented against the others)\n";
  return {};
}

}  // namespace amesh::cli
