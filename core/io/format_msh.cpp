// Gmsh .msh, ASCII versions 2.2 and 4.1. Regions are physical tags (4.1: the entity's first
// physical tag, else the entity tag); higher-order elements keep their corner nodes.
#include <map>
#include <sstream>
#include <unordered_map>

#include "core/errors.h"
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
    case 15: return {0, 1, "point"};
    case 1: return {1, 2, "line"};
    case 2: return {2, 3, "triangle"};
    case 4: return {3, 4, "tetrahedron"};
    case 8: return {1, 3, "3-node line"};
    case 9: return {2, 6, "6-node triangle"};
    case 11: return {3, 10, "10-node tetrahedron"};
    case 3: return {-1, 4, "quadrangle"};
    case 5: return {-1, 8, "hexahedron"};
    case 6: return {-1, 6, "prism"};
    case 7: return {-1, 5, "pyramid"};
    default: return {-1, 0, nullptr};
  }
}

// Node tags can be sparse: map tag -> index.
class NodeTags {
 public:
  void add(TextReader& in, std::int64_t tag, Index index) {
    // Gmsh numbers nodes from 1: a tag of 0 or below is not a node of a valid file.
    if (tag <= 0) in.fail("node tag " + std::to_string(tag) + " is not positive (Gmsh node tags start at 1)");
    if (!map_.emplace(tag, index).second) in.fail("node tag " + std::to_string(tag) + " appears twice");
  }
  Index find(TextReader& in, std::int64_t tag) const {
    const auto it = map_.find(tag);
    if (it == map_.end()) in.fail("element refers to node " + std::to_string(tag) + ", which is not defined");
    return it->second;
  }

 private:
  std::unordered_map<std::int64_t, Index> map_;
};

void skip_section(TextReader& in, std::string_view name) {
  const std::string end = "$End" + std::string(name.substr(1));
  const std::int64_t start_line = in.line();
  while (!in.at_end()) {
    if (iequals(in.token("section end"), end)) return;
  }
  in.fail_at_line(start_line, "section " + std::string(name) + " is not closed by " + end);
}

void expect_end(TextReader& in, const char* end) { in.expect(end); }

void add_element(TextReader& in, CellSoup& soup, const NodeTags& tags, std::int64_t type, std::int64_t region,
                 bool has_region, std::int64_t element_tag) {
  const ElementType t = element_type(type);
  if (t.nodes == 0) in.fail("element " + std::to_string(element_tag) + " has unknown type " + std::to_string(type));
  if (t.dimension < 0) {
    in.fail("element " + std::to_string(element_tag) + " is a " + t.name +
            ", which is not supported (only points, lines, triangles and tetrahedra)");
  }
  const auto p = static_cast<std::size_t>(t.dimension);
  for (int k = 0; k < t.nodes; ++k) {
    const Index v = tags.find(in, in.integer("node tag"));
    if (k <= t.dimension && t.dimension > 0) soup.cells[p].push_back(v);
  }
  if (t.dimension > 0) {
    soup.regions[p].push_back(static_cast<Index>(region));
    soup.has_regions[p] = soup.has_regions[p] || has_region;
  }
}

void read_nodes_22(TextReader& in, CellSoup& soup, NodeTags& tags) {
  const auto count = in.integer("number of nodes", 0, INT32_MAX);
  in.check_count(count, 8, "nodes");
  soup.points.reserve(static_cast<std::size_t>(count) * 3);
  for (std::int64_t i = 0; i < count; ++i) {
    tags.add(in, in.integer("node tag"), static_cast<Index>(i));
    for (int c = 0; c < 3; ++c) soup.points.push_back(in.real("node coordinate"));
  }
  expect_end(in, "$EndNodes");
}

void read_elements_22(TextReader& in, CellSoup& soup, const NodeTags& tags) {
  const auto count = in.integer("number of elements", 0, INT32_MAX);
  in.check_count(count, 10, "elements");
  for (std::int64_t i = 0; i < count; ++i) {
    const auto tag = in.integer("element tag");
    const auto type = in.integer("element type");
    const auto ntags = in.integer("number of element tags", 0, 100);
    std::int64_t physical = 0;
    for (std::int64_t k = 0; k < ntags; ++k) {
      const auto value = in.integer("element tag value", INT32_MIN, INT32_MAX);
      if (k == 0) physical = value;
    }
    add_element(in, soup, tags, type, physical, ntags > 0, tag);
  }
  expect_end(in, "$EndElements");
}

// (dimension, entity tag) -> first physical tag.
using EntityPhysicals = std::map<std::pair<int, std::int64_t>, std::int64_t>;

EntityPhysicals read_entities_41(TextReader& in) {
  EntityPhysicals out;
  std::int64_t counts[4];
  for (auto& c : counts) c = in.integer("number of entities", 0, INT32_MAX);
  for (int dim = 0; dim < 4; ++dim) {
    in.check_count(counts[dim], 8, "entities");
    for (std::int64_t e = 0; e < counts[dim]; ++e) {
      const auto tag = in.integer("entity tag");
      for (int c = 0; c < (dim == 0 ? 3 : 6); ++c) in.real("entity bounding box");
      const auto physicals = in.integer("number of physical tags", 0, 100000);
      for (std::int64_t k = 0; k < physicals; ++k) {
        const auto value = in.integer("physical tag", INT32_MIN, INT32_MAX);
        if (k == 0) out[{dim, tag}] = value;
      }
      if (dim > 0) {
        const auto bounding = in.integer("number of bounding entities", 0, INT32_MAX);
        in.check_count(bounding, 2, "bounding entities");
        for (std::int64_t k = 0; k < bounding; ++k) in.integer("bounding entity tag");
      }
    }
  }
  expect_end(in, "$EndEntities");
  return out;
}

void read_nodes_41(TextReader& in, CellSoup& soup, NodeTags& tags) {
  const auto blocks = in.integer("number of node blocks", 0, INT32_MAX);
  const auto count = in.integer("number of nodes", 0, INT32_MAX);
  in.integer("minimum node tag");
  in.integer("maximum node tag");
  in.check_count(count, 8, "nodes");
  in.check_count(blocks, 8, "node blocks");
  soup.points.reserve(static_cast<std::size_t>(count) * 3);
  std::int64_t seen = 0;
  for (std::int64_t b = 0; b < blocks; ++b) {
    in.integer("entity dimension", 0, 3);
    in.integer("entity tag");
    const auto parametric = in.integer("parametric flag", 0, 1);
    const auto n = in.integer("nodes in block", 0, INT32_MAX);
    if (seen + n > count) in.fail("node blocks hold more nodes than the header's " + std::to_string(count));
    in.check_count(n, 8, "nodes");
    for (std::int64_t i = 0; i < n; ++i) tags.add(in, in.integer("node tag"), static_cast<Index>(seen + i));
    for (std::int64_t i = 0; i < n; ++i) {
      for (int c = 0; c < 3; ++c) soup.points.push_back(in.real("node coordinate"));
      if (parametric) in.fail("parametric node coordinates are not supported");
    }
    seen += n;
  }
  if (seen != count) in.fail("node blocks hold " + std::to_string(seen) + " nodes, the header says " + std::to_string(count));
  expect_end(in, "$EndNodes");
}

void read_elements_41(TextReader& in, CellSoup& soup, const NodeTags& tags, const EntityPhysicals& physicals) {
  const auto blocks = in.integer("number of element blocks", 0, INT32_MAX);
  const auto count = in.integer("number of elements", 0, INT32_MAX);
  in.integer("minimum element tag");
  in.integer("maximum element tag");
  in.check_count(count, 4, "elements");
  in.check_count(blocks, 8, "element blocks");
  std::int64_t seen = 0;
  for (std::int64_t b = 0; b < blocks; ++b) {
    const auto dim = in.integer("entity dimension", 0, 3);
    const auto entity = in.integer("entity tag");
    const auto type = in.integer("element type");
    const auto n = in.integer("elements in block", 0, INT32_MAX);
    if (seen + n > count) in.fail("element blocks hold more elements than the header's " + std::to_string(count));
    const auto it = physicals.find({static_cast<int>(dim), entity});
    const std::int64_t region = it != physicals.end() ? it->second : entity;
    // Without any physical group the file carries no regions.
    const bool has_region = !physicals.empty();
    for (std::int64_t i = 0; i < n; ++i) {
      const auto tag = in.integer("element tag");
      add_element(in, soup, tags, type, region, has_region, tag);
    }
    seen += n;
  }
  if (seen != count) in.fail("element blocks hold " + std::to_string(seen) + " elements, the header says " + std::to_string(count));
  expect_end(in, "$EndElements");
}

constexpr int kGmshType[] = {15, 1, 2, 4};

void write_nodes_header(std::ostringstream& out, const char* version) {
  out << "$MeshFormat\n" << version << " 0 8\n$EndMeshFormat\n";
}

void write_coordinates(std::ostringstream& out, const Mesh& mesh, std::size_t v) {
  const auto d = static_cast<std::size_t>(mesh.dimension);
  out << format_double(mesh.points[v * d]) << ' ' << format_double(mesh.points[v * d + 1]) << ' '
      << (d == 3 ? format_double(mesh.points[v * d + 2]) : std::string("0"));
}

}  // namespace

Mesh read_msh(const std::string& path) {
  TextReader in(path);
  in.expect("$MeshFormat");
  const double version = in.real("format version");
  const auto file_type = in.integer("file type", 0, 1);
  in.integer("data size");
  if (file_type != 0) in.fail("binary .msh files are not supported (only ASCII)");
  const bool v4 = version >= 4.0;
  if (!(version == 2.2 || version == 2.0 || version == 2.1 || version == 4.1)) {
    in.fail("format version " + format_double(version) + " is not supported (2.2 or 4.1)");
  }
  in.expect("$EndMeshFormat");
  CellSoup soup;
  NodeTags tags;
  EntityPhysicals physicals;
  bool nodes = false;
  bool elements = false;
  while (!in.at_end()) {
    const std::string_view section = in.token("section");
    if (section.empty() || section[0] != '$') in.fail("expected a section such as $Nodes, found '" + std::string(section.substr(0, 40)) + "'");
    if (iequals(section, "$Nodes")) {
      if (nodes) in.fail("a second $Nodes section");
      v4 ? read_nodes_41(in, soup, tags) : read_nodes_22(in, soup, tags);
      nodes = true;
    } else if (iequals(section, "$Elements")) {
      if (!nodes) in.fail("$Elements before $Nodes");
      v4 ? read_elements_41(in, soup, tags, physicals) : read_elements_22(in, soup, tags);
      elements = true;
    } else if (v4 && iequals(section, "$Entities")) {
      physicals = read_entities_41(in);
    } else {
      skip_section(in, section);
    }
  }
  if (!nodes) throw ParseError(path, 0, -1, "no $Nodes section");
  if (!elements) throw ParseError(path, 0, -1, "no $Elements section");
  return finish_soup(std::move(soup), path, true);
}

void write_msh22(const Mesh& mesh, const std::string& path) {
  std::ostringstream out;
  write_nodes_header(out, "2.2");
  out << "$Nodes\n" << mesh.vertex_count() << '\n';
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    out << v + 1 << ' ';
    write_coordinates(out, mesh, v);
    out << '\n';
  }
  out << "$EndNodes\n$Elements\n" << mesh.cell_count() << '\n';
  const auto k = static_cast<std::size_t>(mesh.vertices_per_cell());
  const int type = kGmshType[mesh.cell_dimension];
  for (std::size_t c = 0; c < mesh.cell_count(); ++c) {
    const Index region = mesh.has_regions() ? mesh.regions[c] : 0;
    out << c + 1 << ' ' << type;
    if (mesh.has_regions()) {
      out << " 2 " << region << ' ' << region;
    } else {
      out << " 0";
    }
    for (std::size_t i = 0; i < k; ++i) out << ' ' << mesh.cells[c * k + i] + 1;
    out << '\n';
  }
  out << "$EndElements\n";
  write_text_file(path, out.str());
}

void write_msh41(const Mesh& mesh, const std::string& path) {
  std::ostringstream out;
  write_nodes_header(out, "4.1");
  // One entity of the cell dimension per region (entity tags 1..k, physical tag = region); the
  // elements go in blocks of consecutive cells with the same region, so their order is kept.
  const int p = mesh.cell_dimension;
  const std::size_t n = mesh.cell_count();
  auto region_of = [&](std::size_t c) { return mesh.has_regions() ? mesh.regions[c] : 0; };
  std::map<Index, int> entity_of;
  for (std::size_t c = 0; c < n; ++c) entity_of.emplace(region_of(c), 0);
  if (entity_of.empty()) entity_of.emplace(0, 0);
  int next_entity = 1;
  for (auto& [region, entity] : entity_of) entity = next_entity++;
  std::vector<std::pair<std::size_t, std::size_t>> runs;  // [begin, end)
  for (std::size_t c = 0; c < n; ++c) {
    if (runs.empty() || region_of(c) != region_of(runs.back().first)) runs.push_back({c, c});
    runs.back().second = c + 1;
  }

  double lo[3] = {0, 0, 0};
  double hi[3] = {0, 0, 0};
  const auto d = static_cast<std::size_t>(mesh.dimension);
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v)
    for (std::size_t c = 0; c < d; ++c) {
      const double x = mesh.points[v * d + c];
      if (v == 0 || x < lo[c]) lo[c] = x;
      if (v == 0 || x > hi[c]) hi[c] = x;
    }
  out << "$Entities\n";
  for (int dim = 0; dim < 4; ++dim) out << (dim == p ? entity_of.size() : 0) << (dim == 3 ? '\n' : ' ');
  for (const auto& [region, entity] : entity_of) {
    out << entity;
    const int box = p == 0 ? 3 : 6;
    for (int c = 0; c < box; ++c) out << ' ' << format_double(c < 3 ? lo[c] : hi[c - 3]);
    out << (mesh.has_regions() ? " 1 " + std::to_string(region) : std::string(" 0"));
    if (p > 0) out << " 0";
    out << '\n';
  }
  out << "$EndEntities\n";
  const std::size_t nv = mesh.vertex_count();
  out << "$Nodes\n1 " << nv << " 1 " << nv << '\n' << p << " 1 0 " << nv << '\n';
  for (std::size_t v = 0; v < nv; ++v) out << v + 1 << '\n';
  for (std::size_t v = 0; v < nv; ++v) {
    write_coordinates(out, mesh, v);
    out << '\n';
  }
  out << "$EndNodes\n";
  out << "$Elements\n" << runs.size() << ' ' << n << " 1 " << n << '\n';
  const auto k = static_cast<std::size_t>(mesh.vertices_per_cell());
  for (const auto& [begin, end] : runs) {
    out << p << ' ' << entity_of.at(region_of(begin)) << ' ' << kGmshType[p] << ' ' << end - begin << '\n';
    for (std::size_t c = begin; c < end; ++c) {
      out << c + 1;
      for (std::size_t i = 0; i < k; ++i) out << ' ' << mesh.cells[c * k + i] + 1;
      out << '\n';
    }
  }
  out << "$EndElements\n";
  write_text_file(path, out.str());
}

}  // namespace amesh::io
