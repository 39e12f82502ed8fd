// libFuzzer target for one reader: the input bytes become a file with the reader's extension
// (in /dev/shm when it exists) and are read by the project's reader. Errors of the project's own
// kinds (amesh::Error: a clear message naming the file) are the expected outcome for bad input;
// anything else (a crash, a sanitizer report, another exception, a huge allocation) is a finding.
// Built once per reader with AMESH_FUZZ_EXTENSION set (fuzz/CMakeLists.txt).
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <filesystem>
#include <string>

#include "core/errors.h"
#include "core/io/image_io.h"
#include "core/io/mesh_io.h"
#include "core/io/poly_io.h"
#include "core/io/volume_io.h"

namespace {

const std::string& input_path() {
  static const std::string path = [] {
    const std::string dir =
        std::filesystem::is_directory("/dev/shm") ? "/dev/shm" : std::filesystem::temp_directory_path().string();
    return dir + "/amesh-fuzz-" + std::to_string(::getpid()) + "." AMESH_FUZZ_EXTENSION;
  }();
  return path;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string& path = input_path();
  if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
    if (size > 0) std::fwrite(data, 1, size, f);
    std::fclose(f);
  } else {
    return 0;
  }
  const std::string extension = AMESH_FUZZ_EXTENSION;
  try {
    if (extension == "poly") {
      (void)amesh::io::read_poly(path);
      (void)amesh::io::read_mesh(path);
    } else if (extension == "png" || extension == "jpg" || extension == "bmp" || extension == "tif") {
      (void)amesh::io::read_image(path);
    } else if (extension == "inr" || extension == "nii" || extension == "mha" || extension == "nrrd") {
      // 3D images (gzip-compressed too: the reader goes by the magic bytes, not the name).
      (void)amesh::io::read_volume(path);
    } else {
      (void)amesh::io::read_mesh(path);
    }
  } catch (const amesh::Error&) {
    // the expected answer to bad input
  }
  return 0;
}
