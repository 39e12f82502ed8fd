#include "core/classify.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "core/classify_kernel.h"
#include "core/dispatch.h"
#include "core/errors.h"
#include "core/parallel.h"

namespace amesh {

std::string_view class_name(CellClass c) {
  switch (c) {
    case CellClass::Round:
      return "round";
    case CellClass::Dagger:
      return "dagger";
    case CellClass::Blade:
      return "blade";
    case CellClass::Wedge:
      return "wedge";
    case CellClass::Slat:
      return "slat";
    case CellClass::Needle:
      return "needle";
    case CellClass::Spindle:
      return "spindle";
    case CellClass::Spade:
      return "spade";
    case CellClass::Cap:
      return "cap";
    case CellClass::Sliver:
      return "sliver";
  }
  return "?";
}

CellClass parse_cell_class(std::string_view name) {
  for (int i = 0; i <= static_cast<int>(CellClass::Sliver); ++i) {
    if (class_name(static_cast<CellClass>(i)) == name) return static_cast<CellClass>(i);
  }
  throw InvalidArgumentError("unknown cell class '" + std::string(name) +
                             "' (valid: round, dagger, blade, wedge, slat, needle, spindle, spade, cap, sliver)");
}

std::vector<CellClass> classes_for_dimension(int cell_dimension) {
  if (cell_dimension == 2) return {CellClass::Round, CellClass::Dagger, CellClass::Blade};
  return {CellClass::Round,   CellClass::Wedge, CellClass::Slat, CellClass::Needle,
          CellClass::Spindle, CellClass::Spade, CellClass::Cap,  CellClass::Sliver};
}

ClassAndDegree classify_triangle(double a, double b, double c) {
  std::array<double, 3> l{a, b, c};
  std::sort(l.begin(), l.end());
  // Radius ratio 2 r_in / r_circ from the sides: (b+c-a)(c+a-b)(a+b-c) / (abc).
  const double product = l[0] * l[1] * l[2];
  const double rho =
      product > 0.0 ? std::max(0.0, (l[1] + l[2] - l[0]) * (l[2] + l[0] - l[1]) * (l[0] + l[1] - l[2]) / product) : 0.0;
  if (rho >= 0.5) return {CellClass::Round, static_cast<float>(100.0 * std::min(rho, 1.0))};
  // Angles opposite the sorted sides are sorted the same way: a1 is opposite l1, a2 opposite l2.
  // Law of cosines; a side opposite two zero-length sides has the angle 180 degrees (or 0 when all
  // three vanish).
  auto cosine_opposite = [](double opposite, double s1, double s2) {
    const double denom = 2.0 * s1 * s2;
    if (!(denom > 0.0)) return opposite > 0.0 ? -1.0 : 1.0;
    return std::clamp((s1 * s1 + s2 * s2 - opposite * opposite) / denom, -1.0, 1.0);
  };
  double angles[2] = {cosine_opposite(l[1], l[0], l[2]), cosine_opposite(l[2], l[0], l[1])};
  detail::acos_many(angles, angles, 2);
  const double a1 = angles[0];
  const double a2 = angles[1];
  const double dagger = detail::one_minus_ratio(l[0], l[1]);
  const double blade = detail::one_minus_ratio(a1, a2);
  if (dagger >= blade) return {CellClass::Dagger, static_cast<float>(100.0 * std::clamp(dagger, 0.0, 1.0))};
  return {CellClass::Blade, static_cast<float>(100.0 * std::clamp(blade, 0.0, 1.0))};
}

Classification classify_cells(const Mesh& mesh) {
  Classification out;
  out.cell_dimension = mesh.cell_dimension;
  const std::size_t n = mesh.cell_count();
  out.classes.resize(n);
  out.degrees.resize(n);
  out.degenerate.resize(n);
  dispatch_simplex(mesh.cell_dimension, mesh.dimension, [&](auto p, auto d) {
    constexpr int P = p;
    constexpr int D = d;
    parallel_for_chunks(n, [&](std::size_t b, std::size_t e) {
      for (std::size_t c = b; c < e; ++c) {
        const auto v = simplex::load<P, D>(mesh.points.data(), mesh.cells.data() + c * (P + 1));
        const auto r = detail::classify_simplex<P, D>(v, simplex::analyse<P, D>(v));
        out.classes[c] = r.cell_class;
        out.degrees[c] = r.degree;
        out.degenerate[c] = r.degenerate ? 1 : 0;
      }
    });
  });
  return out;
}

std::vector<ClassCount> class_counts(const Classification& classification) {
  std::array<std::size_t, 10> counts{};
  for (CellClass c : classification.classes) ++counts[static_cast<std::size_t>(c)];
  std::vector<ClassCount> out;
  const double total = static_cast<double>(classification.classes.size());
  for (CellClass c : classes_for_dimension(classification.cell_dimension)) {
    const std::size_t k = counts[static_cast<std::size_t>(c)];
    out.push_back({c, k, total > 0 ? 100.0 * static_cast<double>(k) / total : 0.0});
  }
  return out;
}

std::size_t degenerate_count(const Classification& classification) {
  return static_cast<std::size_t>(std::count(classification.degenerate.begin(), classification.degenerate.end(), 1));
}

std::vector<Index> filter_cells(const Classification& classification, const std::vector<CellClass>& classes,
                                double min_degree) {
  std::array<bool, 10> wanted{};
  for (CellClass c : classes) wanted[static_cast<std::size_t>(c)] = true;
  std::vector<Index> out;
  for (std::size_t i = 0; i < classification.classes.size(); ++i) {
    if (wanted[static_cast<std::size_t>(classification.classes[i])] && classification.degrees[i] >= min_degree) {
      out.push_back(static_cast<Index>(i));
    }
  }
  return out;
}

}  // namespace amesh
