// TetGen / Triangle formats: .node, .ele, .face and .poly.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <string_view>
#include <filesystem>
#include <sstream>

#include "core/errors.h"
#include "core/io/formats.h"
#include "core/io/poly_io.h"

namespace amesh::io {
namespace {

namespace fs = std::filesystem;

std::string sibling(const std::string& path, const char* ext) { return fs::path(path).replace_extension(ext).string(); }

struct NodeFile {
  int dimension = 3;
  int base = 0;                // first id: 0 or 1
  std::vector<double> points;  // `dimension` per point
  std::vector<int> markers;
};

// Reads the point list of a .node file or of the first part of a .poly file. `count` already read.
void read_points(TextReader& in, std::int64_t count, int dimension, NodeFile& out) {
  const auto attributes = in.integer("number of point attributes", 0, 1000);
  const auto markers = in.integer("number of boundary markers", 0, 1);
  in.check_count(count, 2 * (1 + dimension), "points");
  out.dimension = dimension;
  out.points.reserve(static_cast<std::size_t>(count * dimension));
  for (std::int64_t i = 0; i < count; ++i) {
    const auto id = in.integer("point id");
    if (i == 0) {
      if (id != 0 && id != 1) in.fail("the first point id must be 0 or 1, not " + std::to_string(id));
      out.base = static_cast<int>(id);
    } else if (id != i + out.base) {
      in.fail("point id " + std::to_string(id) + " out of sequence (expected " + std::to_string(i + out.base) + ")");
    }
    for (int c = 0; c < dimension; ++c) out.points.push_back(in.real("coordinate"));
    for (std::int64_t a = 0; a < attributes; ++a) in.real("point attribute");
    if (markers) out.markers.push_back(static_cast<int>(in.integer("boundary marker", INT32_MIN, INT32_MAX)));
  }
}

NodeFile read_node_file(const std::string& path) {
  TextReader in(path);
  in.set_comment('#');
  NodeFile out;
  const auto count = in.integer("number of points", 0, INT32_MAX);
  const auto dimension = in.integer("dimension", 2, 3);
  read_points(in, count, static_cast<int>(dimension), out);
  return out;
}

Index read_vertex_id(TextReader& in, int base, std::size_t vertex_count) {
  const auto id = in.integer("vertex id", INT32_MIN, INT32_MAX) - base;
  if (id < 0 || static_cast<std::size_t>(id) >= vertex_count) {
    in.fail("vertex id " + std::to_string(id + base) + " is out of range (" + std::to_string(base) + ".." +
            std::to_string(static_cast<std::int64_t>(vertex_count) - 1 + base) + ")");
  }
  return static_cast<Index>(id);
}

// Reads an .ele (corners = 3 or 4 per cell) or .face file into the soup.
void read_cells_file(const std::string& path, bool face_file, const NodeFile& nodes, CellSoup& soup) {
  TextReader in(path);
  in.set_comment('#');
  const auto count = in.integer("number of cells", 0, INT32_MAX);
  std::int64_t corners = 3;
  std::int64_t attributes = 0;
  if (face_file) {
    attributes = in.integer("number of boundary markers", 0, 1);
  } else {
    corners = in.integer("nodes per cell", 3, 10);
    if (corners != 3 && corners != 4 && corners != 6 && corners != 10) {
      in.fail("nodes per cell must be 3, 4, 6 or 10, not " + std::to_string(corners));
    }
    attributes = in.integer("number of cell attributes", 0, 1000);
  }
  const int p = (corners == 4 || corners == 10) ? 3 : 2;
  if (p == 3 && nodes.dimension != 3) in.fail("tetrahedra need a 3D .node file");
  in.check_count(count, 2 * (1 + corners), "cells");
  const auto p_index = static_cast<std::size_t>(p);
  soup.cells[p_index].reserve(static_cast<std::size_t>(count * (p + 1)));
  const std::size_t nv = nodes.points.size() / static_cast<std::size_t>(nodes.dimension);
  for (std::int64_t i = 0; i < count; ++i) {
    const auto id = in.integer("cell id");
    if (id != i + nodes.base && !(i == 0 && (id == 0 || id == 1))) {
      in.fail("cell id " + std::to_string(id) + " out of sequence");
    }
    for (std::int64_t k = 0; k < corners; ++k) {
      const Index v = read_vertex_id(in, nodes.base, nv);
      if (k <= p) soup.cells[p_index].push_back(v);  // higher-order nodes: keep the corners
    }
    if (attributes > 0) {
      const double a = in.real("cell attribute");
      if (a != std::floor(a) || std::abs(a) > 2e9)
        in.fail("region attribute " + format_double(a) + " is not an integer");
      soup.regions[p_index].push_back(static_cast<Index>(a));
      for (std::int64_t k = 1; k < attributes; ++k) in.real("cell attribute");
    }
  }
  soup.has_regions[p_index] = attributes > 0;
}

CellSoup soup_from_nodes(const NodeFile& nodes) {
  CellSoup soup;
  const std::size_t nv = nodes.points.size() / static_cast<std::size_t>(nodes.dimension);
  soup.points.reserve(nv * 3);
  for (std::size_t i = 0; i < nv; ++i) {
    for (int c = 0; c < 3; ++c) {
      soup.points.push_back(
          c < nodes.dimension
              ? nodes.points[i * static_cast<std::size_t>(nodes.dimension) + static_cast<std::size_t>(c)]
              : 0.0);
    }
  }
  return soup;
}

// The pair stamp: the first line of a .node and its .ele or .face as amesh writes them, the same
// in both files of one write. A reader that finds two different stamps knows the pair is mixed
// (e.g. a write interrupted between the two renames) instead of reading cells against the wrong
// vertices.
constexpr std::string_view kStampPrefix = "# amesh pair ";

std::string new_stamp() {
  std::random_device random;
  const auto now = static_cast<std::uint64_t>(std::chrono::steady_clock::now().time_since_epoch().count());
  const std::uint64_t value = (static_cast<std::uint64_t>(random()) << 32 ^ random()) ^ now;
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(value));
  return text;
}

// The stamp on the first line of `path`, or empty.
std::string read_stamp(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::string line(kStampPrefix.size() + 16, '\0');
  in.read(line.data(), static_cast<std::streamsize>(line.size()));
  if (static_cast<std::size_t>(in.gcount()) != line.size() || line.rfind(kStampPrefix, 0) != 0) return {};
  return line.substr(kStampPrefix.size());
}

void check_pair(const std::string& node_path, const std::string& cells_path) {
  const std::string a = read_stamp(node_path), b = read_stamp(cells_path);
  if (!a.empty() && !b.empty() && a != b)
    throw FileError(cells_path + " and " + node_path +
                    " are from different writes (their stamps differ: an interrupted write, or one file replaced); "
                    "the cells would refer to other vertices");
}

void append_node_file(std::ostringstream& out, const Mesh& mesh) {
  out << mesh.vertex_count() << ' ' << mesh.dimension << " 0 0\n";
  const auto d = static_cast<std::size_t>(mesh.dimension);
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    out << v + 1;
    for (std::size_t c = 0; c < d; ++c) out << ' ' << format_double(mesh.points[v * d + c]);
    out << '\n';
  }
}

}  // namespace

Mesh read_tetgen(const std::string& path) {
  const std::string ext = lower(fs::path(path).extension().string());
  const std::string node_path = sibling(path, ".node");
  std::string cells_path;
  bool face_file = false;
  if (ext == ".ele") {
    cells_path = path;
  } else if (ext == ".face") {
    cells_path = path;
    face_file = true;
  } else if (fs::exists(sibling(path, ".ele"))) {
    cells_path = sibling(path, ".ele");
  } else if (fs::exists(sibling(path, ".face"))) {
    cells_path = sibling(path, ".face");
    face_file = true;
  } else {
    throw FileError(path + ": neither " + sibling(path, ".ele") + " nor " + sibling(path, ".face") + " exists");
  }
  if (!fs::exists(node_path)) throw FileError(cells_path + ": its vertex file " + node_path + " does not exist");
  check_pair(node_path, cells_path);
  const NodeFile nodes = read_node_file(node_path);
  CellSoup soup = soup_from_nodes(nodes);
  read_cells_file(cells_path, face_file, nodes, soup);
  return finish_soup(std::move(soup), cells_path, false, nodes.dimension);
}

void write_tetgen(const Mesh& mesh, const std::string& path) {
  require_kind(mesh, "TetGen .node/.ele/.face", {{3, 3}, {2, 2}, {2, 3}});
  // (NAME.node and NAME.ele come from the name: another extension would be replaced, and the
  // files written under names nobody asked for.)
  const std::string ext = lower(fs::path(path).extension().string());
  if (ext != ".node" && ext != ".ele" && ext != ".face")
    throw InvalidArgumentError(fs::path(path).filename().string() +
                               ": the TetGen format writes NAME.node beside NAME.ele (or NAME.face); name the "
                               "output NAME.ele");
  const std::string stamp = std::string(kStampPrefix) + new_stamp() + "\n";
  std::ostringstream node;
  node << stamp;
  append_node_file(node, mesh);
  write_text_file(sibling(path, ".node"), node.str());
  const bool face_file = mesh.cell_dimension == 2 && mesh.dimension == 3;
  const int k = mesh.vertices_per_cell();
  std::ostringstream cells;
  cells << stamp;
  if (face_file) {
    cells << mesh.cell_count() << ' ' << (mesh.has_regions() ? 1 : 0) << '\n';
  } else {
    cells << mesh.cell_count() << ' ' << k << ' ' << (mesh.has_regions() ? 1 : 0) << '\n';
  }
  for (std::size_t c = 0; c < mesh.cell_count(); ++c) {
    cells << c + 1;
    for (int i = 0; i < k; ++i)
      cells << ' ' << mesh.cells[c * static_cast<std::size_t>(k) + static_cast<std::size_t>(i)] + 1;
    if (mesh.has_regions()) cells << ' ' << mesh.regions[c];
    cells << '\n';
  }
  write_text_file(sibling(path, face_file ? ".face" : ".ele"), cells.str());
}

namespace {

// The .poly's point list, or its sibling .node file when the list is empty.
NodeFile read_poly_points(TextReader& in, const std::string& path) {
  NodeFile nodes;
  const auto count = in.integer("number of points", 0, INT32_MAX);
  const auto dimension = in.integer("dimension", 2, 3);
  if (count > 0) {
    read_points(in, count, static_cast<int>(dimension), nodes);
    return nodes;
  }
  in.integer("number of point attributes", 0, 1000);
  in.integer("number of boundary markers", 0, 1);
  const std::string node_path = sibling(path, ".node");
  if (!fs::exists(node_path)) in.fail("the .poly lists no points and " + node_path + " does not exist");
  nodes = read_node_file(node_path);
  if (nodes.dimension != dimension) in.fail("dimension differs from that of " + node_path);
  return nodes;
}

// 2D: the segment list, with its markers.
void read_poly_segments(TextReader& in, const NodeFile& nodes, Plc& plc) {
  const std::size_t np = plc.point_count();
  const auto segments = in.integer("number of segments", 0, INT32_MAX);
  const auto markers = in.integer("number of segment markers", 0, 1);
  in.check_count(segments, 6, "segments");
  for (std::int64_t i = 0; i < segments; ++i) {
    in.integer("segment id");
    plc.segments.push_back(read_vertex_id(in, nodes.base, np));
    plc.segments.push_back(read_vertex_id(in, nodes.base, np));
    if (markers) plc.segment_markers.push_back(static_cast<int>(in.integer("segment marker", INT32_MIN, INT32_MAX)));
  }
}

// 3D: one facet, "npolygons [nholes [marker]]" on one line (the optional fields may be left
// out), its polygons and its holes.
PlcFacet read_poly_facet(TextReader& in, const NodeFile& nodes, std::size_t np, bool markers) {
  PlcFacet facet;
  const auto polygons = in.integer("number of polygons", 1, INT32_MAX);
  std::int64_t holes = 0;
  if (in.more_on_line()) {
    holes = in.integer("number of facet holes", 0, INT32_MAX);
    if (in.more_on_line() && markers) facet.marker = static_cast<int>(in.integer("facet marker", INT32_MIN, INT32_MAX));
  }
  in.check_count(polygons, 4, "polygons");
  in.check_count(holes, 6, "facet holes");
  for (std::int64_t p = 0; p < polygons; ++p) {
    const auto corners = in.integer("number of polygon corners", 1, INT32_MAX);
    in.check_count(corners, 2, "polygon corners");
    std::vector<Index> polygon;
    polygon.reserve(static_cast<std::size_t>(corners));
    for (std::int64_t c = 0; c < corners; ++c) polygon.push_back(read_vertex_id(in, nodes.base, np));
    facet.polygons.push_back(std::move(polygon));
  }
  for (std::int64_t h = 0; h < holes; ++h) {
    in.integer("facet hole id");
    for (int c = 0; c < 3; ++c) facet.holes.push_back(in.real("facet hole coordinate"));
  }
  return facet;
}

// The optional hole and region lists at the end of the file.
void read_poly_holes_and_regions(TextReader& in, Plc& plc) {
  const int d = plc.dimension;
  if (in.at_end()) return;
  const auto holes = in.integer("number of holes", 0, INT32_MAX);
  in.check_count(holes, 2 * (1 + d), "holes");
  for (std::int64_t h = 0; h < holes; ++h) {
    in.integer("hole id");
    for (int c = 0; c < d; ++c) plc.holes.push_back(in.real("hole coordinate"));
  }
  if (in.at_end()) return;
  const auto regions = in.integer("number of regions", 0, INT32_MAX);
  in.check_count(regions, 2 * (2 + d), "regions");
  for (std::int64_t r = 0; r < regions; ++r) {
    PlcRegion region;
    in.integer("region id");
    for (int c = 0; c < d; ++c) region.point[static_cast<std::size_t>(c)] = in.real("region coordinate");
    region.attribute = in.real("region attribute");
    // The size bound is optional.
    if (in.more_on_line()) region.max_size = in.real("region size bound");
    plc.regions.push_back(region);
  }
  if (!in.at_end()) {
    in.token("trailing data");
    in.fail("unexpected data after the region list");
  }
}

}  // namespace

Plc read_poly(const std::string& path) {
  TextReader in(path);
  in.set_comment('#');
  const NodeFile nodes = read_poly_points(in, path);
  Plc plc;
  plc.dimension = nodes.dimension;
  plc.points = nodes.points;
  plc.point_markers = nodes.markers;
  if (plc.dimension == 2) {
    read_poly_segments(in, nodes, plc);
  } else {
    const auto facets = in.integer("number of facets", 0, INT32_MAX);
    const auto markers = in.integer("number of facet markers", 0, 1);
    in.check_count(facets, 6, "facets");
    plc.facets.reserve(static_cast<std::size_t>(facets));
    for (std::int64_t f = 0; f < facets; ++f)
      plc.facets.push_back(read_poly_facet(in, nodes, plc.point_count(), markers != 0));
  }
  read_poly_holes_and_regions(in, plc);
  return plc;
}

void write_poly(const Plc& plc, const std::string& path) {
  if (plc.dimension != 2 && plc.dimension != 3) throw InvalidArgumentError("a PLC must be 2D or 3D");
  std::ostringstream out;
  const auto d = static_cast<std::size_t>(plc.dimension);
  const bool point_markers = !plc.point_markers.empty();
  out << "# written by amesh\n" << plc.point_count() << ' ' << d << " 0 " << (point_markers ? 1 : 0) << '\n';
  for (std::size_t i = 0; i < plc.point_count(); ++i) {
    out << i + 1;
    for (std::size_t c = 0; c < d; ++c) out << ' ' << format_double(plc.points[i * d + c]);
    if (point_markers) out << ' ' << plc.point_markers[i];
    out << '\n';
  }
  if (d == 2) {
    const bool markers = !plc.segment_markers.empty();
    out << plc.segments.size() / 2 << ' ' << (markers ? 1 : 0) << '\n';
    for (std::size_t s = 0; s < plc.segments.size() / 2; ++s) {
      out << s + 1 << ' ' << plc.segments[2 * s] + 1 << ' ' << plc.segments[2 * s + 1] + 1;
      if (markers) out << ' ' << plc.segment_markers[s];
      out << '\n';
    }
  } else {
    out << plc.facets.size() << " 1\n";
    for (const PlcFacet& f : plc.facets) {
      out << f.polygons.size() << ' ' << f.holes.size() / 3 << ' ' << f.marker << '\n';
      for (const auto& polygon : f.polygons) {
        out << polygon.size();
        for (Index v : polygon) out << ' ' << v + 1;
        out << '\n';
      }
      for (std::size_t h = 0; h < f.holes.size() / 3; ++h) {
        out << h + 1 << ' ' << format_double(f.holes[3 * h]) << ' ' << format_double(f.holes[3 * h + 1]) << ' '
            << format_double(f.holes[3 * h + 2]) << '\n';
      }
    }
  }
  out << plc.holes.size() / d << '\n';
  for (std::size_t h = 0; h < plc.holes.size() / d; ++h) {
    out << h + 1;
    for (std::size_t c = 0; c < d; ++c) out << ' ' << format_double(plc.holes[h * d + c]);
    out << '\n';
  }
  out << plc.regions.size() << '\n';
  for (std::size_t r = 0; r < plc.regions.size(); ++r) {
    const PlcRegion& region = plc.regions[r];
    out << r + 1;
    for (std::size_t c = 0; c < d; ++c) out << ' ' << format_double(region.point[c]);
    out << ' ' << format_double(region.attribute) << ' ' << format_double(region.max_size) << '\n';
  }
  write_text_file(path, out.str());
}

Mesh read_poly_mesh(const std::string& path) {
  const Plc plc = read_poly(path);
  CellSoup soup;
  const auto d = static_cast<std::size_t>(plc.dimension);
  for (std::size_t i = 0; i < plc.point_count(); ++i)
    for (std::size_t c = 0; c < 3; ++c) soup.points.push_back(c < d ? plc.points[i * d + c] : 0.0);
  if (plc.dimension == 2) {
    soup.cells[1] = plc.segments;
    if (!plc.segment_markers.empty()) {
      soup.regions[1].assign(plc.segment_markers.begin(), plc.segment_markers.end());
      soup.has_regions[1] = true;
    }
  } else {
    for (std::size_t f = 0; f < plc.facets.size(); ++f) {
      const PlcFacet& facet = plc.facets[f];
      if (facet.polygons.size() != 1 || facet.polygons[0].size() != 3 || !facet.holes.empty()) {
        throw ParseError(path, 0, -1,
                         "facet " + std::to_string(f + 1) +
                             " is not a single triangle: this .poly is a PLC, not a surface mesh "
                             "(amesh info shows it; a mesher engine turns it into a mesh)");
      }
      soup.cells[2].insert(soup.cells[2].end(), facet.polygons[0].begin(), facet.polygons[0].end());
      soup.regions[2].push_back(facet.marker);
    }
    soup.has_regions[2] = true;
  }
  return finish_soup(std::move(soup), path, false, plc.dimension);
}

void write_poly_mesh(const Mesh& mesh, const std::string& path) {
  require_kind(mesh, ".poly", {{2, 3}, {1, 2}});
  Plc plc;
  plc.dimension = mesh.dimension;
  plc.points = mesh.points;
  if (mesh.cell_dimension == 1) {
    plc.segments = mesh.cells;
    if (mesh.has_regions()) plc.segment_markers.assign(mesh.regions.begin(), mesh.regions.end());
  } else {
    for (std::size_t c = 0; c < mesh.cell_count(); ++c) {
      PlcFacet f;
      f.polygons.push_back({mesh.cells[3 * c], mesh.cells[3 * c + 1], mesh.cells[3 * c + 2]});
      f.marker = mesh.has_regions() ? mesh.regions[c] : 0;
      plc.facets.push_back(std::move(f));
    }
  }
  write_poly(plc, path);
}

}  // namespace amesh::io
