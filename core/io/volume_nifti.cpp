// NIfTI-1 (.nii, or .nii.gz compressed as a whole), either byte order: a 3D image or one frame of
// a 4D one, placed by the sform or the qform, scaled values as float32.
#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>

#include "core/errors.h"
#include "core/io/formats.h"
#include "core/io/volume_formats.h"

namespace amesh::io::detail {
namespace {

template <class T>
T field(const unsigned char* h, std::size_t at, bool swap) {
  T v;
  std::memcpy(&v, h + at, sizeof(T));
  if (swap) {
    auto* b = reinterpret_cast<unsigned char*>(&v);
    std::reverse(b, b + sizeof(T));
  }
  return v;
}

}  // namespace

Volume read_nifti(Input& in, const VolumeReadOptions& options) {
  const std::string& path = in.path();
  unsigned char h[348];
  if (in.read(h, sizeof h) != sizeof h) fail(path, "the NIfTI header is truncated (348 bytes needed)");
  bool swap = false;
  if (field<std::int32_t>(h, 0, false) != 348) {
    if (field<std::int32_t>(h, 0, true) != 348) fail(path, "not a NIfTI-1 file (sizeof_hdr is not 348)");
    swap = true;
  }
  const std::string magic(reinterpret_cast<const char*>(h + 344), 3);
  if (magic == "ni1")
    fail(path, "a NIfTI header/image pair (.hdr + .img) is not supported: convert it to a single .nii file");
  if (magic != "n+1") fail(path, "not a NIfTI-1 file (no \"n+1\" magic at byte 344)");
  std::int16_t dim[8];
  for (int k = 0; k < 8; ++k) dim[k] = field<std::int16_t>(h, 40 + 2 * static_cast<std::size_t>(k), swap);
  if (dim[0] < 1 || dim[0] > 7)
    fail(path, "dim[0] = " + std::to_string(dim[0]) + " is not a number of dimensions (1..7)");
  Volume v;
  v.source = path;
  v.dims = {dim[1], dim[0] >= 2 ? dim[2] : 1, dim[0] >= 3 ? dim[3] : 1};
  std::int64_t frames = 1;
  for (int k = 4; k <= dim[0]; ++k) {
    if (dim[k] < 1) fail(path, "dim[" + std::to_string(k) + "] = " + std::to_string(dim[k]) + " is not positive");
    frames *= dim[k];
  }
  check_dims(path, v.dims, frames);
  const auto datatype = field<std::int16_t>(h, 70, swap);
  switch (datatype) {
    case 2:
      v.type = VoxelType::U8;
      break;
    case 4:
      v.type = VoxelType::I16;
      break;
    case 8:
      v.type = VoxelType::I32;
      break;
    case 16:
      v.type = VoxelType::F32;
      break;
    case 64:
      v.type = VoxelType::F64;
      break;
    case 256:
      v.type = VoxelType::I8;
      break;
    case 512:
      v.type = VoxelType::U16;
      break;
    case 768:
      v.type = VoxelType::U32;
      break;
    default:
      fail(path, "NIfTI datatype " + std::to_string(datatype) +
                     " is not supported (8/16/32-bit integers, float32 and float64 are; RGB, complex and 64-bit "
                     "integers are not)");
  }
  std::int64_t frame = 0;
  if (frames > 1) {
    if (!options.frame)
      fail(path, "a 4D image with " + std::to_string(frames) + " frames of " + dims_text(v.dims) +
                     " voxels: choose one (--frame N, 0-based)");
    frame = *options.frame;
    if (frame < 0 || frame >= frames)
      fail(path, "frame " + std::to_string(frame) + " does not exist (the image has " + std::to_string(frames) +
                     " frames, 0.." + std::to_string(frames - 1) + ")");
  }
  const std::array<float, 3> pix{field<float>(h, 80, swap), field<float>(h, 84, swap), field<float>(h, 88, swap)};
  for (int k = 0; k < 3; ++k)
    v.spacing[static_cast<std::size_t>(k)] =
        std::abs(pix[static_cast<std::size_t>(k)]) > 0 ? std::abs(pix[static_cast<std::size_t>(k)]) : 1.0;
  if (dim[0] < 3) v.spacing[2] = 1.0;
  if (options.spacing) v.spacing = *options.spacing;
  check_spacing(path, v.spacing);
  // The voxel-to-world map: the sform (any affine; used when it is a rotation and scaling), else
  // the qform (a quaternion, always rigid), else none (the axes as they are).
  const auto sform = field<std::int16_t>(h, 254, swap), qform = field<std::int16_t>(h, 252, swap);
  bool placed = false;
  if (sform > 0) {
    std::array<double, 9> axes{};  // axis a's world vector: column a of the srow rows
    for (std::size_t r = 0; r < 3; ++r)
      for (std::size_t a = 0; a < 3; ++a) axes[3 * a + r] = field<float>(h, 280 + 16 * r + 4 * a, swap);
    std::array<double, 3> lengths{};
    try {
      v.direction = volume::direction_from_axes(axes, &lengths);
      if (!options.spacing && dim[0] >= 3) v.spacing = lengths;
      v.origin = {field<float>(h, 280 + 12, swap), field<float>(h, 296 + 12, swap), field<float>(h, 312 + 12, swap)};
      placed = true;
    } catch (const InvalidArgumentError& e) {
      if (!(qform > 0)) fail(path, std::string("the sform's directions ") + e.what());
    }
  }
  if (!placed && qform > 0) {
    const double b = field<float>(h, 256, swap), c = field<float>(h, 260, swap), d = field<float>(h, 264, swap);
    const double qfac = field<float>(h, 76, swap) < 0 ? -1.0 : 1.0;
    if (!std::isfinite(b) || !std::isfinite(c) || !std::isfinite(d) || b * b + c * c + d * d > 1.0 + 1e-6)
      fail(path, "the qform's quaternion (" + format_double(b) + ", " + format_double(c) + ", " + format_double(d) +
                     ") is not a rotation");
    const double a = std::sqrt(std::max(0.0, 1.0 - (b * b + c * c + d * d)));
    // The quaternion's rotation matrix (NIfTI-1's formula), the third column times qfac; given
    // here as its columns (each axis' vector).
    const std::array<double, 9> axes{
        a * a + b * b - c * c - d * d, 2 * (b * c + a * d),           2 * (b * d - a * c),
        2 * (b * c - a * d),           a * a + c * c - b * b - d * d, 2 * (c * d + a * b),
        qfac * 2 * (b * d + a * c),    qfac * 2 * (c * d - a * b),    qfac * (a * a + d * d - c * c - b * b)};
    try {
      v.direction = volume::direction_from_axes(axes);
    } catch (const InvalidArgumentError& e) {
      fail(path, std::string("the qform's directions ") + e.what());
    }
    v.origin = {field<float>(h, 268, swap), field<float>(h, 272, swap), field<float>(h, 276, swap)};
  }
  check_spacing(path, v.spacing);
  for (const double o : v.origin)
    if (!std::isfinite(o)) fail(path, "the origin (qoffset or srow) is not finite");
  const float offset = field<float>(h, 108, swap);
  if (!(offset >= 348) || offset > 1e12f) fail(path, "vox_offset " + format_double(offset) + " lies inside the header");
  const std::uint64_t frame_bytes = static_cast<std::uint64_t>(v.voxel_count()) * volume::voxel_bytes(v.type);
  if (!in.skip(static_cast<std::uint64_t>(offset) - 348 + static_cast<std::uint64_t>(frame) * frame_bytes))
    fail(path, "the data is truncated: it ends before the voxels of frame " + std::to_string(frame));
  read_voxels(in, v, swap != (std::endian::native == std::endian::big));
  // Scaled values (scl_slope, scl_inter) become float32, unless the scaling is the identity.
  const float slope = field<float>(h, 112, swap), inter = field<float>(h, 116, swap);
  if (std::isfinite(slope) && std::isfinite(inter) && slope != 0 && !(slope == 1 && inter == 0)) {
    Volume scaled = volume::make_volume(v.dims, VoxelType::F32);
    scaled.spacing = v.spacing;
    scaled.origin = v.origin;
    scaled.source = v.source;
    for (std::size_t i = 0; i < v.voxel_count(); ++i) volume::set_voxel(scaled, i, v.at(i) * slope + inter);
    return scaled;
  }
  return v;
}

}  // namespace amesh::io::detail
