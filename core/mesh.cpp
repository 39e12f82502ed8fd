#include "core/mesh.h"

#include <cmath>
#include <unordered_map>

#include "core/errors.h"

namespace amesh {
namespace {

const Attribute* find_attribute(const std::vector<Attribute>& list, std::string_view name) {
  for (const Attribute& a : list) {
    if (a.name == name) return &a;
  }
  return nullptr;
}

void set_attribute(std::vector<Attribute>& list, Attribute attribute) {
  for (Attribute& a : list) {
    if (a.name == attribute.name) {
      a = std::move(attribute);
      return;
    }
  }
  list.push_back(std::move(attribute));
}

void set_attributes(std::vector<Attribute>& list, std::vector<Attribute> more) {
  std::unordered_map<std::string, std::size_t> at;
  for (std::size_t i = 0; i < list.size(); ++i) at.emplace(list[i].name, i);
  for (Attribute& a : more) {
    const auto [it, added] = at.emplace(a.name, list.size());
    if (added)
      list.push_back(std::move(a));
    else
      list[it->second] = std::move(a);
  }
}

void validate_attributes(const std::vector<Attribute>& list, std::size_t items, const char* kind,
                         const std::string& what) {
  for (const Attribute& a : list) {
    if (a.components < 1 || a.values.size() != items * static_cast<std::size_t>(a.components)) {
      throw InvalidMeshError(what + ": " + kind + " attribute '" + a.name + "' has " + std::to_string(a.values.size()) +
                             " values, expected " + std::to_string(items) + " x " + std::to_string(a.components));
    }
  }
}

}  // namespace

const Attribute* Mesh::find_vertex_attribute(std::string_view name) const {
  return find_attribute(vertex_attributes, name);
}
const Attribute* Mesh::find_cell_attribute(std::string_view name) const {
  return find_attribute(cell_attributes, name);
}
void Mesh::set_cell_attribute(Attribute attribute) { set_attribute(cell_attributes, std::move(attribute)); }
void Mesh::set_vertex_attribute(Attribute attribute) { set_attribute(vertex_attributes, std::move(attribute)); }
void Mesh::set_cell_attributes(std::vector<Attribute> attributes) {
  set_attributes(cell_attributes, std::move(attributes));
}
void Mesh::set_vertex_attributes(std::vector<Attribute> attributes) {
  set_attributes(vertex_attributes, std::move(attributes));
}

void validate(const Mesh& mesh, const std::string& what) {
  if (mesh.dimension != 2 && mesh.dimension != 3) {
    throw InvalidMeshError(what + ": embedding dimension " + std::to_string(mesh.dimension) +
                           " is not supported (2 or 3)");
  }
  if (mesh.cell_dimension < 0 || mesh.cell_dimension > mesh.dimension) {
    throw InvalidMeshError(what + ": cell dimension " + std::to_string(mesh.cell_dimension) + " does not fit in R^" +
                           std::to_string(mesh.dimension));
  }
  if (mesh.points.size() % static_cast<std::size_t>(mesh.dimension) != 0) {
    throw InvalidMeshError(what + ": coordinate array is not a multiple of the dimension");
  }
  const std::size_t k = static_cast<std::size_t>(mesh.vertices_per_cell());
  if (mesh.cells.size() % k != 0) {
    throw InvalidMeshError(what + ": connectivity array is not a multiple of " + std::to_string(k));
  }
  for (std::size_t i = 0; i < mesh.points.size(); ++i) {
    if (!std::isfinite(mesh.points[i])) {
      throw InvalidMeshError(what + ": vertex " + std::to_string(i / static_cast<std::size_t>(mesh.dimension)) +
                             " has a non-finite coordinate");
    }
  }
  const auto n = static_cast<std::int64_t>(mesh.vertex_count());
  for (std::size_t i = 0; i < mesh.cells.size(); ++i) {
    if (mesh.cells[i] < 0 || mesh.cells[i] >= n) {
      throw InvalidMeshError(what + ": cell " + std::to_string(i / k) + " refers to vertex " +
                             std::to_string(mesh.cells[i]) + ", but there are " + std::to_string(n) + " vertices");
    }
  }
  // A space-filling cell (triangles in the plane, tetrahedra) that repeats a vertex is degenerate
  // in every sense and made the engines spin. (Surface meshes keep theirs: an STL facet with two
  // equal corners welds into one, which quality scores 0, as CAD exports often have.)
  for (std::size_t c = 0; mesh.cell_dimension == mesh.dimension && c < mesh.cells.size() / k; ++c) {
    const Index* v = mesh.cells.data() + c * k;
    for (std::size_t i = 0; i < k; ++i)
      for (std::size_t j = i + 1; j < k; ++j)
        if (v[i] == v[j])
          throw InvalidMeshError(what + ": cell " + std::to_string(c) + " uses vertex " + std::to_string(v[i]) +
                                 " twice (a degenerate cell)");
  }
  if (!mesh.regions.empty() && mesh.regions.size() != mesh.cell_count()) {
    throw InvalidMeshError(what + ": " + std::to_string(mesh.regions.size()) + " region ids for " +
                           std::to_string(mesh.cell_count()) + " cells");
  }
  validate_attributes(mesh.vertex_attributes, mesh.vertex_count(), "vertex", what);
  validate_attributes(mesh.cell_attributes, mesh.cell_count(), "cell", what);
}

std::string_view cell_kind_name(int cell_dimension) {
  switch (cell_dimension) {
    case 0:
      return "point";
    case 1:
      return "segment";
    case 2:
      return "triangle";
    case 3:
      return "tetrahedron";
    default:
      return "cell";
  }
}

std::string_view cell_kind_plural(int cell_dimension) {
  switch (cell_dimension) {
    case 0:
      return "points";
    case 1:
      return "segments";
    case 2:
      return "triangles";
    case 3:
      return "tetrahedra";
    default:
      return "cells";
  }
}

}  // namespace amesh
