// A 3D image (DOMAIN.md's image meshing lifted to stacks: CT, MRI, segmentations): voxels on a
// regular grid, x fastest, then y, then z, with the spacing and origin of the file. Voxel (i, j, k)
// has its centre at origin + D * ((i, j, k) * spacing), D the direction matrix (its columns the
// world directions of the three axes; the identity unless the file says otherwise: NIfTI's qform
// or sform, NRRD's space directions, MetaImage's TransformMatrix). The methods mesh in the axes'
// frame (origin + (i, j, k) * spacing); place_in_world turns the result. The values keep
// their type (8/16/32-bit integers, float, double): labels stay exact and a 512^3 8-bit volume
// costs 134 MB, not half a gigabyte.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace amesh {
struct Mesh;
}

namespace amesh::volume {

enum class VoxelType : std::uint8_t { U8, I8, U16, I16, U32, I32, F32, F64 };

std::string_view voxel_type_name(VoxelType type);  // "uint8", "int16", "float32", ...
std::size_t voxel_bytes(VoxelType type);
bool is_integer(VoxelType type);

// The largest volume read or made: 2^31 voxels (a 1290^3 cube; 2 GB at 8 bits). A larger one is
// refused before any voxel is stored.
inline constexpr std::size_t kMaxVoxels = std::size_t{1} << 31;

struct Volume {
  std::array<std::int64_t, 3> dims{0, 0, 0};  // voxels along x, y, z
  std::array<double, 3> spacing{1, 1, 1};     // voxel size along x, y, z (> 0)
  std::array<double, 3> origin{0, 0, 0};      // centre of voxel (0, 0, 0)
  // Row-major 3x3, orthonormal (a rotation, perhaps with a reflection); column a: axis a's direction.
  std::array<double, 9> direction{1, 0, 0, 0, 1, 0, 0, 0, 1};
  VoxelType type = VoxelType::U8;
  std::vector<std::uint8_t> bytes;  // voxel_count() * voxel_bytes(type), native byte order
  std::string source;               // file name or description, for messages

  std::size_t voxel_count() const {
    return static_cast<std::size_t>(dims[0]) * static_cast<std::size_t>(dims[1]) * static_cast<std::size_t>(dims[2]);
  }
  std::size_t index(std::int64_t i, std::int64_t j, std::int64_t k) const {
    return static_cast<std::size_t>((k * dims[1] + j) * dims[0] + i);
  }
  // The value of voxel `v` (an index as index() gives).
  double at(std::size_t v) const;
  double at(std::int64_t i, std::int64_t j, std::int64_t k) const { return at(index(i, j, k)); }
  double voxel_volume() const { return spacing[0] * spacing[1] * spacing[2]; }
  bool consistent() const { return bytes.size() == voxel_count() * voxel_bytes(type); }
  bool axis_aligned() const { return direction == std::array<double, 9>{1, 0, 0, 0, 1, 0, 0, 0, 1}; }
};

// The direction matrix of three axis vectors (each a row here, as the files list them), each
// divided by its length; `lengths` gets those lengths. Throws InvalidArgumentError (its text
// completes "the directions ...") when a vector has no length or they are not orthogonal (a
// sheared grid, which no method here meshes).
std::array<double, 9> direction_from_axes(const std::array<double, 9>& axes, std::array<double, 3>* lengths = nullptr);

// A mesh made in the volume's axis frame (origin + index * spacing) moved to the world: each
// point p becomes origin + D (p - origin); a reflection (det D < 0) also reverses each cell's
// orientation so that volumes stay positive. to_axis_frame is the inverse (for measuring a mesh
// in the world against the voxels). Nothing happens for an axis-aligned volume.
void place_in_world(const Volume& volume, Mesh& mesh);
void to_axis_frame(const Volume& volume, Mesh& mesh);

// A volume of the given size and type, every voxel 0. Throws InvalidArgumentError for a size
// outside 1..kMaxVoxels.
Volume make_volume(std::array<std::int64_t, 3> dims, VoxelType type);
// Sets voxel v (rounded and clamped to the type's range for integer types).
void set_voxel(Volume& volume, std::size_t v, double value);

struct LabelCount {
  std::int64_t label = 0;
  std::size_t voxels = 0;
  double volume = 0;  // voxels * voxel volume
};

struct VolumeSummary {
  std::array<std::int64_t, 3> dims{};
  std::array<double, 3> spacing{}, origin{};
  std::array<double, 9> direction{1, 0, 0, 0, 1, 0, 0, 0, 1};
  VoxelType type = VoxelType::U8;
  double min = 0, max = 0;         // over finite values
  std::size_t non_finite = 0;      // NaN / inf voxels (float types)
  std::vector<LabelCount> labels;  // integer types: every value present, ascending
  bool labels_truncated = false;   // more than kMaxListedLabels distinct values
  static constexpr std::size_t kMaxListedLabels = 4096;
};

VolumeSummary summarize(const Volume& volume);

}  // namespace amesh::volume
