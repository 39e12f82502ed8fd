// 3D images on the command line: what `amesh info` prints of a volume (dimensions, spacing,
// value range, every label with its voxels and volume), and the --spacing / --frame options the
// volume commands share.
#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "cli/args.h"
#include "core/io/volume_io.h"

namespace amesh::cli {

// --spacing X[,Y,Z] (one number: the same along every axis) and --frame N.
io::VolumeReadOptions volume_options(const Args& args);
int run_volume(const std::vector<std::string>& argv, std::ostream& out);
extern const char* const kVolumeHelp;
int print_volume_info(std::ostream& out, const std::string& path, const io::VolumeReadOptions& options, bool json);

}  // namespace amesh::cli
