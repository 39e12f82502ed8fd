#include "core/volume/volume.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <unordered_map>

#include "core/errors.h"
#include "core/mesh.h"

namespace amesh::volume {
namespace {

template <class T>
T load(const std::uint8_t* p) {
  T value;
  std::memcpy(&value, p, sizeof(T));
  return value;
}

template <class T>
void store_integer(std::uint8_t* p, double value) {
  const double lo = static_cast<double>(std::numeric_limits<T>::lowest());
  const double hi = static_cast<double>(std::numeric_limits<T>::max());
  const T v = static_cast<T>(std::isfinite(value) ? std::clamp(std::round(value), lo, hi) : 0.0);
  std::memcpy(p, &v, sizeof(T));
}

// Calls f(values, count) with the voxels as their own type.
template <class F>
void for_values(const Volume& v, F&& f) {
  const std::uint8_t* b = v.bytes.data();
  const std::size_t n = v.voxel_count();
  auto typed = [&](auto tag) {
    using T = decltype(tag);
    std::vector<T> chunk(std::min<std::size_t>(n, 1 << 16));
    for (std::size_t start = 0; start < n; start += chunk.size()) {
      const std::size_t m = std::min(chunk.size(), n - start);
      std::memcpy(chunk.data(), b + start * sizeof(T), m * sizeof(T));
      f(chunk.data(), m);
    }
  };
  switch (v.type) {
    case VoxelType::U8:
      f(b, n);  // bytes are the values
      break;
    case VoxelType::I8:
      typed(std::int8_t{});
      break;
    case VoxelType::U16:
      typed(std::uint16_t{});
      break;
    case VoxelType::I16:
      typed(std::int16_t{});
      break;
    case VoxelType::U32:
      typed(std::uint32_t{});
      break;
    case VoxelType::I32:
      typed(std::int32_t{});
      break;
    case VoxelType::F32:
      typed(float{});
      break;
    case VoxelType::F64:
      typed(double{});
      break;
  }
}

}  // namespace

std::string_view voxel_type_name(VoxelType type) {
  switch (type) {
    case VoxelType::U8:
      return "uint8";
    case VoxelType::I8:
      return "int8";
    case VoxelType::U16:
      return "uint16";
    case VoxelType::I16:
      return "int16";
    case VoxelType::U32:
      return "uint32";
    case VoxelType::I32:
      return "int32";
    case VoxelType::F32:
      return "float32";
    case VoxelType::F64:
      return "float64";
  }
  return "?";
}

std::size_t voxel_bytes(VoxelType type) {
  switch (type) {
    case VoxelType::U8:
    case VoxelType::I8:
      return 1;
    case VoxelType::U16:
    case VoxelType::I16:
      return 2;
    case VoxelType::U32:
    case VoxelType::I32:
    case VoxelType::F32:
      return 4;
    case VoxelType::F64:
      return 8;
  }
  return 1;
}

bool is_integer(VoxelType type) { return type != VoxelType::F32 && type != VoxelType::F64; }

double Volume::at(std::size_t v) const {
  const std::uint8_t* p = bytes.data() + v * voxel_bytes(type);
  switch (type) {
    case VoxelType::U8:
      return *p;
    case VoxelType::I8:
      return load<std::int8_t>(p);
    case VoxelType::U16:
      return load<std::uint16_t>(p);
    case VoxelType::I16:
      return load<std::int16_t>(p);
    case VoxelType::U32:
      return load<std::uint32_t>(p);
    case VoxelType::I32:
      return load<std::int32_t>(p);
    case VoxelType::F32:
      return load<float>(p);
    case VoxelType::F64:
      return load<double>(p);
  }
  return 0;
}

Volume make_volume(std::array<std::int64_t, 3> dims, VoxelType type) {
  double count = 1;
  for (const std::int64_t d : dims) {
    if (d < 1) throw InvalidArgumentError("a volume needs at least one voxel along each axis");
    count *= static_cast<double>(d);
  }
  if (count > static_cast<double>(kMaxVoxels))
    throw InvalidArgumentError("a volume of " + std::to_string(dims[0]) + " x " + std::to_string(dims[1]) + " x " +
                               std::to_string(dims[2]) + " voxels is larger than the " + std::to_string(kMaxVoxels) +
                               " voxels this program handles");
  Volume v;
  v.dims = dims;
  v.type = type;
  v.bytes.assign(v.voxel_count() * voxel_bytes(type), 0);
  return v;
}

void set_voxel(Volume& volume, std::size_t v, double value) {
  std::uint8_t* p = volume.bytes.data() + v * voxel_bytes(volume.type);
  switch (volume.type) {
    case VoxelType::U8:
      store_integer<std::uint8_t>(p, value);
      break;
    case VoxelType::I8:
      store_integer<std::int8_t>(p, value);
      break;
    case VoxelType::U16:
      store_integer<std::uint16_t>(p, value);
      break;
    case VoxelType::I16:
      store_integer<std::int16_t>(p, value);
      break;
    case VoxelType::U32:
      store_integer<std::uint32_t>(p, value);
      break;
    case VoxelType::I32:
      store_integer<std::int32_t>(p, value);
      break;
    case VoxelType::F32: {
      const auto f = static_cast<float>(value);
      std::memcpy(p, &f, 4);
      break;
    }
    case VoxelType::F64:
      std::memcpy(p, &value, 8);
      break;
  }
}

VolumeSummary summarize(const Volume& volume) {
  VolumeSummary s;
  s.dims = volume.dims;
  s.spacing = volume.spacing;
  s.origin = volume.origin;
  s.direction = volume.direction;
  s.type = volume.type;
  if (volume.type == VoxelType::U8) {
    // Bytes: a histogram in four interleaved counters (no dependency between neighbours), the
    // range from it.
    std::array<std::array<std::size_t, 256>, 4> h{};
    const std::uint8_t* b = volume.bytes.data();
    const std::size_t n = volume.voxel_count();
    std::size_t i = 0;
    for (; i + 4 <= n; i += 4) {
      ++h[0][b[i]];
      ++h[1][b[i + 1]];
      ++h[2][b[i + 2]];
      ++h[3][b[i + 3]];
    }
    for (; i < n; ++i) ++h[0][b[i]];
    bool any = false;
    for (std::size_t k = 0; k < 256; ++k) {
      const std::size_t count = h[0][k] + h[1][k] + h[2][k] + h[3][k];
      if (!count) continue;
      if (!any) s.min = static_cast<double>(k);
      any = true;
      s.max = static_cast<double>(k);
      s.labels.push_back({static_cast<std::int64_t>(k), count, static_cast<double>(count) * volume.voxel_volume()});
    }
    return s;
  }
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  const bool integer = is_integer(volume.type);
  // Integer types: a histogram (direct for 8 bits, a map for wider types).
  std::array<std::size_t, 256> small{};
  std::unordered_map<std::int64_t, std::size_t> counts;
  for_values(volume, [&](const auto* values, std::size_t n) {
    using T = std::remove_cv_t<std::remove_pointer_t<decltype(values)>>;
    for (std::size_t i = 0; i < n; ++i) {
      const auto x = static_cast<double>(values[i]);
      if constexpr (std::is_floating_point_v<T>) {
        if (!std::isfinite(x)) {
          ++s.non_finite;
          continue;
        }
      }
      lo = std::min(lo, x);
      hi = std::max(hi, x);
      if constexpr (std::is_same_v<T, std::uint8_t>) {
        ++small[values[i]];
      } else if constexpr (std::is_integral_v<T>) {
        if (counts.size() <= VolumeSummary::kMaxListedLabels || counts.count(static_cast<std::int64_t>(values[i])))
          ++counts[static_cast<std::int64_t>(values[i])];
        else
          s.labels_truncated = true;
      }
    }
  });
  s.min = std::isfinite(lo) ? lo : 0;
  s.max = std::isfinite(hi) ? hi : 0;
  if (integer) {
    if (volume.type == VoxelType::U8)
      for (std::size_t k = 0; k < small.size(); ++k)
        if (small[k]) counts[static_cast<std::int64_t>(k)] = small[k];
    std::map<std::int64_t, std::size_t> sorted(counts.begin(), counts.end());
    while (sorted.size() > VolumeSummary::kMaxListedLabels) {
      sorted.erase(std::prev(sorted.end()));
      s.labels_truncated = true;
    }
    for (const auto& [label, n] : sorted)
      s.labels.push_back({label, n, static_cast<double>(n) * volume.voxel_volume()});
  }
  return s;
}

std::array<double, 9> direction_from_axes(const std::array<double, 9>& axes, std::array<double, 3>* lengths) {
  std::array<double, 9> d{};
  std::array<double, 3> len{};
  for (std::size_t a = 0; a < 3; ++a) {
    const double* v = &axes[3 * a];
    len[a] = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    if (!(len[a] > 0) || !std::isfinite(len[a]))
      throw InvalidArgumentError("of axis " + std::to_string(a) + " has no length");
    for (std::size_t r = 0; r < 3; ++r) d[3 * r + a] = v[r] / len[a];
  }
  // Orthogonal within float precision (files store them as float32 text or binary).
  for (std::size_t a = 0; a < 3; ++a)
    for (std::size_t b = a + 1; b < 3; ++b) {
      double dot = 0;
      for (std::size_t r = 0; r < 3; ++r) dot += d[3 * r + a] * d[3 * r + b];
      if (std::abs(dot) > 1e-4)
        throw InvalidArgumentError("of axes " + std::to_string(a) + " and " + std::to_string(b) +
                                   " are not orthogonal (a sheared grid is not read)");
    }
  // Straightened (Gram-Schmidt, the third axis the cross product with its own sign): files store
  // float32, and the placement inverts by the transpose.
  auto column = [&d](std::size_t a) { return std::array<double, 3>{d[a], d[3 + a], d[6 + a]}; };
  auto set_column = [&d](std::size_t a, const std::array<double, 3>& v) {
    for (std::size_t r = 0; r < 3; ++r) d[3 * r + a] = v[r];
  };
  auto unit = [](std::array<double, 3> v) {
    const double n = std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    for (double& x : v) x /= n;
    return v;
  };
  const std::array<double, 3> ax = unit(column(0));
  std::array<double, 3> ay = column(1);
  const double along = ay[0] * ax[0] + ay[1] * ax[1] + ay[2] * ax[2];
  for (std::size_t k = 0; k < 3; ++k) ay[k] -= along * ax[k];
  ay = unit(ay);
  std::array<double, 3> az{ax[1] * ay[2] - ax[2] * ay[1], ax[2] * ay[0] - ax[0] * ay[2], ax[0] * ay[1] - ax[1] * ay[0]};
  const std::array<double, 3> given = column(2);
  if (az[0] * given[0] + az[1] * given[1] + az[2] * given[2] < 0)
    for (double& c : az) c = -c;
  set_column(0, ax);
  set_column(1, ay);
  set_column(2, az);
  // Exact zeros and ones where float noise made them almost so: an axis-aligned file stays
  // axis_aligned().
  for (double& x : d) {
    if (std::abs(x) < 1e-7) x = 0;
    if (std::abs(std::abs(x) - 1) < 1e-7) x = x > 0 ? 1 : -1;
  }
  if (lengths) *lengths = len;
  return d;
}

namespace {

double determinant(const std::array<double, 9>& m) {
  return m[0] * (m[4] * m[8] - m[5] * m[7]) - m[1] * (m[3] * m[8] - m[5] * m[6]) + m[2] * (m[3] * m[7] - m[4] * m[6]);
}

void move_points(const Volume& volume, Mesh& mesh, const std::array<double, 9>& m) {
  if (mesh.dimension != 3) throw InvalidMeshError("a volume's mesh must lie in 3D");
  const auto& o = volume.origin;
  for (std::size_t p = 0; p < mesh.points.size(); p += 3) {
    const double x = mesh.points[p] - o[0], y = mesh.points[p + 1] - o[1], z = mesh.points[p + 2] - o[2];
    for (std::size_t r = 0; r < 3; ++r) mesh.points[p + r] = o[r] + m[3 * r] * x + m[3 * r + 1] * y + m[3 * r + 2] * z;
  }
  // A reflection turns positive tetrahedra (and triangles' normals) inside out: swap two vertices.
  if (determinant(m) < 0 && mesh.cell_dimension >= 2) {
    const auto n = static_cast<std::size_t>(mesh.vertices_per_cell());
    for (std::size_t c = 0; c + n <= mesh.cells.size(); c += n) std::swap(mesh.cells[c], mesh.cells[c + 1]);
  }
}

}  // namespace

void place_in_world(const Volume& volume, Mesh& mesh) {
  if (!volume.axis_aligned()) move_points(volume, mesh, volume.direction);
}

void to_axis_frame(const Volume& volume, Mesh& mesh) {
  if (volume.axis_aligned()) return;
  std::array<double, 9> t{};  // the inverse of an orthonormal matrix is its transpose
  for (std::size_t r = 0; r < 3; ++r)
    for (std::size_t c = 0; c < 3; ++c) t[3 * r + c] = volume.direction[3 * c + r];
  move_points(volume, mesh, t);
}

}  // namespace amesh::volume
