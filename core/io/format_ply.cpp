// Stanford PLY, ASCII and binary (both byte orders). Vertex x/y/z, red/green/blue[/alpha] as the
// colour attribute (kColourAttribute), other vertex scalars as attributes; face vertex_indices (fans for
// polygons), "region" as the region id, other face scalars as cell attributes. Other elements
// are skipped.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <sstream>

#include "core/errors.h"
#include "core/io/byte_reader.h"
#include "core/io/formats.h"

namespace amesh::io {
namespace {

enum class Type { Int8, UInt8, Int16, UInt16, Int32, UInt32, Float32, Float64 };

bool parse_type(std::string_view name, Type& t) {
  static const std::pair<const char*, Type> names[] = {
      {"char", Type::Int8},     {"int8", Type::Int8},       {"uchar", Type::UInt8},    {"uint8", Type::UInt8},
      {"short", Type::Int16},   {"int16", Type::Int16},     {"ushort", Type::UInt16},  {"uint16", Type::UInt16},
      {"int", Type::Int32},     {"int32", Type::Int32},     {"uint", Type::UInt32},    {"uint32", Type::UInt32},
      {"float", Type::Float32}, {"float32", Type::Float32}, {"double", Type::Float64}, {"float64", Type::Float64}};
  for (const auto& [n, type] : names) {
    if (name == n) {
      t = type;
      return true;
    }
  }
  return false;
}

std::size_t type_size(Type t) {
  switch (t) {
    case Type::Int8:
    case Type::UInt8:
      return 1;
    case Type::Int16:
    case Type::UInt16:
      return 2;
    case Type::Int32:
    case Type::UInt32:
    case Type::Float32:
      return 4;
    case Type::Float64:
      return 8;
  }
  return 1;
}

struct Property {
  std::string name;
  Type type = Type::Float32;
  bool list = false;
  Type count_type = Type::UInt8;
};

struct Element {
  std::string name;
  std::int64_t count = 0;
  std::vector<Property> properties;
};

// Reads values in either encoding.
class ValueSource {
 public:
  ValueSource(TextReader& text, ByteReader* bytes, bool big_endian) : text_(text), bytes_(bytes), big_(big_endian) {}
  double value(Type t, const char* what) {
    if (!bytes_) return text_.real(what);
    double v = 0.0;
    switch (t) {
      case Type::Int8:
        v = bytes_->read<std::int8_t>(big_, what);
        break;
      case Type::UInt8:
        v = bytes_->read<std::uint8_t>(big_, what);
        break;
      case Type::Int16:
        v = bytes_->read<std::int16_t>(big_, what);
        break;
      case Type::UInt16:
        v = bytes_->read<std::uint16_t>(big_, what);
        break;
      case Type::Int32:
        v = bytes_->read<std::int32_t>(big_, what);
        break;
      case Type::UInt32:
        v = bytes_->read<std::uint32_t>(big_, what);
        break;
      case Type::Float32:
        v = bytes_->read<float>(big_, what);
        break;
      case Type::Float64:
        v = bytes_->read<double>(big_, what);
        break;
    }
    if (!std::isfinite(v)) fail(std::string(what) + " is not finite");
    return v;
  }
  [[noreturn]] void fail(const std::string& problem) {
    if (bytes_) bytes_->fail(problem);
    text_.fail(problem);
  }
  void check_count(std::int64_t count, std::size_t min_bytes, const char* what) {
    if (bytes_) {
      bytes_->check_count(static_cast<std::uint64_t>(count), min_bytes, what);
    } else {
      text_.check_count(count, 2 * static_cast<std::int64_t>(min_bytes > 0 ? 1 : 0), what);
    }
  }

 private:
  TextReader& text_;
  ByteReader* bytes_;
  bool big_;
};

std::int64_t as_index(ValueSource& src, double v, const char* what) {
  if (v != std::floor(v) || std::abs(v) > 2.1e9)
    src.fail(std::string(what) + " " + format_double(v) + " is not an integer");
  return static_cast<std::int64_t>(v);
}

enum class Encoding { Ascii, Little, Big };

struct Header {
  Encoding encoding = Encoding::Ascii;
  std::vector<Element> elements;
};

// One property line ("property TYPE NAME" or "property list COUNT_TYPE TYPE NAME").
Property read_property(TextReader& in, const std::string_view* t, std::size_t n) {
  Property p;
  if (n >= 5 && t[1] == "list") {
    p.list = true;
    if (!parse_type(t[2], p.count_type) || !parse_type(t[3], p.type)) in.fail("unknown property type in list");
    p.name = std::string(t[4]);
  } else if (n >= 3) {
    if (!parse_type(t[1], p.type)) in.fail("unknown property type '" + std::string(t[1].substr(0, 30)) + "'");
    p.name = std::string(t[2]);
  } else {
    in.fail("incomplete property line");
  }
  return p;
}

// The header up to and including end_header: the encoding and the elements with their properties.
Header read_header(TextReader& in, const std::string& path) {
  std::string_view line;
  in.next_line(line);
  if (line != "ply") in.fail("not a PLY file (the first line must be 'ply')");
  Header h;
  bool have_format = false;
  std::string_view t[8];
  while (true) {
    if (!in.next_line(line)) in.fail("the header has no 'end_header'");
    const std::size_t n = split_blanks(line, t, 8);
    if (n == 0) continue;
    if (t[0] == "end_header") break;
    if (t[0] == "comment" || t[0] == "obj_info") continue;
    if (t[0] == "format") {
      if (n < 3) in.fail("incomplete format line");
      if (t[1] == "ascii")
        h.encoding = Encoding::Ascii;
      else if (t[1] == "binary_little_endian")
        h.encoding = Encoding::Little;
      else if (t[1] == "binary_big_endian")
        h.encoding = Encoding::Big;
      else
        in.fail("unknown PLY format '" + std::string(t[1].substr(0, 30)) + "'");
      have_format = true;
    } else if (t[0] == "element") {
      if (n < 3) in.fail("an element needs a name and a count");
      Element e;
      e.name = std::string(t[1]);
      TextReader number(path, std::string(t[2]));
      try {
        e.count = number.integer("element count", 0, INT32_MAX);
      } catch (const ParseError& err) {
        in.fail(err.problem());
      }
      h.elements.push_back(std::move(e));
    } else if (t[0] == "property") {
      if (h.elements.empty()) in.fail("a property before any element");
      h.elements.back().properties.push_back(read_property(in, t, n));
    } else {
      in.fail("unknown header line '" + std::string(t[0].substr(0, 30)) + "'");
    }
  }
  if (!have_format) in.fail("the header has no format line");
  return h;
}

// A list property's values, read and dropped.
void skip_list(ValueSource& src, const Property& p) {
  const auto n = as_index(src, src.value(p.count_type, "list length"), "list length");
  for (std::int64_t k = 0; k < n; ++k) src.value(p.type, "list value");
}

// What the elements give the mesh.
struct Body {
  CellSoup soup;
  std::vector<Attribute> vertex_attributes;
  std::vector<Attribute> cell_attributes;
  bool have_vertices = false;
};

// The vertex element: x, y, z; red, green, blue (and alpha) as the colour; other scalars as
// attributes.
void read_vertices(TextReader& in, ValueSource& src, const Element& e, Body& body) {
  body.have_vertices = true;
  int xyz[3] = {-1, -1, -1};
  int rgba[4] = {-1, -1, -1, -1};
  std::vector<int> extra;
  static const char* const kNamed[7] = {"x", "y", "z", "red", "green", "blue", "alpha"};
  for (std::size_t i = 0; i < e.properties.size(); ++i) {
    if (e.properties[i].list) continue;
    const std::string& name = e.properties[i].name;
    const auto named = std::find_if(std::begin(kNamed), std::end(kNamed), [&](const char* n) { return name == n; });
    const auto which = named - std::begin(kNamed);
    if (which < 3)
      xyz[which] = static_cast<int>(i);
    else if (which < 7)
      rgba[which - 3] = static_cast<int>(i);
    else
      extra.push_back(static_cast<int>(i));
  }
  if (xyz[0] < 0 || xyz[1] < 0 || xyz[2] < 0) in.fail("the vertex element lacks x, y or z");
  const bool has_colour = rgba[0] >= 0 && rgba[1] >= 0 && rgba[2] >= 0;
  const std::size_t first_extra = body.vertex_attributes.size();
  for (int k : extra) body.vertex_attributes.push_back({e.properties[static_cast<std::size_t>(k)].name, 1, {}});
  Attribute colour{kColourAttribute, 4, {}};
  body.soup.points.reserve(static_cast<std::size_t>(e.count) * 3);
  std::vector<double> row(e.properties.size());
  for (std::int64_t v = 0; v < e.count; ++v) {
    for (std::size_t i = 0; i < e.properties.size(); ++i) {
      const Property& p = e.properties[i];
      if (p.list)
        skip_list(src, p);
      else
        row[i] = src.value(p.type, p.name.c_str());
    }
    for (int c = 0; c < 3; ++c) body.soup.points.push_back(row[static_cast<std::size_t>(xyz[c])]);
    if (has_colour) {
      for (int c = 0; c < 3; ++c) colour.values.push_back(row[static_cast<std::size_t>(rgba[c])]);
      colour.values.push_back(rgba[3] >= 0 ? row[static_cast<std::size_t>(rgba[3])] : 255.0);
    }
    for (std::size_t k = 0; k < extra.size(); ++k)
      body.vertex_attributes[first_extra + k].values.push_back(row[static_cast<std::size_t>(extra[k])]);
  }
  if (has_colour) body.vertex_attributes.insert(body.vertex_attributes.begin(), std::move(colour));
}

// One face's corners (of the vertex_indices list `indices`; other lists skipped) and scalars.
void read_face(ValueSource& src, const Element& e, std::int64_t f, int indices, std::int64_t nv,
               std::vector<Index>& corners, std::vector<double>& row) {
  corners.clear();
  for (std::size_t i = 0; i < e.properties.size(); ++i) {
    const Property& p = e.properties[i];
    if (!p.list) {
      row[i] = src.value(p.type, p.name.c_str());
      continue;
    }
    const auto n = as_index(src, src.value(p.count_type, "number of face corners"), "number of face corners");
    if (n < 0 || n > 100000) src.fail("face " + std::to_string(f) + " has " + std::to_string(n) + " corners");
    for (std::int64_t k = 0; k < n; ++k) {
      const auto v = as_index(src, src.value(p.type, "vertex index"), "vertex index");
      if (static_cast<int>(i) != indices) continue;
      if (v < 0 || v >= nv)
        src.fail("vertex index " + std::to_string(v) + " is out of range (0.." + std::to_string(nv - 1) + ")");
      corners.push_back(static_cast<Index>(v));
    }
  }
  if (corners.size() < 3) src.fail("face " + std::to_string(f) + " has fewer than 3 corners");
}

// The face element: vertex_indices (fans for polygons), "region" as the region id, other scalars
// as cell attributes.
void read_faces(TextReader& in, ValueSource& src, const Element& e, Body& body) {
  if (!body.have_vertices) in.fail("the face element comes before the vertex element");
  const auto nv = static_cast<std::int64_t>(body.soup.points.size() / 3);
  int indices = -1;
  int region = -1;
  std::vector<int> extra;
  for (std::size_t i = 0; i < e.properties.size(); ++i) {
    const Property& p = e.properties[i];
    if (p.list && (p.name == "vertex_indices" || p.name == "vertex_index"))
      indices = static_cast<int>(i);
    else if (!p.list && p.name == "region")
      region = static_cast<int>(i);
    else if (!p.list)
      extra.push_back(static_cast<int>(i));
  }
  if (indices < 0) in.fail("the face element has no vertex_indices list");
  const std::size_t first_extra = body.cell_attributes.size();
  for (int k : extra) body.cell_attributes.push_back({e.properties[static_cast<std::size_t>(k)].name, 1, {}});
  std::vector<double> row(e.properties.size());
  std::vector<Index> corners;
  CellSoup& soup = body.soup;
  for (std::int64_t f = 0; f < e.count; ++f) {
    read_face(src, e, f, indices, nv, corners, row);
    const Index r =
        region >= 0 ? static_cast<Index>(as_index(src, row[static_cast<std::size_t>(region)], "region")) : 0;
    for (std::size_t i = 1; i + 1 < corners.size(); ++i) {
      soup.cells[2].insert(soup.cells[2].end(), {corners[0], corners[i], corners[i + 1]});
      soup.regions[2].push_back(r);
      for (std::size_t k = 0; k < extra.size(); ++k)
        body.cell_attributes[first_extra + k].values.push_back(row[static_cast<std::size_t>(extra[k])]);
    }
  }
  soup.has_regions[2] = region >= 0;
}

}  // namespace

Mesh read_ply(const std::string& path) {
  TextReader in(path);
  const Header header = read_header(in, path);
  ByteReader bytes(in.path(), in.contents(), in.position());
  ValueSource src(in, header.encoding == Encoding::Ascii ? nullptr : &bytes, header.encoding == Encoding::Big);
  Body body;
  for (const Element& e : header.elements) {
    std::size_t min_bytes = 0;
    for (const Property& p : e.properties) min_bytes += p.list ? type_size(p.count_type) : type_size(p.type);
    src.check_count(e.count, std::max<std::size_t>(min_bytes, 1), e.name.c_str());
    if (e.name == "vertex") {
      read_vertices(in, src, e, body);
    } else if (e.name == "face") {
      read_faces(in, src, e, body);
    } else {
      for (std::int64_t i = 0; i < e.count; ++i)
        for (const Property& p : e.properties) {
          if (p.list)
            skip_list(src, p);
          else
            src.value(p.type, p.name.c_str());
        }
    }
  }
  Mesh m = finish_soup(std::move(body.soup), path, false, 3);
  m.set_vertex_attributes(std::move(body.vertex_attributes));
  m.set_cell_attributes(std::move(body.cell_attributes));
  return m;
}

void write_ply(const Mesh& given, const std::string& path, bool binary) {
  require_kind(given, "PLY", {{2, 3}, {2, 2}});  // (before lifting: the message names the mesh's own space)
  Mesh lifted;
  const Mesh& mesh = in_space(given, lifted);
  const Attribute* colour = mesh.find_vertex_attribute(kColourAttribute);
  if (colour && colour->components != 3 && colour->components != 4) colour = nullptr;
  std::vector<const Attribute*> vertex_scalars;
  for (const Attribute& a : mesh.vertex_attributes)
    if (a.components == 1) vertex_scalars.push_back(&a);
  std::vector<const Attribute*> cell_scalars;
  for (const Attribute& a : mesh.cell_attributes)
    if (a.components == 1 && a.name != "region") cell_scalars.push_back(&a);

  std::ostringstream header;
  header << "ply\nformat " << (binary ? "binary_little_endian" : "ascii") << " 1.0\ncomment written by amesh\n";
  header << "element vertex " << mesh.vertex_count() << "\nproperty double x\nproperty double y\nproperty double z\n";
  if (colour) header << "property uchar red\nproperty uchar green\nproperty uchar blue\nproperty uchar alpha\n";
  for (const Attribute* a : vertex_scalars) header << "property double " << a->name << '\n';
  header << "element face " << mesh.cell_count() << "\nproperty list uchar int vertex_indices\n";
  if (mesh.has_regions()) header << "property int region\n";
  for (const Attribute* a : cell_scalars) header << "property double " << a->name << '\n';
  header << "end_header\n";

  std::string out = header.str();
  auto put = [&out](const void* p, std::size_t n) { out.append(static_cast<const char*>(p), n); };
  std::ostringstream text;
  auto byte_of = [](double x) { return static_cast<std::uint8_t>(std::clamp(std::lround(x), 0L, 255L)); };
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    for (int c = 0; c < 3; ++c) {
      const double x = mesh.points[3 * v + static_cast<std::size_t>(c)];
      if (binary)
        put(&x, 8);
      else
        text << format_double(x) << ' ';
    }
    if (colour) {
      const auto nc = static_cast<std::size_t>(colour->components);
      for (std::size_t c = 0; c < 4; ++c) {
        const std::uint8_t b = c < nc ? byte_of(colour->values[v * nc + c]) : 255;
        if (binary)
          put(&b, 1);
        else
          text << int{b} << ' ';
      }
    }
    for (const Attribute* a : vertex_scalars) {
      if (binary)
        put(&a->values[v], 8);
      else
        text << format_double(a->values[v]) << ' ';
    }
    if (!binary) text << '\n';
  }
  for (std::size_t c = 0; c < mesh.cell_count(); ++c) {
    const std::uint8_t three = 3;
    if (binary)
      put(&three, 1);
    else
      text << "3";
    for (std::size_t k = 0; k < 3; ++k) {
      const std::int32_t id = mesh.cells[3 * c + k];
      if (binary)
        put(&id, 4);
      else
        text << ' ' << id;
    }
    if (mesh.has_regions()) {
      const std::int32_t r = mesh.regions[c];
      if (binary)
        put(&r, 4);
      else
        text << ' ' << r;
    }
    for (const Attribute* a : cell_scalars) {
      if (binary)
        put(&a->values[c], 8);
      else
        text << ' ' << format_double(a->values[c]);
    }
    if (!binary) text << '\n';
  }
  if (!binary) out += text.str();
  write_binary_file(path, out);
}

}  // namespace amesh::io
