// Helpers shared by the tests: where the shared data is, and small meshes built in code.
#pragma once

#include <QtTest/QtTest>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>

#include "core/mesh.h"

namespace amesh::test {

inline std::string shared_data() { return AMESH_SHARED_DATA; }

inline bool have_shared_data() { return std::filesystem::is_directory(shared_data() + "/meshes"); }

inline std::string shared_file(const std::string& relative) { return shared_data() + "/" + relative; }

// The whole file at `path` as bytes (empty when it cannot be read).
inline std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// One tetrahedron (or triangle) mesh from explicit coordinates.
inline Mesh single_cell(int dimension, std::vector<double> points) {
  Mesh m;
  m.dimension = dimension;
  m.cell_dimension = dimension;
  m.points = std::move(points);
  for (int i = 0; i <= dimension; ++i) m.cells.push_back(i);
  return m;
}

inline Mesh regular_tetrahedron(double scale = 1.0) {
  return single_cell(3, {scale, -scale, -scale, scale, scale, scale, -scale, scale, -scale, -scale, -scale, scale});
}

inline Mesh equilateral_triangle(double scale = 1.0) {
  return single_cell(2, {0, 0, scale, 0, scale / 2, scale * 0.86602540378443864676});
}

// A temporary directory removed with the object.
class TempDir {
 public:
  TempDir() {
    path_ = std::filesystem::temp_directory_path() /
            ("amesh-test-" + std::to_string(::getpid()) + "-" + std::to_string(counter()++));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  static int& counter() {
    static int c = 0;
    return c;
  }
  std::filesystem::path path_;
};

}  // namespace amesh::test

#define AMESH_REQUIRE_SHARED_DATA()                                                                         \
  do {                                                                                                      \
    if (!amesh::test::have_shared_data())                                                                   \
      QSKIP(("shared test data not found at " + amesh::test::shared_data() + " (../shared/data)").c_str()); \
  } while (0)
