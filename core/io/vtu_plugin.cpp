// libamesh_vtu.so: VTK's XML I/O behind vtu_plugin.h.
#include "core/io/vtu_plugin.h"

#include <new>
#include <utility>

#include "core/errors.h"
#include "core/io/formats.h"

namespace amesh::io::plugin {
namespace {

VtuError simple(ErrorKind kind, std::string message) {
  VtuError e;
  e.kind = kind;
  e.message = std::move(message);
  return e;
}

template <class Work>
void guarded(VtuError& error, Work&& work) noexcept {
  try {
    try {
      work();
    } catch (const ParseError& e) {
      error = {ErrorKind::Parse, e.problem(), e.file(), e.line(), e.byte_offset()};
    } catch (const FileError& e) {
      error = simple(ErrorKind::File, e.what());
    } catch (const InvalidMeshError& e) {
      error = simple(ErrorKind::InvalidMesh, e.what());
    } catch (const InvalidArgumentError& e) {
      error = simple(ErrorKind::InvalidArgument, e.what());
    } catch (const std::bad_alloc&) {
      error = simple(ErrorKind::OutOfMemory, "out of memory");
    } catch (const std::exception& e) {
      error = simple(ErrorKind::Other, e.what());
    } catch (...) {
      error = simple(ErrorKind::Other, "unknown error in the .vtu plugin");
    }
  } catch (...) {  // copying a message ran out of memory
    error.kind = ErrorKind::OutOfMemory;
  }
}

void read(const std::string& path, Mesh& out, VtuError& error) noexcept {
  guarded(error, [&] { out = read_vtu_with_vtk(path); });
}

void write(const Mesh& mesh, const std::string& path, VtuError& error) noexcept {
  guarded(error, [&] { write_vtu_with_vtk(mesh, path); });
}

constexpr VtuPluginApi kApi{kVtuPluginVersion, sizeof(Mesh), &read, &write};

}  // namespace
}  // namespace amesh::io::plugin

extern "C" __attribute__((visibility("default"))) const amesh::io::plugin::VtuPluginApi* amesh_vtu_plugin() {
  return &amesh::io::plugin::kApi;
}
