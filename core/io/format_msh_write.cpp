// Gmsh .msh writing, versions 2.2 and 4.1, ASCII and binary (native byte order, 8-byte size_t):
// points, lines, triangles or tetrahedra with their regions as physical tags.
#include <cstring>
#include <map>
#include <string>
#include <string_view>

#include "core/io/formats.h"

namespace amesh::io {
namespace {

// The byte string of a value in native order (Gmsh reads either order by the mark).
template <class T>
void put(std::string& out, T value) {
  char bytes[sizeof(T)];
  std::memcpy(bytes, &value, sizeof(T));
  out.append(bytes, sizeof(T));
}

// Writes ASCII text or binary values in Gmsh's types.
class MshOut {
 public:
  explicit MshOut(bool binary) : binary_(binary) {}
  void text(std::string_view s) { out_.append(s); }
  void i32(std::int64_t v) { binary_ ? put(out_, static_cast<std::int32_t>(v)) : word(std::to_string(v)); }
  void size(std::uint64_t v) { binary_ ? put(out_, v) : word(std::to_string(v)); }
  void real(double v) { binary_ ? put(out_, v) : word(format_double(v)); }
  // The end of a record: a newline in text, nothing in binary.
  void end_record() {
    if (!binary_) out_ += '\n';
    first_ = true;
  }
  // The end of the binary data of a section (a newline before its $End line).
  void end_data() {
    if (binary_) out_ += '\n';
    first_ = true;
  }
  bool binary() const { return binary_; }
  const std::string& str() const { return out_; }

 private:
  void word(const std::string& s) {
    if (!first_) out_ += ' ';
    out_ += s;
    first_ = false;
  }
  bool binary_;
  bool first_ = true;
  std::string out_;
};

constexpr int kGmshType[] = {15, 1, 2, 4};

void write_header(MshOut& out, const char* version) {
  out.text("$MeshFormat\n");
  out.text(version);
  out.text(out.binary() ? " 1 8\n" : " 0 8\n");
  if (out.binary()) {
    out.i32(1);
    out.end_data();
  }
  out.text("$EndMeshFormat\n");
}

void write_point(MshOut& out, const Mesh& mesh, std::size_t v) {
  const auto d = static_cast<std::size_t>(mesh.dimension);
  out.real(mesh.points[v * d]);
  out.real(mesh.points[v * d + 1]);
  out.real(d == 3 ? mesh.points[v * d + 2] : 0.0);
}

void emit_msh22(const Mesh& mesh, MshOut& out) {
  write_header(out, "2.2");
  out.text("$Nodes\n" + std::to_string(mesh.vertex_count()) + "\n");
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    out.i32(static_cast<std::int64_t>(v + 1));
    write_point(out, mesh, v);
    out.end_record();
  }
  out.end_data();
  out.text("$EndNodes\n$Elements\n" + std::to_string(mesh.cell_count()) + "\n");
  const auto k = static_cast<std::size_t>(mesh.vertices_per_cell());
  const int type = kGmshType[mesh.cell_dimension];
  const int ntags = mesh.has_regions() ? 2 : 0;
  if (out.binary() && mesh.cell_count() > 0) {
    // One group: every cell has the same type and number of tags.
    out.i32(type);
    out.i32(static_cast<std::int64_t>(mesh.cell_count()));
    out.i32(ntags);
  }
  for (std::size_t c = 0; c < mesh.cell_count(); ++c) {
    out.i32(static_cast<std::int64_t>(c + 1));
    if (!out.binary()) {
      out.i32(type);
      out.i32(ntags);
    }
    if (ntags > 0) {
      out.i32(mesh.regions[c]);  // physical
      out.i32(mesh.regions[c]);  // elementary entity
    }
    for (std::size_t i = 0; i < k; ++i) out.i32(mesh.cells[c * k + i] + 1);
    out.end_record();
  }
  out.end_data();
  out.text("$EndElements\n");
}

void emit_msh41(const Mesh& mesh, MshOut& out) {
  write_header(out, "4.1");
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
  out.text("$Entities\n");
  for (int dim = 0; dim < 4; ++dim) out.size(dim == p ? entity_of.size() : 0);
  out.end_record();
  for (const auto& [region, entity] : entity_of) {
    out.i32(entity);
    const int box = p == 0 ? 3 : 6;
    for (int c = 0; c < box; ++c) out.real(c < 3 ? lo[c] : hi[c - 3]);
    if (mesh.has_regions()) {
      out.size(1);
      out.i32(region);
    } else {
      out.size(0);
    }
    if (p > 0) out.size(0);  // no bounding entities
    out.end_record();
  }
  out.end_data();
  out.text("$EndEntities\n$Nodes\n");
  const std::size_t nv = mesh.vertex_count();
  for (std::uint64_t v : {std::uint64_t{1}, std::uint64_t{nv}, std::uint64_t{1}, std::uint64_t{nv}}) out.size(v);
  out.end_record();
  out.i32(p);
  out.i32(1);
  out.i32(0);
  out.size(nv);
  out.end_record();
  for (std::size_t v = 0; v < nv; ++v) {
    out.size(v + 1);
    out.end_record();
  }
  for (std::size_t v = 0; v < nv; ++v) {
    write_point(out, mesh, v);
    out.end_record();
  }
  out.end_data();
  out.text("$EndNodes\n$Elements\n");
  for (std::uint64_t v : {std::uint64_t{runs.size()}, std::uint64_t{n}, std::uint64_t{1}, std::uint64_t{n}})
    out.size(v);
  out.end_record();
  const auto k = static_cast<std::size_t>(mesh.vertices_per_cell());
  for (const auto& [begin, end] : runs) {
    out.i32(p);
    out.i32(entity_of.at(region_of(begin)));
    out.i32(kGmshType[p]);
    out.size(end - begin);
    out.end_record();
    for (std::size_t c = begin; c < end; ++c) {
      out.size(c + 1);
      for (std::size_t i = 0; i < k; ++i) out.size(static_cast<std::uint64_t>(mesh.cells[c * k + i]) + 1);
      out.end_record();
    }
  }
  out.end_data();
  out.text("$EndElements\n");
}

}  // namespace

void write_msh22(const Mesh& mesh, const std::string& path, bool binary) {
  MshOut out(binary);
  emit_msh22(mesh, out);
  write_binary_file(path, out.str());
}

void write_msh41(const Mesh& mesh, const std::string& path, bool binary) {
  MshOut out(binary);
  emit_msh41(mesh, out);
  write_binary_file(path, out.str());
}

}  // namespace amesh::io
