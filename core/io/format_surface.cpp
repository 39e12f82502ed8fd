// Surface formats: OFF, Wavefront OBJ and STL (ASCII and binary). Polygons with more than three
// corners are split into a fan of triangles from their first corner.
#include <bit>
#include <charconv>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>
#include <unordered_map>

#include "core/errors.h"
#include "core/io/byte_reader.h"
#include "core/io/formats.h"

namespace amesh::io {
namespace {

void add_polygon(CellSoup& soup, const std::vector<Index>& corners, Index region) {
  for (std::size_t i = 1; i + 1 < corners.size(); ++i) {
    soup.cells[2].insert(soup.cells[2].end(), {corners[0], corners[i], corners[i + 1]});
    soup.regions[2].push_back(region);
  }
}

// Merges STL's per-facet vertices by exact coordinates.
class VertexWelder {
 public:
  explicit VertexWelder(CellSoup& soup) : soup_(soup) {}
  Index add(double x, double y, double z) {
    Key k{bits(x), bits(y), bits(z)};
    const auto [it, inserted] = ids_.emplace(k, static_cast<Index>(soup_.points.size() / 3));
    if (inserted) soup_.points.insert(soup_.points.end(), {x, y, z});
    return it->second;
  }

 private:
  static std::uint64_t bits(double x) { return std::bit_cast<std::uint64_t>(x == 0.0 ? 0.0 : x); }
  struct Key {
    std::uint64_t x, y, z;
    bool operator==(const Key&) const = default;
  };
  struct Hash {
    std::size_t operator()(const Key& k) const {
      return static_cast<std::size_t>(k.x * 0x9E3779B97F4A7C15ull ^ (k.y + 0x632BE59BD9B4E019ull) * 31 ^
                                      k.z * 0xBF58476D1CE4E5B9ull);
    }
  };
  CellSoup& soup_;
  std::unordered_map<Key, Index, Hash> ids_;
};

Index region_from_name(std::string_view name, std::unordered_map<std::string, Index>& names) {
  if (name.rfind("region_", 0) == 0) {
    const std::string digits(name.substr(7));
    char* end = nullptr;
    const long v = std::strtol(digits.c_str(), &end, 10);
    if (end && *end == '\0' && !digits.empty()) return static_cast<Index>(v);
  }
  const auto [it, inserted] = names.emplace(std::string(name), static_cast<Index>(names.size() + 1));
  return it->second;
}

}  // namespace

Mesh read_off(const std::string& path) {
  TextReader in(path);
  in.set_comment('#');
  const std::string_view magic = in.token("OFF header");
  const bool colours = iequals(magic, "COFF") || iequals(magic, "CNOFF");
  const bool normals = iequals(magic, "NOFF") || iequals(magic, "CNOFF");
  if (!iequals(magic, "OFF") && !colours && !normals)
    in.fail("not an OFF file (header '" + std::string(magic.substr(0, 20)) + "')");
  const auto nv = in.integer("number of vertices", 0, INT32_MAX);
  const auto nf = in.integer("number of faces", 0, INT32_MAX);
  in.integer("number of edges", 0, INT64_MAX);
  in.check_count(nv, 6, "vertices");
  in.check_count(nf, 6, "faces");
  CellSoup soup;
  soup.points.reserve(static_cast<std::size_t>(nv) * 3);
  Attribute colour{kColourAttribute, 4, {}};
  for (std::int64_t v = 0; v < nv; ++v) {
    for (int c = 0; c < 3; ++c) soup.points.push_back(in.real("vertex coordinate"));
    if (normals)
      for (int c = 0; c < 3; ++c) in.real("vertex normal");
    if (colours) {
      double rgba[4] = {0, 0, 0, 255};
      for (int c = 0; c < 3; ++c) rgba[c] = in.real("vertex colour");
      if (in.more_on_line()) rgba[3] = in.real("vertex alpha");
      // Colours in [0, 1] are floats, otherwise bytes.
      const bool unit = rgba[0] <= 1.0 && rgba[1] <= 1.0 && rgba[2] <= 1.0 && rgba[3] <= 1.0;
      for (double& x : rgba) colour.values.push_back(unit ? x * 255.0 : x);
    }
  }
  std::vector<Index> corners;
  for (std::int64_t f = 0; f < nf; ++f) {
    const auto n = in.integer("number of face corners", 1, 100000);
    if (n < 3) in.fail("face " + std::to_string(f) + " has " + std::to_string(n) + " corners (at least 3 needed)");
    corners.clear();
    for (std::int64_t k = 0; k < n; ++k) {
      const auto v = in.integer("vertex id", INT32_MIN, INT32_MAX);
      if (v < 0 || v >= nv)
        in.fail("vertex id " + std::to_string(v) + " is out of range (0.." + std::to_string(nv - 1) + ")");
      corners.push_back(static_cast<Index>(v));
    }
    in.skip_line();  // optional face colour
    add_polygon(soup, corners, 0);
  }
  Mesh m = finish_soup(std::move(soup), path, false, 3);
  if (colours) m.set_vertex_attribute(std::move(colour));
  return m;
}

void write_off(const Mesh& given, const std::string& path) {
  require_kind(given, "OFF", {{2, 3}, {2, 2}});  // (before lifting: the message names the mesh's own space)
  Mesh lifted;
  const Mesh& mesh = in_space(given, lifted);
  // Vertex colours as COFF (RGBA bytes after the coordinates), as the reader takes them.
  const Attribute* colour = mesh.find_vertex_attribute(kColourAttribute);
  if (colour && colour->components != 3 && colour->components != 4) colour = nullptr;
  std::ostringstream out;
  out << (colour ? "COFF\n" : "OFF\n") << mesh.vertex_count() << ' ' << mesh.cell_count() << " 0\n";
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    out << format_double(mesh.points[3 * v]) << ' ' << format_double(mesh.points[3 * v + 1]) << ' '
        << format_double(mesh.points[3 * v + 2]);
    if (colour) {
      const auto k = static_cast<std::size_t>(colour->components);
      for (std::size_t c = 0; c < 4; ++c)
        out << ' ' << (c < k ? std::clamp(std::lround(colour->values[k * v + c]), 0L, 255L) : 255L);
    }
    out << '\n';
  }
  for (std::size_t c = 0; c < mesh.cell_count(); ++c) {
    out << "3 " << mesh.cells[3 * c] << ' ' << mesh.cells[3 * c + 1] << ' ' << mesh.cells[3 * c + 2] << '\n';
  }
  write_text_file(path, out.str());
}

Mesh read_obj(const std::string& path) {
  TextReader in(path);
  CellSoup soup;
  std::unordered_map<std::string, Index> names;
  Index region = 0;
  bool groups = false;
  std::string_view line;
  std::string_view tokens[64];
  std::vector<Index> corners;
  while (in.next_line(line)) {
    const std::size_t n = split_blanks(line, tokens, 64);
    if (n == 0 || tokens[0][0] == '#') continue;
    const std::string_view kind = tokens[0];
    if (kind == "v") {
      if (n < 4) in.fail("a vertex needs 3 coordinates");
      for (int c = 1; c <= 3; ++c) {
        TextReader number(in.path(), std::string(tokens[c]));
        try {
          soup.points.push_back(number.real("vertex coordinate"));
        } catch (const ParseError& e) {
          in.fail(e.problem());
        }
      }
    } else if (kind == "f") {
      if (n < 4) in.fail("a face needs at least 3 corners");
      if (n == 64) in.fail("a face with more than 62 corners is not supported");
      corners.clear();
      const auto nv = static_cast<std::int64_t>(soup.points.size() / 3);
      for (std::size_t k = 1; k < n; ++k) {
        const std::string_view t = tokens[k].substr(0, tokens[k].find('/'));
        std::int64_t v = 0;
        const auto [end, ec] = std::from_chars(t.data(), t.data() + t.size(), v);
        if (ec != std::errc() || end != t.data() + t.size())
          in.fail("face corner '" + std::string(tokens[k].substr(0, 30)) + "' is not a vertex index");
        const std::int64_t id = v > 0 ? v - 1 : nv + v;  // negative: relative to the end
        if (v == 0 || id < 0 || id >= nv)
          in.fail("vertex index " + std::to_string(v) + " is out of range (" + std::to_string(nv) +
                  " vertices so far)");
        corners.push_back(static_cast<Index>(id));
      }
      add_polygon(soup, corners, region);
    } else if (kind == "g" || kind == "o") {
      if (n >= 2 && kind == "g") {
        region = region_from_name(tokens[1], names);
        groups = true;
      }
    } else if (kind == "vt" || kind == "vn" || kind == "vp" || kind == "s" || kind == "usemtl" || kind == "mtllib" ||
               kind == "l" || kind == "p") {
      continue;
    } else {
      in.fail("unknown statement '" + std::string(kind.substr(0, 20)) + "'");
    }
  }
  soup.has_regions[2] = groups;
  return finish_soup(std::move(soup), path, false, 3);
}

void write_obj(const Mesh& given, const std::string& path) {
  require_kind(given, "OBJ", {{2, 3}, {2, 2}});  // (before lifting: the message names the mesh's own space)
  Mesh lifted;
  const Mesh& mesh = in_space(given, lifted);
  std::ostringstream out;
  out << "# written by amesh\n";
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    out << "v " << format_double(mesh.points[3 * v]) << ' ' << format_double(mesh.points[3 * v + 1]) << ' '
        << format_double(mesh.points[3 * v + 2]) << '\n';
  }
  for (std::size_t c = 0; c < mesh.cell_count(); ++c) {
    if (mesh.has_regions() && (c == 0 || mesh.regions[c] != mesh.regions[c - 1]))
      out << "g region_" << mesh.regions[c] << '\n';
    out << "f " << mesh.cells[3 * c] + 1 << ' ' << mesh.cells[3 * c + 1] + 1 << ' ' << mesh.cells[3 * c + 2] + 1
        << '\n';
  }
  write_text_file(path, out.str());
}

Mesh read_stl(const std::string& path) {
  TextReader in(path);
  const std::string& data = in.contents();
  CellSoup soup;
  VertexWelder welder(soup);
  std::uint32_t declared = 0;
  if (data.size() >= 84) std::memcpy(&declared, data.data() + 80, 4);
  const bool binary_size = data.size() >= 84 && 84 + 50ull * declared == data.size();
  std::size_t first = 0;
  while (first < data.size() && std::isspace(static_cast<unsigned char>(data[first]))) ++first;
  const bool ascii = !binary_size && data.compare(first, 5, "solid") == 0;
  if (!ascii) {
    ByteReader bytes(path, data, 0);
    if (data.size() < 84)
      bytes.fail("a binary STL needs an 84-byte header; the file has " + std::to_string(data.size()) + " bytes");
    bytes.skip(80, "header");
    const auto count = bytes.read<std::uint32_t>(false, "triangle count");
    bytes.check_count(count, 50, "triangles");
    if (bytes.remaining() != 50ull * count) {
      bytes.fail("binary STL with " + std::to_string(count) + " triangles must have " +
                 std::to_string(84 + 50ull * count) + " bytes, the file has " + std::to_string(data.size()));
    }
    soup.cells[2].reserve(count * 3ull);
    for (std::uint32_t t = 0; t < count; ++t) {
      bytes.skip(12, "normal");
      for (int k = 0; k < 3; ++k) {
        double x[3];
        for (double& c : x) {
          c = bytes.read<float>(false, "vertex coordinate");
          if (!std::isfinite(c)) bytes.fail("vertex coordinate of triangle " + std::to_string(t) + " is not finite");
        }
        soup.cells[2].push_back(welder.add(x[0], x[1], x[2]));
      }
      bytes.skip(2, "attribute");
    }
    return finish_soup(std::move(soup), path, false, 3);
  }
  // ASCII: solid name / facet normal ... / outer loop / vertex x y z (3x) / endloop / endfacet / endsolid
  std::unordered_map<std::string, Index> names;
  bool named = false;
  Index region = 0;
  while (!in.at_end()) {
    const std::string_view word = in.token("'solid'");
    if (!iequals(word, "solid")) in.fail("expected 'solid', found '" + std::string(word.substr(0, 20)) + "'");
    std::string_view rest;
    in.next_line(rest);
    std::string_view name_tokens[2];
    if (split_blanks(rest, name_tokens, 1) == 1) {
      region = region_from_name(name_tokens[0], names);
      named = true;
    }
    while (true) {
      const std::string_view w = in.token("'facet' or 'endsolid'");
      if (iequals(w, "endsolid")) {
        in.skip_line();
        break;
      }
      if (!iequals(w, "facet")) in.fail("expected 'facet' or 'endsolid', found '" + std::string(w.substr(0, 20)) + "'");
      in.expect("normal");
      for (int c = 0; c < 3; ++c) in.real("normal component");
      in.expect("outer");
      in.expect("loop");
      for (int k = 0; k < 3; ++k) {
        in.expect("vertex");
        const double x = in.real("vertex coordinate");
        const double y = in.real("vertex coordinate");
        const double z = in.real("vertex coordinate");
        soup.cells[2].push_back(welder.add(x, y, z));
      }
      in.expect("endloop");
      in.expect("endfacet");
      soup.regions[2].push_back(region);
    }
  }
  soup.has_regions[2] = named;
  return finish_soup(std::move(soup), path, false, 3);
}

void write_stl(const Mesh& given, const std::string& path, bool binary) {
  require_kind(given, "STL", {{2, 3}, {2, 2}});  // (before lifting: the message names the mesh's own space)
  Mesh lifted;
  const Mesh& mesh = in_space(given, lifted);
  auto normal = [&](std::size_t c) {
    const double* a = &mesh.points[3 * static_cast<std::size_t>(mesh.cells[3 * c])];
    const double* b = &mesh.points[3 * static_cast<std::size_t>(mesh.cells[3 * c + 1])];
    const double* d = &mesh.points[3 * static_cast<std::size_t>(mesh.cells[3 * c + 2])];
    const double u[3] = {b[0] - a[0], b[1] - a[1], b[2] - a[2]};
    const double v[3] = {d[0] - a[0], d[1] - a[1], d[2] - a[2]};
    std::array<double, 3> n{u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]};
    const double len = std::sqrt(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    if (len > 0)
      for (double& x : n) x /= len;
    return n;
  };
  if (binary) {
    std::string bytes(80, ' ');
    const char title[] = "binary STL written by amesh";
    std::memcpy(bytes.data(), title, sizeof title - 1);
    auto put = [&bytes](const void* p, std::size_t n) { bytes.append(static_cast<const char*>(p), n); };
    const auto count = static_cast<std::uint32_t>(mesh.cell_count());
    put(&count, 4);
    for (std::size_t c = 0; c < mesh.cell_count(); ++c) {
      for (double x : normal(c)) {
        const auto f = static_cast<float>(x);
        put(&f, 4);
      }
      for (int k = 0; k < 3; ++k)
        for (int i = 0; i < 3; ++i) {
          const auto f = static_cast<float>(
              mesh.points[3 * static_cast<std::size_t>(mesh.cells[3 * c + static_cast<std::size_t>(k)]) +
                          static_cast<std::size_t>(i)]);
          put(&f, 4);
        }
      const std::uint16_t attribute = 0;
      put(&attribute, 2);
    }
    write_binary_file(path, bytes);
    return;
  }
  std::ostringstream out;
  // One solid per run of equal regions, named region_<id>.
  for (std::size_t c = 0; c < mesh.cell_count(); ++c) {
    const bool start = c == 0 || (mesh.has_regions() && mesh.regions[c] != mesh.regions[c - 1]);
    if (start) {
      if (c > 0) out << "endsolid\n";
      out << "solid";
      if (mesh.has_regions()) out << " region_" << mesh.regions[c];
      out << '\n';
    }
    const auto n = normal(c);
    out << " facet normal " << format_double(n[0]) << ' ' << format_double(n[1]) << ' ' << format_double(n[2])
        << "\n  outer loop\n";
    for (int k = 0; k < 3; ++k) {
      const std::size_t v = static_cast<std::size_t>(mesh.cells[3 * c + static_cast<std::size_t>(k)]);
      out << "   vertex " << format_double(mesh.points[3 * v]) << ' ' << format_double(mesh.points[3 * v + 1]) << ' '
          << format_double(mesh.points[3 * v + 2]) << '\n';
    }
    out << "  endloop\n endfacet\n";
  }
  if (mesh.cell_count() == 0) out << "solid\n";
  out << "endsolid\n";
  write_text_file(path, out.str());
}

}  // namespace amesh::io
