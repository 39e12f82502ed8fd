#include "core/io/mesh_io.h"

#include <charconv>
#include <limits>
#include <cmath>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>

#include "core/errors.h"
#include "core/io/text_reader.h"
#include "core/io/formats.h"

namespace amesh::io {

const std::vector<FormatInfo>& mesh_formats() {
  static const std::vector<FormatInfo> formats{
      {MeshFormat::Vtu, "vtu", ".vtu", "VTK XML unstructured grid", "all cells, regions, every attribute"},
      {MeshFormat::VtkLegacy, "vtk", ".vtk", "legacy VTK", "all cells, regions, every attribute"},
      {MeshFormat::Msh41, "msh4", ".msh", "Gmsh 4.1 ASCII", "all cells, regions (physical tags)"},
      {MeshFormat::Msh22, "msh2", ".msh", "Gmsh 2.2 ASCII", "all cells, regions (physical tags)"},
      {MeshFormat::Msh41Binary, "msh4-binary", ".msh", "Gmsh 4.1 binary", "all cells, regions (physical tags)"},
      {MeshFormat::Msh22Binary, "msh2-binary", ".msh", "Gmsh 2.2 binary", "all cells, regions (physical tags)"},
      {MeshFormat::TetGen, "node", ".node", "TetGen/Triangle .node/.ele/.face",
       "tetrahedra, 2D triangles (.ele), surfaces (.face); regions"},
      {MeshFormat::Poly, "poly", ".poly", "TetGen/Triangle .poly", "surfaces (facets), 2D segments (PSLG); regions"},
      {MeshFormat::Medit, "mesh", ".mesh", "Medit", "tetrahedra, triangles, edges; regions (refs)"},
      {MeshFormat::Off, "off", ".off", "Object File Format", "surfaces"},
      {MeshFormat::Obj, "obj", ".obj", "Wavefront OBJ", "surfaces; regions (groups)"},
      {MeshFormat::StlBinary, "stl", ".stl", "STL binary", "surfaces"},
      {MeshFormat::StlAscii, "stl-ascii", ".stl", "STL ASCII", "surfaces; regions (solids)"},
      {MeshFormat::PlyBinary, "ply", ".ply", "PLY binary little endian",
       "surfaces; regions, vertex colours, cell attributes"},
      {MeshFormat::PlyAscii, "ply-ascii", ".ply", "PLY ASCII", "surfaces; regions, vertex colours, cell attributes"},
  };
  return formats;
}

const FormatInfo& format_info(MeshFormat format) {
  for (const FormatInfo& f : mesh_formats()) {
    if (f.format == format) return f;
  }
  throw InvalidArgumentError("unknown mesh format");
}

MeshFormat format_for_path(const std::string& path) {
  if (path.empty()) throw InvalidArgumentError("the file name is empty");
  const std::string ext = lower(std::filesystem::path(path).extension().string());
  if (ext == ".vtu") return MeshFormat::Vtu;
  if (ext == ".vtk") return MeshFormat::VtkLegacy;
  if (ext == ".msh") return MeshFormat::Msh41;
  if (ext == ".node" || ext == ".ele" || ext == ".face") return MeshFormat::TetGen;
  if (ext == ".poly") return MeshFormat::Poly;
  if (ext == ".mesh") return MeshFormat::Medit;
  if (ext == ".off") return MeshFormat::Off;
  if (ext == ".obj") return MeshFormat::Obj;
  if (ext == ".stl") return MeshFormat::StlBinary;
  if (ext == ".ply") return MeshFormat::PlyBinary;
  throw InvalidArgumentError(path + ": unknown mesh file extension '" + ext +
                             "' (known: .vtu .vtk .msh .node .ele .face .poly .mesh .off .obj .stl .ply)");
}

MeshFormat detect_format(const std::string& path) {
  const MeshFormat by_extension = format_for_path(path);
  std::error_code status_error;
  if (!std::filesystem::is_regular_file(path, status_error)) return by_extension;  // (never open a FIFO to look)
  std::ifstream in(path, std::ios::binary);
  char buffer[512] = {};
  in.read(buffer, sizeof buffer);
  const std::string_view head(buffer, static_cast<std::size_t>(std::max<std::streamsize>(in.gcount(), 0)));
  switch (by_extension) {
    case MeshFormat::Msh41: {
      // "$MeshFormat\n<version> <file type> <data size>"
      const auto at = head.find("$MeshFormat");
      if (at == std::string_view::npos) return by_extension;
      double version = 0;
      int binary = 0;
      if (std::sscanf(std::string(head.substr(at + 11, 64)).c_str(), "%lf %d", &version, &binary) != 2)
        return by_extension;
      if (version < 4.0) return binary ? MeshFormat::Msh22Binary : MeshFormat::Msh22;
      return binary ? MeshFormat::Msh41Binary : MeshFormat::Msh41;
    }
    case MeshFormat::PlyBinary:
      return head.find("format ascii") != std::string_view::npos ? MeshFormat::PlyAscii : MeshFormat::PlyBinary;
    case MeshFormat::StlBinary: {
      // Binary: 80-byte header, a count, 50 bytes per triangle; some binary files begin with
      // "solid" too, so the size decides first.
      std::error_code ec;
      const auto size = std::filesystem::file_size(path, ec);
      if (!ec && head.size() >= 84) {
        std::uint32_t count = 0;
        std::memcpy(&count, buffer + 80, 4);
        if (size == 84 + 50ull * count) return MeshFormat::StlBinary;
      }
      return head.substr(0, 5) == "solid" ? MeshFormat::StlAscii : MeshFormat::StlBinary;
    }
    default:
      return by_extension;
  }
}

MeshFormat parse_format_name(std::string_view name) {
  for (const FormatInfo& f : mesh_formats()) {
    if (f.name == name) return f.format;
  }
  if (name == "msh") return MeshFormat::Msh41;
  if (name == "ele" || name == "face" || name == "tetgen") return MeshFormat::TetGen;
  if (name == "medit") return MeshFormat::Medit;
  std::string valid;
  for (const FormatInfo& f : mesh_formats()) valid += (valid.empty() ? "" : ", ") + std::string(f.name);
  throw InvalidArgumentError("unknown format '" + std::string(name) + "' (valid: " + valid + ")");
}

Mesh read_mesh(const std::string& path, std::optional<MeshFormat> format, Progress* progress) {
  const MeshFormat f = format ? *format : format_for_path(path);  // (the extension only when no format is given)
  require_regular_file(path, "a mesh file");
  progress_check(progress);
  progress_stage(progress, "reading " + std::filesystem::path(path).filename().string());
  Mesh mesh;
  switch (f) {
    case MeshFormat::Vtu:
      mesh = read_vtu(path);
      break;
    case MeshFormat::VtkLegacy:
      mesh = read_vtk_legacy(path);
      break;
    case MeshFormat::Msh22:
    case MeshFormat::Msh41:
    case MeshFormat::Msh22Binary:
    case MeshFormat::Msh41Binary:
      mesh = read_msh(path);
      break;
    case MeshFormat::TetGen:
      mesh = read_tetgen(path);
      break;
    case MeshFormat::Poly:
      mesh = read_poly_mesh(path);
      break;
    case MeshFormat::Medit:
      mesh = read_medit(path);
      break;
    case MeshFormat::Off:
      mesh = read_off(path);
      break;
    case MeshFormat::Obj:
      mesh = read_obj(path);
      break;
    case MeshFormat::StlAscii:
    case MeshFormat::StlBinary:
      mesh = read_stl(path);
      break;
    case MeshFormat::PlyAscii:
    case MeshFormat::PlyBinary:
      mesh = read_ply(path);
      break;
  }
  progress_check(progress);
  progress_set(progress, 0.85);
  progress_stage(progress, "checking the mesh");
  validate(mesh, path);
  progress_set(progress, 1.0);
  return mesh;
}

void write_format(const Mesh& mesh, const std::string& path, MeshFormat f);

void write_mesh(const Mesh& mesh, const std::string& path, std::optional<MeshFormat> format, Progress* progress) {
  progress_stage(progress, "checking the mesh");
  validate(mesh);
  progress_check(progress);
  progress_set(progress, 0.1);
  progress_stage(progress, "writing " + std::filesystem::path(path).filename().string());
  const MeshFormat f = format ? *format : format_for_path(path);  // (the extension only when no format is given)
  try {
    write_atomically(path, [&](const std::string& target) { write_format(mesh, target, f); });
  } catch (const InvalidArgumentError& e) {
    if (std::string_view(e.what()).find(path) != std::string_view::npos) throw;
    throw InvalidArgumentError(path + ": " + e.what(), e.remedy());  // (a format that cannot hold the mesh)
  }
  progress_set(progress, 1.0);
}

void write_format(const Mesh& mesh, const std::string& path, MeshFormat f) {
  switch (f) {
    case MeshFormat::Vtu:
      write_vtu(mesh, path);
      break;
    case MeshFormat::VtkLegacy:
      write_vtk_legacy(mesh, path);
      break;
    case MeshFormat::Msh22:
      write_msh22(mesh, path, false);
      break;
    case MeshFormat::Msh41:
      write_msh41(mesh, path, false);
      break;
    case MeshFormat::Msh22Binary:
      write_msh22(mesh, path, true);
      break;
    case MeshFormat::Msh41Binary:
      write_msh41(mesh, path, true);
      break;
    case MeshFormat::TetGen:
      write_tetgen(mesh, path);
      break;
    case MeshFormat::Poly:
      write_poly_mesh(mesh, path);
      break;
    case MeshFormat::Medit:
      write_medit(mesh, path);
      break;
    case MeshFormat::Off:
      write_off(mesh, path);
      break;
    case MeshFormat::Obj:
      write_obj(mesh, path);
      break;
    case MeshFormat::StlAscii:
      write_stl(mesh, path, false);
      break;
    case MeshFormat::StlBinary:
      write_stl(mesh, path, true);
      break;
    case MeshFormat::PlyAscii:
      write_ply(mesh, path, false);
      break;
    case MeshFormat::PlyBinary:
      write_ply(mesh, path, true);
      break;
  }
}

// ---- helpers shared by the formats ----

Mesh finish_soup(CellSoup&& soup, const std::string& path, bool planar_to_2d, int dimension) {
  int p = -1;
  for (int d = 3; d >= 1; --d) {
    if (!soup.cells[static_cast<std::size_t>(d)].empty()) {
      p = d;
      break;
    }
  }
  if (p < 0) throw ParseError(path, 0, -1, "the file contains no segments, triangles or tetrahedra");
  const std::size_t nv = soup.points.size() / 3;
  for (Index v : soup.cells[static_cast<std::size_t>(p)]) {
    if (v < 0 || static_cast<std::size_t>(v) >= nv) {
      throw ParseError(
          path, 0, -1,
          "a cell refers to vertex " + std::to_string(v) + ", but there are " + std::to_string(nv) + " vertices");
    }
  }
  Mesh m;
  bool flat = planar_to_2d && p <= 2;
  if (flat) {
    for (std::size_t i = 2; i < soup.points.size(); i += 3) {
      if (soup.points[i] != 0.0) {
        flat = false;
        break;
      }
    }
  }
  m.dimension = dimension != 0 ? dimension : (flat ? 2 : 3);
  if (m.dimension == 2 && p == 3) throw ParseError(path, 0, -1, "tetrahedra in a 2D file");
  m.cell_dimension = p;
  if (m.dimension == 3) {
    m.points = std::move(soup.points);
  } else {
    m.points.reserve(nv * 2);
    for (std::size_t i = 0; i < nv; ++i) {
      m.points.push_back(soup.points[i * 3]);
      m.points.push_back(soup.points[i * 3 + 1]);
    }
  }
  m.cells = std::move(soup.cells[static_cast<std::size_t>(p)]);
  if (soup.has_regions[static_cast<std::size_t>(p)]) m.regions = std::move(soup.regions[static_cast<std::size_t>(p)]);
  return m;
}

void write_text_file(const std::string& path, const std::string& text) { write_checked(path, text); }

void write_binary_file(const std::string& path, const std::string& bytes) { write_checked(path, bytes); }

std::string format_double(double x) {
  char buffer[64];
  const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, x);
  return ec == std::errc() ? std::string(buffer, end) : std::string("0");
}

Index region_id(double value, const std::string& path, std::size_t cell) {
  if (!(value == std::floor(value) && value >= std::numeric_limits<Index>::min() &&
        value <= std::numeric_limits<Index>::max())) {
    throw ParseError(path, 0, -1,
                     "the region of cell " + std::to_string(cell) + " is " + format_double(value) +
                         ", not a whole number in the range of region ids");
  }
  return static_cast<Index>(value);
}

const Mesh& in_space(const Mesh& mesh, Mesh& storage) {
  if (mesh.dimension != 2) return mesh;
  storage = mesh;
  storage.dimension = 3;
  storage.points.clear();
  storage.points.reserve(mesh.vertex_count() * 3);
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
    storage.points.insert(storage.points.end(), {mesh.points[2 * v], mesh.points[2 * v + 1], 0.0});
  return storage;
}

void require_kind(const Mesh& mesh, const char* format, std::initializer_list<std::array<int, 2>> allowed) {
  for (const auto& a : allowed) {
    if (mesh.cell_dimension == a[0] && mesh.dimension == a[1]) return;
  }
  std::string kinds;
  for (const auto& a : allowed) {
    kinds += (kinds.empty() ? "" : ", ") + std::string(cell_kind_plural(a[0])) + " in R^" + std::to_string(a[1]);
  }
  throw InvalidArgumentError(std::string(format) + " cannot hold " +
                             std::string(cell_kind_plural(mesh.cell_dimension)) + " in R^" +
                             std::to_string(mesh.dimension) + " (it holds " + kinds + ")");
}

}  // namespace amesh::io
