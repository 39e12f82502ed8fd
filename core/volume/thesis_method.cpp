#include "core/volume/thesis_method.h"

#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <mutex>

#include "core/engines/mesher.h"
#include "core/numbers.h"
#include "core/parallel.h"
#include "core/topology.h"
#include "core/volume/voxel_raster.h"

namespace amesh::volume {
namespace {

using detail::code_value;

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

// The 3x3x3 block: position n = (dx+1) + 3 (dy+1) + 9 (dz+1); 13 is the centre.
struct CubeTables {
  std::vector<int> adjacent26[27];  // 26-neighbours of n inside the block, the centre excluded
  std::vector<int> adjacent6[27];   // 6-neighbours of n among the 18-neighbourhood, the centre excluded
  bool in18[27]{};                  // n is a face or edge neighbour of the centre
  std::uint32_t in18_mask = 0;      // the same as a 27-bit set
  CubeTables() {
    auto at = [](int x, int y, int z) { return (x + 1) + 3 * (y + 1) + 9 * (z + 1); };
    for (int z = -1; z <= 1; ++z)
      for (int y = -1; y <= 1; ++y)
        for (int x = -1; x <= 1; ++x) {
          const int n = at(x, y, z);
          in18[n] = n != 13 && std::abs(x) + std::abs(y) + std::abs(z) <= 2;
          in18_mask |= static_cast<std::uint32_t>(in18[n]) << n;
          for (int c = -1; c <= 1; ++c)
            for (int b = -1; b <= 1; ++b)
              for (int a = -1; a <= 1; ++a) {
                const int u = x + a, v = y + b, w = z + c;
                if ((a == 0 && b == 0 && c == 0) || std::abs(u) > 1 || std::abs(v) > 1 || std::abs(w) > 1) continue;
                const int m = at(u, v, w);
                if (m == 13) continue;
                adjacent26[n].push_back(m);
                if (std::abs(a) + std::abs(b) + std::abs(c) == 1) adjacent6[n].push_back(m);
              }
        }
  }
};

const CubeTables& cube_tables() {
  static const CubeTables tables;
  return tables;
}

// Reads the region codes fast: the bytes of an 8-bit image, else a 32-bit copy.
class Codes {
 public:
  explicit Codes(const Volume& v) {
    if (v.type == VoxelType::U8) {
      bytes_ = v.bytes.data();
      return;
    }
    wide_.resize(v.voxel_count());
    parallel_for_chunks(wide_.size(), [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) wide_[i] = code_value(v.at(i));
    });
  }
  std::uint32_t operator[](std::size_t i) const { return bytes_ ? bytes_[i] : wide_[i]; }

 private:
  const std::uint8_t* bytes_ = nullptr;
  std::vector<std::uint32_t> wide_;
};

void check_input(const ThesisInput& in) {
  if (!in.codes || !is_integer(in.codes->type) || !in.codes->consistent())
    throw InvalidArgumentError("the thesis method needs an integer image of region codes");
  if (in.grey && (in.grey->dims != in.codes->dims || !in.grey->consistent()))
    throw InvalidArgumentError("the grey values and the region codes differ in size");
  if (!(in.tolerance >= 0)) throw InvalidArgumentError("the contrast tolerance must be >= 0");
}

// The importance of voxel (i, j, k): code(v) and grey(v) read voxel v.
template <class CodeAt, class GreyAt>
std::uint8_t importance(const std::array<std::int64_t, 3>& dims, std::int64_t i, std::int64_t j, std::int64_t k,
                        const CodeAt& code, const GreyAt& grey, bool use_grey, double tolerance) {
  const std::int64_t nx = dims[0], ny = dims[1], nz = dims[2];
  const auto v = static_cast<std::size_t>((k * ny + j) * nx + i);
  const std::uint32_t c = code(v);
  if (c == 0) return 0;
  if (i == 0 || j == 0 || k == 0 || i == nx - 1 || j == ny - 1 || k == nz - 1) return 2;
  const std::size_t sy = static_cast<std::size_t>(nx), sz = static_cast<std::size_t>(nx * ny);
  const std::size_t n[6] = {v - 1, v + 1, v - sy, v + sy, v - sz, v + sz};
  std::uint8_t out = 0;
  const double g = use_grey ? grey(v) : 0.0;
  for (const std::size_t u : n) {
    const std::uint32_t cu = code(u);
    if (cu == 0) return 2;
    if (use_grey ? std::abs(grey(u) - g) > tolerance : cu != c) out = 1;
  }
  return out;
}

}  // namespace

double grey_tolerance(VoxelType type, double min, double max, double threshold_percent) {
  if (!(threshold_percent >= 0 && threshold_percent <= 100))
    throw InvalidArgumentError("threshold " + number_text(threshold_percent) + " % is outside 0..100 %");
  if (type == VoxelType::U8 || type == VoxelType::I8) return threshold_percent * 256.0 / 100.0;
  return threshold_percent * (max - min) / 100.0;
}

double grey_tolerance(const Volume& grey, double threshold_percent) {
  if (grey.type == VoxelType::U8 || grey.type == VoxelType::I8)
    return grey_tolerance(grey.type, 0, 255, threshold_percent);
  const VolumeSummary s = summarize(grey);
  return grey_tolerance(grey.type, s.min, s.max, threshold_percent);
}

std::vector<std::uint8_t> important_voxels(const ThesisInput& in) {
  check_input(in);
  const Volume& v = *in.codes;
  const Codes codes(v);
  std::vector<float> grey;
  if (in.grey) {
    grey.resize(v.voxel_count());
    parallel_for_chunks(grey.size(), [&](std::size_t b, std::size_t e) {
      for (std::size_t i = b; i < e; ++i) grey[i] = static_cast<float>(in.grey->at(i));
    });
  }
  std::vector<std::uint8_t> out(v.voxel_count());
  const auto code = [&](std::size_t i) { return codes[i]; };
  const auto value = [&](std::size_t i) { return static_cast<double>(grey[i]); };
  parallel_for_chunks(
      static_cast<std::size_t>(v.dims[2]),
      [&](std::size_t k0, std::size_t k1) {
        for (auto k = static_cast<std::int64_t>(k0); k < static_cast<std::int64_t>(k1); ++k)
          for (std::int64_t j = 0; j < v.dims[1]; ++j)
            for (std::int64_t i = 0; i < v.dims[0]; ++i)
              out[v.index(i, j, k)] = importance(v.dims, i, j, k, code, value, in.grey != nullptr, in.tolerance);
      },
      1);
  return out;
}

std::vector<std::uint8_t> important_voxels_slice(const ThesisInput& in, int axis, std::int64_t index) {
  check_input(in);
  const Volume& v = *in.codes;
  if (axis < 0 || axis > 2) throw InvalidArgumentError("the slice axis must be 0, 1 or 2");
  const auto across = static_cast<std::size_t>(axis);
  if (index < 0 || index >= v.dims[across])
    throw InvalidArgumentError("slice " + std::to_string(index) + " is outside 0.." +
                               std::to_string(v.dims[across] - 1));
  const std::size_t first = axis == 0 ? 1 : 0, second = axis == 2 ? 1 : 2;
  const auto code = [&](std::size_t i) {
    return v.type == VoxelType::U8 ? std::uint32_t{v.bytes[i]} : code_value(v.at(i));
  };
  // Rounded to float, as important_voxels stores the values: the overlay and the mesh agree.
  const auto value = [&](std::size_t i) { return static_cast<double>(static_cast<float>(in.grey->at(i))); };
  const std::int64_t n1 = v.dims[first], n2 = v.dims[second];
  std::vector<std::uint8_t> out(static_cast<std::size_t>(n1 * n2));
  std::array<std::int64_t, 3> at{};
  at[across] = index;
  for (std::int64_t b = 0; b < n2; ++b)
    for (std::int64_t a = 0; a < n1; ++a) {
      at[first] = a;
      at[second] = b;
      out[static_cast<std::size_t>(b * n1 + a)] =
          importance(v.dims, at[0], at[1], at[2], code, value, in.grey != nullptr, in.tolerance);
    }
  return out;
}

namespace {

// The connected components (counted up to 2) of the block positions in `members` (a 27-bit set)
// joined by `adjacent`, counting only components that hold one of `starts`.
int components(std::uint32_t members, const std::vector<int> (&adjacent)[27], const int* starts, int count) {
  std::uint32_t seen = 0;
  int stack[27];
  int found = 0;
  for (int k = 0; k < count; ++k) {
    const int s = starts[k];
    if (!((members >> s) & 1u) || ((seen >> s) & 1u)) continue;
    if (++found > 1) return found;
    int top = 0;
    stack[top++] = s;
    seen |= 1u << s;
    while (top) {
      for (const int m : adjacent[stack[--top]])
        if (((members >> m) & 1u) && !((seen >> m) & 1u)) {
          seen |= 1u << m;
          stack[top++] = m;
        }
    }
  }
  return found;
}

}  // namespace

bool simple_voxel(std::uint32_t cube) {
  const CubeTables& t = cube_tables();
  static constexpr int all[27] = {0,  1,  2,  3,  4,  5,  6,  7,  8,  9,  10, 11, 12, 13,
                                  14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26};
  static constexpr int faces[6] = {4, 10, 12, 14, 16, 22};
  // One 26-connected foreground component among the 26 neighbours, and one 6-connected background
  // component in the 18-neighbourhood touching the centre's faces.
  const std::uint32_t foreground = cube & ((1u << 27) - 1) & ~(1u << 13);
  const std::uint32_t background = ~cube & t.in18_mask;
  return components(foreground, t.adjacent26, all, 27) == 1 && components(background, t.adjacent6, faces, 6) == 1;
}

int thin_voxels(std::vector<std::uint8_t>& m, const std::array<std::int64_t, 3>& dims, int iterations,
                const CancelFlag* cancel) {
  if (iterations < 0) throw InvalidArgumentError("thinning iterations must be >= 0");
  if (dims[0] < 1 || dims[1] < 1 || dims[2] < 1 ||
      m.size() !=
          static_cast<std::size_t>(dims[0]) * static_cast<std::size_t>(dims[1]) * static_cast<std::size_t>(dims[2]))
    throw InvalidArgumentError("thinning: the mask's size does not match the image");
  if (iterations == 0) return 0;
  const std::ptrdiff_t sx = 1, sy = dims[0], sz = dims[0] * dims[1];
  const std::ptrdiff_t axis_step[3] = {sx, sy, sz};
  std::ptrdiff_t offset[27];
  for (int z = -1; z <= 1; ++z)
    for (int y = -1; y <= 1; ++y)
      for (int x = -1; x <= 1; ++x) offset[(x + 1) + 3 * (y + 1) + 9 * (z + 1)] = x * sx + y * sy + z * sz;
  // Candidates: the 1-voxels. A 1-voxel is not on the image's border (importance gives those 2),
  // so its whole 3x3x3 block lies inside the image.
  // (A 1-voxel on the border, which importance never makes, is left as it is.)
  std::vector<std::ptrdiff_t> candidates;
  for (std::int64_t k = 1; k + 1 < dims[2]; ++k)
    for (std::int64_t j = 1; j + 1 < dims[1]; ++j)
      for (std::int64_t i = 1; i + 1 < dims[0]; ++i) {
        const std::ptrdiff_t v = i * sx + j * sy + k * sz;
        if (m[static_cast<std::size_t>(v)] == 1) candidates.push_back(v);
      }
  auto coordinate = [&](std::ptrdiff_t v, int axis) {
    return axis == 0 ? v % sy : axis == 1 ? (v / sy) % dims[1] : v / sz;
  };
  auto cube = [&](std::ptrdiff_t v) {
    std::uint32_t code = 0;
    for (int n = 0; n < 27; ++n)
      code |= static_cast<std::uint32_t>(m[static_cast<std::size_t>(v + offset[n])] != 0) << n;
    return code;
  };
  // One voxel thick along an axis other than `axis`: part of a sheet or a line, kept.
  auto thin_across = [&](std::ptrdiff_t v, int axis) {
    for (int a = 0; a < 3; ++a)
      if (a != axis && !m[static_cast<std::size_t>(v + axis_step[a])] && !m[static_cast<std::size_t>(v - axis_step[a])])
        return true;
    return false;
  };
  std::vector<std::uint8_t> start;
  // A voxel of a band two voxels thick along some axis at the start of the round (open on one
  // side, its neighbour on the other side open beyond): a sharp edge, not peeled (as in 2D).
  auto sharp_edge = [&](std::ptrdiff_t v) {
    for (int side = 0; side < 6; ++side) {
      const int axis = side / 2;
      const std::ptrdiff_t e = (side % 2 ? -1 : 1) * axis_step[axis];
      if (start[static_cast<std::size_t>(v + e)] || !start[static_cast<std::size_t>(v - e)]) continue;
      const std::int64_t beyond = coordinate(v, axis) + (side % 2 ? 2 : -2);
      if (beyond < 0 || beyond >= dims[static_cast<std::size_t>(axis)] || !start[static_cast<std::size_t>(v - 2 * e)])
        return true;
    }
    return false;
  };
  int effective = 0;
  for (int iteration = 0; iteration < iterations && !candidates.empty(); ++iteration) {
    check_cancel(cancel);
    start = m;
    bool removed = false;
    for (int side = 0; side < 6; ++side) {
      const int axis = side / 2;
      const std::ptrdiff_t d = (side % 2 ? -1 : 1) * axis_step[axis];
      // Marked in parallel against the state at the start of the sub-iteration, in order ...
      std::vector<std::uint8_t> marked(candidates.size());
      parallel_for_chunks(candidates.size(), [&](std::size_t b, std::size_t e) {
        for (std::size_t c = b; c < e; ++c) {
          const std::ptrdiff_t v = candidates[c];
          if (m[static_cast<std::size_t>(v + d)] || !m[static_cast<std::size_t>(v - d)]) continue;
          if (sharp_edge(v) || thin_across(v, axis) || !simple_voxel(cube(v))) continue;
          marked[c] = 1;
        }
      });
      // ... and each deletion re-checked against the deletions already made.
      for (std::size_t c = 0; c < candidates.size(); ++c) {
        if (!marked[c]) continue;
        const std::ptrdiff_t v = candidates[c];
        if (thin_across(v, axis) || !simple_voxel(cube(v))) continue;
        m[static_cast<std::size_t>(v)] = 0;
        removed = true;
      }
      std::erase_if(candidates, [&](std::ptrdiff_t v) { return m[static_cast<std::size_t>(v)] == 0; });
    }
    if (!removed) break;
    ++effective;
  }
  return effective;
}

ThesisMesh thesis_mesh(const ThesisInput& in, int thinning_iterations, std::size_t max_cells, double time_limit,
                       const CancelFlag* cancel, Progress* progress) {
  check_input(in);
  const Volume& v = *in.codes;
  for (const std::int64_t d : v.dims)
    if (d < 2)
      throw InvalidArgumentError(v.source + ": the thesis method needs at least two voxels along every axis (" +
                                 std::to_string(v.dims[0]) + " x " + std::to_string(v.dims[1]) + " x " +
                                 std::to_string(v.dims[2]) + ")");
  ThesisMesh out;
  auto t = Clock::now();
  if (progress) progress->stage("important voxels", 0, 0.1);
  std::vector<std::uint8_t> mask = important_voxels(in);
  for (const std::uint8_t x : mask) {
    out.important += x == 1;
    out.boundary += x == 2;
  }
  out.stages.emplace_back("important voxels", seconds_since(t));
  check_cancel(cancel);
  t = Clock::now();
  if (progress) progress->stage("thinning", 0.1, 0.3);
  out.thinning = thin_voxels(mask, v.dims, thinning_iterations, cancel);
  out.stages.emplace_back("thinning", seconds_since(t));
  // The points: the kept voxels' centres and the corners of the image's box.
  engines::MeshRequest request;
  request.triangulation = engines::Triangulation::Delaunay;
  request.input.dimension = 3;
  request.max_cells = max_cells;
  request.time_limit = time_limit;
  std::vector<std::size_t> voxel_of;  // the voxel of each point
  for (std::size_t i = 0; i < mask.size(); ++i)
    if (mask[i]) voxel_of.push_back(i);
  out.kept = voxel_of.size();
  if (out.kept == 0)
    throw InvalidArgumentError(v.source + ": no voxel is meshed (every label ignored, or none above the isovalue)");
  const std::int64_t nx = v.dims[0], ny = v.dims[1], nz = v.dims[2];
  for (const std::int64_t k : {std::int64_t{0}, nz - 1})
    for (const std::int64_t j : {std::int64_t{0}, ny - 1})
      for (const std::int64_t i : {std::int64_t{0}, nx - 1}) {
        const std::size_t corner = v.index(i, j, k);
        if (!mask[corner]) voxel_of.push_back(corner);
      }
  mask = {};
  // The engine sees index * spacing with the spacing rounded to 20 significant bits: every such
  // product is exact, so voxel centres that lie in one plane (any plane, not only the axis
  // planes) are exactly coplanar and no flat tetrahedron stands on them. The origin and the exact
  // spacing come back afterwards.
  std::array<double, 3> step{};
  for (std::size_t a = 0; a < 3; ++a) {
    int e = 0;
    std::frexp(v.spacing[a], &e);
    step[a] = std::ldexp(std::round(std::ldexp(v.spacing[a], 20 - e)), e - 20);
  }
  request.input.points.reserve(3 * voxel_of.size());
  for (const std::size_t p : voxel_of) {
    const std::int64_t i = static_cast<std::int64_t>(p) % nx, j = (static_cast<std::int64_t>(p) / nx) % ny,
                       k = static_cast<std::int64_t>(p) / (nx * ny);
    request.input.points.push_back(static_cast<double>(i) * step[0]);
    request.input.points.push_back(static_cast<double>(j) * step[1]);
    request.input.points.push_back(static_cast<double>(k) * step[2]);
  }
  check_cancel(cancel);
  t = Clock::now();
  if (progress) {  // TetGen reports nothing while it runs: the bar is busy
    progress->stage("Delaunay tetrahedralisation", 0.3, 0.8);
    progress->stage_of_unknown_length("Delaunay tetrahedralisation of " + std::to_string(voxel_of.size()) + " points");
  }
  const auto engine = engines::make_engine("tetgen");
  engines::MeshResult delaunay = engine->mesh(request, cancel);
  request = {};
  out.stages.emplace_back("delaunay", seconds_since(t));
  t = Clock::now();
  if (progress) progress->stage("labelling the cells", 0.8, 0.9);
  Mesh& d = delaunay.mesh;
  for (std::size_t p = 0; p < d.vertex_count(); ++p)
    for (std::size_t a = 0; a < 3; ++a) {
      double& x = d.points[3 * p + a];
      x = v.origin[a] + std::round(x / step[a]) * v.spacing[a];
    }
  // Every cell's region: the code of the voxel nearest its centroid; cells outside are dropped.
  out.mesh = detail::keep_labelled_cells(std::move(d), v, out.dropped_cells);
  // The grey values' range: the colours' scale and the PSNR's peak (one pass over the image).
  const VolumeSummary range = in.grey ? summarize(*in.grey) : VolumeSummary{};
  if (in.grey) {
    // Every vertex stands on a voxel centre (a kept voxel or a corner of the box): its value.
    Attribute value{"value", 1, {}};
    value.values.resize(out.mesh.vertex_count());
    for (std::size_t p = 0; p < value.values.size(); ++p) {
      std::array<std::int64_t, 3> at{};
      for (std::size_t a = 0; a < 3; ++a) {
        const double x = std::round((out.mesh.points[3 * p + a] - v.origin[a]) / v.spacing[a]);
        at[a] = static_cast<std::int64_t>(std::clamp(x, 0.0, static_cast<double>(v.dims[a] - 1)));
      }
      value.values[p] = in.grey->at(at[0], at[1], at[2]);
    }
    // And as grey colours over the image's value range, so that the studio's image colouring
    // draws the interpolation the PSNR measures (as the 2D pipeline's vertex colours do).
    const double span = range.max > range.min ? range.max - range.min : 1.0;
    Attribute colour{kColourAttribute, 4, {}};
    colour.values.reserve(4 * value.values.size());
    for (const double x : value.values) {
      const double g = std::clamp(255.0 * (x - range.min) / span, 0.0, 255.0);
      colour.values.insert(colour.values.end(), {g, g, g, 255.0});
    }
    out.mesh.set_vertex_attribute(std::move(value));
    out.mesh.set_vertex_attribute(std::move(colour));
  }
  out.stages.emplace_back("cell labels", seconds_since(t));
  if (in.grey) {
    t = Clock::now();
    if (progress) progress->stage("PSNR of the interpolated values", 0.9, 1.0);
    // The linearly interpolated value at every voxel centre in a cell (the first cell where a
    // centre lies on a shared face: the interpolation is continuous there).
    const std::vector<double>& value = out.mesh.find_vertex_attribute("value")->values;
    std::vector<float> estimate(v.voxel_count(), std::numeric_limits<float>::quiet_NaN());
    const std::vector<detail::RasterCell> raster = detail::raster_cells(v, out.mesh);
    detail::scan_cells(v, raster, [&](std::size_t c, std::size_t voxel, double l1, double l2, double l3) {
      float& slot = estimate[voxel];
      if (!std::isnan(slot)) return;
      const Index* q = &out.mesh.cells[4 * c];
      slot = static_cast<float>(
          (1 - l1 - l2 - l3) * value[static_cast<std::size_t>(q[0])] + l1 * value[static_cast<std::size_t>(q[1])] +
          l2 * value[static_cast<std::size_t>(q[2])] + l3 * value[static_cast<std::size_t>(q[3])]);
    });
    const Codes codes(v);
    std::mutex merge;
    double sum = 0;
    std::size_t count = 0;
    parallel_for_chunks(estimate.size(), [&](std::size_t b, std::size_t e) {
      double s = 0;
      std::size_t n = 0;
      for (std::size_t i = b; i < e; ++i) {
        if (std::isnan(estimate[i]) || !codes[i]) continue;
        const double diff = static_cast<double>(estimate[i]) - in.grey->at(i);
        s += diff * diff;
        ++n;
      }
      std::lock_guard<std::mutex> lock(merge);
      sum += s;
      count += n;
    });
    const double peak = in.grey->type == VoxelType::U8 ? 255.0 : std::max(range.max - range.min, 1e-300);
    out.psnr_voxels = count;
    const double mse = count ? sum / static_cast<double>(count) : 0;
    out.psnr = mse > 0 ? 10 * std::log10(peak * peak / mse) : std::numeric_limits<double>::infinity();
    out.stages.emplace_back("psnr", seconds_since(t));
  }
  return out;
}

}  // namespace amesh::volume
