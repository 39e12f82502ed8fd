// Gmsh .msh reading, versions 2.2 and 4.1, ASCII and binary (either byte order, 4- or 8-byte
// size_t); the writers are in format_msh_write.cpp.
// Regions are physical tags (4.1: the entity's first physical tag, else the entity tag);
// higher-order elements keep their corner nodes.
#include <bit>
#include <cmath>
#include <cstring>
#include <map>
#include <sstream>
#include <unordered_map>

#include "core/errors.h"
#include "core/io/byte_reader.h"
#include "core/io/formats.h"

namespace amesh::io {
namespace {

struct ElementType {
  int dimension;  // -1: unsupported
  int nodes;
  const char* name;
};

ElementType element_type(std::int64_t type) {
  switch (type) {
    case 15:
      return {0, 1, "point"};
    case 1:
      return {1, 2, "line"};
    case 2:
      return {2, 3, "triangle"};
    case 4:
      return {3, 4, "tetrahedron"};
    case 8:
      return {1, 3, "3-node line"};
    case 9:
      return {2, 6, "6-node triangle"};
    case 11:
      return {3, 10, "10-node tetrahedron"};
    case 3:
      return {-1, 4, "quadrangle"};
    case 5:
      return {-1, 8, "hexahedron"};
    case 6:
      return {-1, 6, "prism"};
    case 7:
      return {-1, 5, "pyramid"};
    default:
      return {-1, 0, nullptr};
  }
}

// The binary sections: values in the file's byte order, Gmsh's size_t of 4 or 8 bytes. Every read
// is bounds-checked and every failure names the byte offset.
class BinaryIn {
 public:
  BinaryIn(const TextReader& text, bool big_endian, int size_bytes)
      : bytes_(text.path(), text.contents(), text.position()), big_(big_endian), size_bytes_(size_bytes) {}

  std::size_t position() const { return bytes_.position(); }
  std::int64_t i32(const char* what) { return bytes_.read<std::int32_t>(big_, what); }
  // A size_t value that must lie in [min, max].
  std::int64_t size(const char* what, std::int64_t min = 0, std::int64_t max = INT32_MAX) {
    const std::uint64_t v =
        size_bytes_ == 8 ? bytes_.read<std::uint64_t>(big_, what) : bytes_.read<std::uint32_t>(big_, what);
    if (v > static_cast<std::uint64_t>(max) || static_cast<std::int64_t>(v) < min) {
      fail(std::string(what) + " is " + std::to_string(v) + ", outside [" + std::to_string(min) + ", " +
           std::to_string(max) + "]");
    }
    return static_cast<std::int64_t>(v);
  }
  std::int64_t tag(const char* what) { return size(what, INT64_MIN, INT64_MAX); }
  double real(const char* what) {
    const double x = bytes_.read<double>(big_, what);
    if (!std::isfinite(x)) fail(std::string(what) + " is not finite");
    return x;
  }
  void check_count(std::int64_t count, std::int64_t item_bytes, const char* what) const {
    bytes_.check_count(static_cast<std::uint64_t>(count), static_cast<std::uint64_t>(item_bytes), what);
  }
  int size_bytes() const { return size_bytes_; }
  [[noreturn]] void fail(const std::string& problem) const { bytes_.fail(problem); }

 private:
  ByteReader bytes_;
  bool big_;
  int size_bytes_;
};

// Node tags can be sparse: map tag -> index.
class NodeTags {
 public:
  template <class Reader>
  void add(const Reader& in, std::int64_t tag, Index index) {
    // Gmsh numbers nodes from 1: a tag of 0 or below is not a node of a valid file.
    if (tag <= 0) in.fail("node tag " + std::to_string(tag) + " is not positive (Gmsh node tags start at 1)");
    if (!map_.emplace(tag, index).second) in.fail("node tag " + std::to_string(tag) + " appears twice");
  }
  template <class Reader>
  Index find(const Reader& in, std::int64_t tag) const {
    const auto it = map_.find(tag);
    if (it == map_.end()) in.fail("element refers to node " + std::to_string(tag) + ", which is not defined");
    return it->second;
  }
  void reserve(std::size_t n) { map_.reserve(n); }

 private:
  std::unordered_map<std::int64_t, Index> map_;
};

// A section name as a message shows it: its first 40 bytes, any byte beyond printable ASCII as
// \xNN (a damaged binary file made "names" of a thousand raw bytes).
std::string section_text(std::string_view name) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (const char ch : name.substr(0, 40)) {
    const auto c = static_cast<unsigned char>(ch);
    if (c > 0x20 && c < 0x7f) {
      out += ch;
    } else {
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  return name.size() > 40 ? out + "..." : out;
}

void skip_section(TextReader& in, std::string_view name) {
  const std::string end = "$End" + std::string(name.substr(1));
  const std::int64_t start_line = in.line();
  while (!in.at_end()) {
    if (iequals(in.token("section end"), end)) return;
  }
  in.fail_at_line(start_line, "section " + section_text(name) + " is not closed by " + section_text(end));
}

template <class Reader>
ElementType checked_type(const Reader& in, std::int64_t type, std::int64_t element_tag) {
  const ElementType t = element_type(type);
  if (t.nodes == 0) in.fail("element " + std::to_string(element_tag) + " has unknown type " + std::to_string(type));
  if (t.dimension < 0) {
    in.fail("element " + std::to_string(element_tag) + " is a " + t.name +
            ", which is not supported (only points, lines, triangles and tetrahedra)");
  }
  return t;
}

// One element of type `t` whose node tags come from `next_node()`.
template <class Reader, class NextNode>
void add_element(const Reader& in, CellSoup& soup, const NodeTags& tags, const ElementType& t, std::int64_t region,
                 bool has_region, NextNode&& next_node) {
  const auto p = static_cast<std::size_t>(t.dimension);
  for (int k = 0; k < t.nodes; ++k) {
    const Index v = tags.find(in, next_node());
    if (k <= t.dimension && t.dimension > 0) soup.cells[p].push_back(v);
  }
  if (t.dimension > 0) {
    soup.regions[p].push_back(static_cast<Index>(region));
    soup.has_regions[p] = soup.has_regions[p] || has_region;
  }
}

// Where the binary data of a section begins: after the end of the line of its last ASCII token.
BinaryIn binary_after_line(TextReader& in, bool big_endian, int size_bytes) {
  in.skip_line();
  return BinaryIn(in, big_endian, size_bytes);
}

void resume_text(TextReader& in, const BinaryIn& b) { in.set_position(b.position(), in.line()); }

struct Format {
  bool v4 = false;
  bool binary = false;
  bool big_endian = false;
  int size_bytes = 8;
};

// ---- version 2.2 ----

void read_nodes_22(TextReader& in, const Format& f, CellSoup& soup, NodeTags& tags) {
  const auto count = in.integer("number of nodes", 0, INT32_MAX);
  in.check_count(count, f.binary ? 28 : 8, "nodes");
  soup.points.reserve(static_cast<std::size_t>(count) * 3);
  tags.reserve(static_cast<std::size_t>(count));
  if (f.binary) {
    BinaryIn b = binary_after_line(in, f.big_endian, f.size_bytes);
    for (std::int64_t i = 0; i < count; ++i) {
      tags.add(b, b.i32("node tag"), static_cast<Index>(i));
      for (int c = 0; c < 3; ++c) soup.points.push_back(b.real("node coordinate"));
    }
    resume_text(in, b);
  } else {
    for (std::int64_t i = 0; i < count; ++i) {
      tags.add(in, in.integer("node tag"), static_cast<Index>(i));
      for (int c = 0; c < 3; ++c) soup.points.push_back(in.real("node coordinate"));
    }
  }
  in.expect("$EndNodes");
}

void read_elements_22_binary(TextReader& in, const Format& f, std::int64_t count, CellSoup& soup,
                             const NodeTags& tags) {
  BinaryIn b = binary_after_line(in, f.big_endian, f.size_bytes);
  std::int64_t seen = 0;
  while (seen < count) {
    // A group header: type, number of elements that follow, number of tags of each.
    const auto type = b.i32("element type");
    const auto n = b.i32("elements in group");
    const auto ntags = b.i32("number of element tags");
    if (n < 1 || n > count - seen) {
      b.fail("an element group of " + std::to_string(n) + " elements, but " + std::to_string(count - seen) +
             " remain of the header's " + std::to_string(count));
    }
    if (ntags < 0 || ntags > 100) b.fail("an element group with " + std::to_string(ntags) + " tags per element");
    const ElementType t = checked_type(b, type, seen + 1);
    b.check_count(n, 4 * (1 + ntags + t.nodes), "elements");
    for (std::int64_t i = 0; i < n; ++i) {
      b.i32("element tag");
      std::int64_t physical = 0;
      for (std::int64_t k = 0; k < ntags; ++k) {
        const auto value = b.i32("element tag value");
        if (k == 0) physical = value;
      }
      add_element(b, soup, tags, t, physical, ntags > 0, [&] { return b.i32("node tag"); });
    }
    seen += n;
  }
  resume_text(in, b);
}

void read_elements_22(TextReader& in, const Format& f, CellSoup& soup, const NodeTags& tags) {
  const auto count = in.integer("number of elements", 0, INT32_MAX);
  in.check_count(count, f.binary ? 12 : 10, "elements");
  if (f.binary) {
    read_elements_22_binary(in, f, count, soup, tags);
  } else {
    for (std::int64_t i = 0; i < count; ++i) {
      const auto tag = in.integer("element tag");
      const auto type = in.integer("element type");
      const auto ntags = in.integer("number of element tags", 0, 100);
      std::int64_t physical = 0;
      for (std::int64_t k = 0; k < ntags; ++k) {
        const auto value = in.integer("element tag value", INT32_MIN, INT32_MAX);
        if (k == 0) physical = value;
      }
      const ElementType t = checked_type(in, type, tag);
      add_element(in, soup, tags, t, physical, ntags > 0, [&] { return in.integer("node tag"); });
    }
  }
  in.expect("$EndElements");
}

// ---- version 4.1 ----
// The text and binary layouts hold the same values; these adapters read them from either, with
// Gmsh's types (int, size_t, double) in binary.

struct TextValues {
  TextReader& in;
  std::int64_t i32(const char* what, std::int64_t min = INT32_MIN, std::int64_t max = INT32_MAX) {
    return in.integer(what, min, max);
  }
  std::int64_t size(const char* what, std::int64_t min = 0, std::int64_t max = INT32_MAX) {
    return in.integer(what, min, max);
  }
  std::int64_t tag(const char* what) { return in.integer(what); }
  double real(const char* what) { return in.real(what); }
  void check_count(std::int64_t count, std::int64_t, std::int64_t text_bytes, const char* what) {
    in.check_count(count, text_bytes, what);
  }
  [[noreturn]] void fail(const std::string& problem) const { in.fail(problem); }
};

struct BinaryValues {
  BinaryIn& b;
  std::int64_t i32(const char* what, std::int64_t min = INT32_MIN, std::int64_t max = INT32_MAX) {
    const auto v = b.i32(what);
    if (v < min || v > max)
      b.fail(std::string(what) + " is " + std::to_string(v) + ", outside [" + std::to_string(min) + ", " +
             std::to_string(max) + "]");
    return v;
  }
  std::int64_t size(const char* what, std::int64_t min = 0, std::int64_t max = INT32_MAX) {
    return b.size(what, min, max);
  }
  std::int64_t tag(const char* what) { return b.tag(what); }
  double real(const char* what) { return b.real(what); }
  void check_count(std::int64_t count, std::int64_t binary_bytes, std::int64_t, const char* what) {
    b.check_count(count, binary_bytes, what);
  }
  [[noreturn]] void fail(const std::string& problem) const { b.fail(problem); }
};

// Runs `read(values)` on the section's values, text or binary, and then expects `end`.
template <class Read>
void read_section(TextReader& in, const Format& f, const char* end, Read&& read) {
  if (f.binary) {
    BinaryIn b = binary_after_line(in, f.big_endian, f.size_bytes);
    BinaryValues values{b};
    read(values);
    resume_text(in, b);
  } else {
    TextValues values{in};
    read(values);
  }
  in.expect(end);
}

// (dimension, entity tag) -> first physical tag.
using EntityPhysicals = std::map<std::pair<int, std::int64_t>, std::int64_t>;

template <class Values>
EntityPhysicals read_entities_41(Values& in, int size_bytes) {
  EntityPhysicals out;
  std::int64_t counts[4];
  for (auto& c : counts) c = in.size("number of entities");
  for (int dim = 0; dim < 4; ++dim) {
    in.check_count(counts[dim], dim == 0 ? 4 + 24 + size_bytes : 4 + 48 + 2 * size_bytes, 8, "entities");
    for (std::int64_t e = 0; e < counts[dim]; ++e) {
      const auto tag = in.i32("entity tag");
      for (int c = 0; c < (dim == 0 ? 3 : 6); ++c) in.real("entity bounding box");
      const auto physicals = in.size("number of physical tags", 0, 100000);
      for (std::int64_t k = 0; k < physicals; ++k) {
        const auto value = in.i32("physical tag");
        if (k == 0) out[{dim, tag}] = value;
      }
      if (dim > 0) {
        const auto bounding = in.size("number of bounding entities");
        in.check_count(bounding, 4, 2, "bounding entities");
        for (std::int64_t k = 0; k < bounding; ++k) in.i32("bounding entity tag");
      }
    }
  }
  return out;
}

template <class Values>
void read_nodes_41(Values& in, int size_bytes, CellSoup& soup, NodeTags& tags) {
  const auto blocks = in.size("number of node blocks");
  const auto count = in.size("number of nodes");
  in.tag("minimum node tag");
  in.tag("maximum node tag");
  in.check_count(count, size_bytes + 24, 8, "nodes");
  in.check_count(blocks, 12 + size_bytes, 8, "node blocks");
  soup.points.reserve(static_cast<std::size_t>(count) * 3);
  tags.reserve(static_cast<std::size_t>(count));
  std::int64_t seen = 0;
  for (std::int64_t b = 0; b < blocks; ++b) {
    in.i32("entity dimension", 0, 3);
    in.i32("entity tag");
    const auto parametric = in.i32("parametric flag", 0, 1);
    const auto n = in.size("nodes in block");
    if (seen + n > count) in.fail("node blocks hold more nodes than the header's " + std::to_string(count));
    if (parametric) in.fail("parametric node coordinates are not supported");
    in.check_count(n, size_bytes + 24, 8, "nodes");
    for (std::int64_t i = 0; i < n; ++i) tags.add(in, in.tag("node tag"), static_cast<Index>(seen + i));
    for (std::int64_t i = 0; i < n; ++i) {
      for (int c = 0; c < 3; ++c) soup.points.push_back(in.real("node coordinate"));
    }
    seen += n;
  }
  if (seen != count)
    in.fail("node blocks hold " + std::to_string(seen) + " nodes, the header says " + std::to_string(count));
}

template <class Values>
void read_elements_41(Values& in, int size_bytes, CellSoup& soup, const NodeTags& tags,
                      const EntityPhysicals& physicals) {
  const auto blocks = in.size("number of element blocks");
  const auto count = in.size("number of elements");
  in.tag("minimum element tag");
  in.tag("maximum element tag");
  in.check_count(count, 2 * size_bytes, 4, "elements");
  in.check_count(blocks, 12 + size_bytes, 8, "element blocks");
  std::int64_t seen = 0;
  for (std::int64_t b = 0; b < blocks; ++b) {
    const auto dim = in.i32("entity dimension", 0, 3);
    const auto entity = in.i32("entity tag");
    const auto type = in.i32("element type");
    const auto n = in.size("elements in block");
    if (seen + n > count) in.fail("element blocks hold more elements than the header's " + std::to_string(count));
    const ElementType t = checked_type(in, type, seen + 1);
    in.check_count(n, size_bytes * (1 + t.nodes), 2 * (1 + t.nodes), "elements");
    const auto it = physicals.find({static_cast<int>(dim), entity});
    const std::int64_t region = it != physicals.end() ? it->second : entity;
    // Without any physical group the file carries no regions.
    const bool has_region = !physicals.empty();
    for (std::int64_t i = 0; i < n; ++i) {
      in.tag("element tag");
      add_element(in, soup, tags, t, region, has_region, [&] { return in.tag("node tag"); });
    }
    seen += n;
  }
  if (seen != count)
    in.fail("element blocks hold " + std::to_string(seen) + " elements, the header says " + std::to_string(count));
}

Format read_header(TextReader& in) {
  in.expect("$MeshFormat");
  const double version = in.real("format version");
  Format f;
  f.binary = in.integer("file type", 0, 1) == 1;
  f.v4 = version >= 4.0;
  if (!(version == 2.2 || version == 2.0 || version == 2.1 || version == 4.1)) {
    in.fail("format version " + format_double(version) + " is not supported (2.2 or 4.1)");
  }
  const auto data_size = in.integer("data size");
  if (f.binary) {
    if (data_size != 4 && data_size != 8)
      in.fail("data size " + std::to_string(data_size) + " (the size of size_t) must be 4 or 8");
    f.size_bytes = static_cast<int>(data_size);
    // The integer 1 in the writer's byte order.
    BinaryIn b = binary_after_line(in, false, f.size_bytes);
    const std::int64_t one = b.i32("the byte-order mark (the integer 1)");
    if (one == 0x01000000) {
      f.big_endian = true;
    } else if (one != 1) {
      b.fail("the byte-order mark is " + std::to_string(one) + ", not the integer 1 in either byte order");
    }
    resume_text(in, b);
  }
  in.expect("$EndMeshFormat");
  return f;
}

}  // namespace

Mesh read_msh(const std::string& path) {
  TextReader in(path);
  const Format f = read_header(in);
  CellSoup soup;
  NodeTags tags;
  EntityPhysicals physicals;
  bool nodes = false;
  bool elements = false;
  while (!in.at_end()) {
    const std::string_view section = in.token("section");
    if (section.empty() || section[0] != '$')
      in.fail("expected a section such as $Nodes, found '" + section_text(section) + "'");
    if (iequals(section, "$Nodes")) {
      if (nodes) in.fail("a second $Nodes section");
      if (f.v4) {
        read_section(in, f, "$EndNodes", [&](auto& values) { read_nodes_41(values, f.size_bytes, soup, tags); });
      } else {
        read_nodes_22(in, f, soup, tags);
      }
      nodes = true;
    } else if (iequals(section, "$Elements")) {
      if (!nodes) in.fail("$Elements before $Nodes");
      if (f.v4) {
        read_section(in, f, "$EndElements",
                     [&](auto& values) { read_elements_41(values, f.size_bytes, soup, tags, physicals); });
      } else {
        read_elements_22(in, f, soup, tags);
      }
      elements = true;
    } else if (f.v4 && iequals(section, "$Entities")) {
      read_section(in, f, "$EndEntities", [&](auto& values) { physicals = read_entities_41(values, f.size_bytes); });
    } else {
      skip_section(in, section);
    }
  }
  if (!nodes) throw ParseError(path, 0, -1, "no $Nodes section");
  if (!elements) throw ParseError(path, 0, -1, "no $Elements section");
  return finish_soup(std::move(soup), path, true);
}

}  // namespace amesh::io
