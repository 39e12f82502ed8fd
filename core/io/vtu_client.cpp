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
    using Entry = const plugin::VtuPluginApi* (*)();
    auto matching = [](void* entry) {
      const plugin::VtuPluginApi* a = reinterpret_cast<Entry>(entry)();
      return a && a->version == plugin::kVtuPluginVersion && a->mesh_size == sizeof(Mesh);
    };
    void* entry = open_plugin("libamesh_vtu.so", "amesh_vtu_plugin", matching, why);
    return entry ? reinterpret_cast<Entry>(entry)() : nullptr;
  }();
  if (!loaded)
    throw FileError(
        path + ": .vtu support is not available: the VTK plugin libamesh_vtu.so was not found or not loaded:" + why);
  return *loaded;
}

void rethrow(const plugin::VtuError& e) {
  using plugin::ErrorKind;
  switch (e.kind) {
    case ErrorKind::None:
      return;
    case ErrorKind::Parse:
      throw ParseError(e.file, e.line, e.byte_offset, e.message);
    case ErrorKind::File:
      throw FileError(e.message);
    case ErrorKind::InvalidMesh:
      throw InvalidMeshError(e.message);
    case ErrorKind::InvalidArgument:
      throw InvalidArgumentError(e.message);
    case ErrorKind::OutOfMemory:
      throw std::bad_alloc();
    case ErrorKind::Other:
      throw Error(e.message);
  }
  throw Error("the .vtu plugin returned an unknown error kind " + std::to_string(static_cast<int>(e.kind)));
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
