// libamesh_vtu.so: VTK's XML I/O behind vtu_plugin.h.
#include "core/io/vtu_plugin.h"

#include <new>

#include "core/errors.h"
#include "core/io/formats.h"

namespace amesh::io::plugin {
namespace {

template <class Work>
void guarded(VtuError& error, Work&& work) {
  try {
    work();
  } catch (const ParseError& e) {
    error = {ErrorKind::Parse, e.problem(), e.file(), e.line(), e.byte_offset()};
  } catch (const FileError& e) {
    error = {ErrorKind::File, e.what()};
  } catch (const InvalidMeshError& e) {
    error = {ErrorKind::InvalidMesh, e.what()};
  } catch (const InvalidArgumentError& e) {
    error = {ErrorKind::InvalidArgument, e.what()};
  } catch (const std::bad_alloc&) {
    error = {ErrorKind::OutOfMemory, "out of memory"};
  } catch (const std::exception& e) {
    error = {ErrorKind::Other, e.what()};
  }
}

void read(const std::string& path, Mesh& out, VtuError& error) {
  guarded(error, [&] { out = read_vtu_with_vtk(path); });
}

void write(const Mesh& mesh, const std::string& path, VtuError& error) {
  guarded(error, [&] { write_vtu_with_vtk(mesh, path); });
}

constexpr VtuPluginApi kApi{kVtuPluginVersion, &read, &write};

}  // namespace
}  // namespace amesh::io::plugin

extern "C" __attribute__((visibility("default"))) const amesh::io::plugin::VtuPluginApi* amesh_vtu_plugin() {
  return &amesh::io::plugin::kApi;
}
