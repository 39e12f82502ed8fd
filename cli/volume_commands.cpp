#include "cli/volume_commands.h"

#include <cmath>
#include <sstream>

#include "cli/json.h"
#include "cli/report.h"
#include "core/errors.h"
#include "core/numbers.h"
#include "core/volume/volume.h"

namespace amesh::cli {
namespace {

std::string thousands(std::size_t n) {
  std::string digits = std::to_string(n), out;
  for (std::size_t k = 0; k < digits.size(); ++k) {
    if (k > 0 && (digits.size() - k) % 3 == 0) out += ',';
    out += digits[k];
  }
  return out;
}

// Six significant digits: what a reader compares (the JSON keeps every digit).
std::string sig(double x) {
  std::ostringstream out;
  out.precision(6);
  out << x;
  return out.str();
}

}  // namespace

io::VolumeReadOptions volume_options(const Args& args) {
  io::VolumeReadOptions o;
  if (const auto s = args.value("--spacing")) {
    std::vector<double> parts;
    std::stringstream in(*s);
    for (std::string item; std::getline(in, item, ',');) {
      try {
        std::size_t used = 0;
        const double x = std::stod(item, &used);
        if (used != item.size()) throw std::invalid_argument("");
        parts.push_back(x);
      } catch (const std::exception&) {
        throw UsageError("--spacing " + *s + ": \"" + item + "\" is not a number");
      }
    }
    if (parts.size() != 1 && parts.size() != 3) throw UsageError("--spacing takes one number or three (X,Y,Z)");
    for (const double x : parts)
      if (!(std::isfinite(x) && x > 0 && x < 1e300)) throw UsageError("--spacing " + *s + ": sizes must be positive");
    o.spacing = parts.size() == 1 ? std::array<double, 3>{parts[0], parts[0], parts[0]}
                                  : std::array<double, 3>{parts[0], parts[1], parts[2]};
  }
  if (args.value("--frame")) o.frame = args.integer("--frame", 0, 0, 1'000'000'000);
  return o;
}

int print_volume_info(std::ostream& out, const std::string& path, const io::VolumeReadOptions& options, bool json) {
  const volume::Volume v = io::read_volume(path, options);
  const volume::VolumeSummary s = volume::summarize(v);
  const std::string format = io::volume_format(path);
  if (json) {
    Json j;
    j.begin_object().key("file").value(path).key("kind").value("volume").key("format").value(format);
    j.key("dims").begin_array();
    for (const auto d : s.dims) j.value(static_cast<long long>(d));
    j.end_array().key("spacing").begin_array();
    for (const double x : s.spacing) j.value(x);
    j.end_array().key("origin").begin_array();
    for (const double x : s.origin) j.value(x);
    j.end_array();
    j.key("voxel_type").value(std::string(volume::voxel_type_name(s.type)));
    j.key("voxels").value(static_cast<unsigned long long>(v.voxel_count()));
    j.key("min").value(s.min).key("max").value(s.max);
    j.key("non_finite").value(static_cast<unsigned long long>(s.non_finite));
    if (volume::is_integer(s.type)) {
      j.key("labels").begin_array();
      for (const auto& l : s.labels)
        j.begin_object()
            .key("label")
            .value(static_cast<long long>(l.label))
            .key("voxels")
            .value(static_cast<unsigned long long>(l.voxels))
            .key("volume")
            .value(l.volume)
            .end_object();
      j.end_array().key("labels_truncated").value(s.labels_truncated);
    }
    j.end_object();
    out << j.str() << '\n';
    return 0;
  }
  out << path << ": 3D image (" << format << "), " << s.dims[0] << " x " << s.dims[1] << " x " << s.dims[2]
      << " voxels of " << volume::voxel_type_name(s.type) << '\n';
  out << "  spacing   " << sig(s.spacing[0]) << " " << sig(s.spacing[1]) << " " << sig(s.spacing[2]) << '\n';
  out << "  origin    " << sig(s.origin[0]) << " " << sig(s.origin[1]) << " " << sig(s.origin[2]) << '\n';
  out << "  extent    " << sig(s.spacing[0] * static_cast<double>(s.dims[0])) << " x "
      << sig(s.spacing[1] * static_cast<double>(s.dims[1])) << " x "
      << sig(s.spacing[2] * static_cast<double>(s.dims[2])) << " (voxel volume " << sig(v.voxel_volume()) << ")\n";
  out << "  values    " << sig(s.min) << " .. " << sig(s.max);
  if (s.non_finite) out << " (" << s.non_finite << " voxels NaN or infinite)";
  out << '\n';
  if (volume::is_integer(s.type)) {
    out << "  labels    " << s.labels.size() << (s.labels_truncated ? "+ (only the first are listed)" : "") << '\n';
    for (const auto& l : s.labels)
      out << "    " << l.label << ": " << thousands(l.voxels) << " voxels, volume " << sig(l.volume) << " ("
          << fixed(100.0 * static_cast<double>(l.voxels) / static_cast<double>(v.voxel_count()), 2) << " %)\n";
  }
  return 0;
}

}  // namespace amesh::cli
