// .vtu files through the plugin libamesh_vtu.so (vtu_plugin.h), opened on first use.
#include <new>

#include "core/errors.h"
#include "core/io/formats.h"
#include "core/io/plugin_loader.h"
#include "core/io/vtu_plugin.h"

namespace amesh::io {
namespace {

const plugin::VtuPluginApi& api(const std::string& path) {
  static std::string why;
  static const plugin::VtuPluginApi* loaded = [] {
    auto* entry = reinterpret_cast<const plugin::VtuPluginApi* (*)()>(open_plugin("libamesh_vtu.so", "amesh_vtu_plugin", why));
    const plugin::VtuPluginApi* a = entry ? entry() : nullptr;
    if (entry && (!a || a->version != plugin::kVtuPluginVersion)) {
      why = "\n  libamesh_vtu.so: not a matching .vtu plugin (another build?)";
      a = nullptr;
    }
    return a;
  }();
  if (!loaded) throw FileError(path + ": .vtu support is not available: the VTK plugin libamesh_vtu.so was not found or not loaded:" + why);
  return *loaded;
}

void rethrow(const plugin::VtuError& e) {
  using plugin::ErrorKind;
  switch (e.kind) {
    case ErrorKind::None: return;
    case ErrorKind::Parse: throw ParseError(e.file, e.line, e.byte_offset, e.message);
    case ErrorKind::File: throw FileError(e.message);
    case ErrorKind::InvalidMesh: throw InvalidMeshError(e.message);
    case ErrorKind::InvalidArgument: throw InvalidArgumentError(e.message);
    case ErrorKind::OutOfMemory: throw std::bad_alloc();
    case ErrorKind::Other: throw Error(e.message);
  }
}

}  // namespace

Mesh read_vtu(const std::string& path) {
  const auto& vtu = api(path);
  Mesh mesh;
  plugin::VtuError error;
  vtu.read(path, mesh, error);
  rethrow(error);
  return mesh;
}

void write_vtu(const Mesh& mesh, const std::string& path) {
  const auto& vtu = api(path);
  plugin::VtuError error;
  vtu.write(mesh, path, error);
  rethrow(error);
}

}  // namespace amesh::io
