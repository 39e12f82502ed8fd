#include "core/engines/worker_protocol.h"

#include <unistd.h>

#include <cerrno>

#include "core/engines/worker_process.h"

namespace amesh::engines {
namespace protocol {

void write_all(int fd, const char* data, std::size_t n) {
  while (n > 0) {
    const ssize_t w = ::write(fd, data, n);
    if (w < 0) {
      if (errno == EINTR) continue;
      return;
    }
    data += w;
    n -= static_cast<std::size_t>(w);
  }
}

std::string over_budget_message(const std::string& what, std::size_t memory_budget) {
  return what + ": the mesh passed its memory budget (" + std::to_string(memory_budget >> 20) +
         " MiB for the cell budget)";
}

void put_attributes(Writer& w, const std::vector<Attribute>& list) {
  w.u64(list.size());
  for (const Attribute& a : list) {
    w.str(a.name);
    w.u64(static_cast<std::uint64_t>(a.components));
    w.vec(a.values);
  }
}

void put_mesh(Writer& w, const Mesh& m) {
  w.u64(static_cast<std::uint64_t>(m.dimension));
  w.u64(static_cast<std::uint64_t>(m.cell_dimension));
  w.vec(m.points);
  w.vec(m.cells);
  w.vec(m.regions);
  put_attributes(w, m.cell_attributes);
  put_attributes(w, m.vertex_attributes);
}

Mesh get_mesh(Reader& r) {
  Mesh m;
  m.dimension = static_cast<int>(r.u64());
  m.cell_dimension = static_cast<int>(r.u64());
  m.points = r.vec<double>();
  m.cells = r.vec<Index>();
  m.regions = r.vec<Index>();
  for (auto* list : {&m.cell_attributes, &m.vertex_attributes}) {
    const std::uint64_t n = r.u64();
    if (n > 1000) throw EngineError("worker: malformed message");
    for (std::uint64_t i = 0; i < n; ++i) {
      Attribute a;
      a.name = r.str();
      a.components = static_cast<int>(r.u64());
      a.values = r.vec<double>();
      list->push_back(std::move(a));
    }
  }
  return m;
}

// The direction is not sent: engines mesh in the volume's axis frame (volume::place_in_world
// turns the result afterwards).
void put_volume(Writer& w, const volume::Volume& v) {
  for (const std::int64_t d : v.dims) w.u64(static_cast<std::uint64_t>(d));
  for (const double x : v.spacing) w.f64(x);
  for (const double x : v.origin) w.f64(x);
  w.u64(static_cast<std::uint64_t>(v.type));
  w.vec(v.bytes);
  w.str(v.source);
}

volume::Volume get_volume(Reader& r) {
  volume::Volume v;
  for (std::int64_t& d : v.dims) d = static_cast<std::int64_t>(r.u64());
  for (double& x : v.spacing) x = r.f64();
  for (double& x : v.origin) x = r.f64();
  const std::uint64_t type = r.u64();
  if (type > static_cast<std::uint64_t>(volume::VoxelType::F64)) throw EngineError("worker: malformed volume");
  v.type = static_cast<volume::VoxelType>(type);
  v.bytes = r.vec<std::uint8_t>();
  v.source = r.str();
  for (const std::int64_t d : v.dims)
    if (d < 1 || static_cast<std::uint64_t>(d) > volume::kMaxVoxels) throw EngineError("worker: malformed volume");
  if (!v.consistent()) throw EngineError("worker: malformed volume");
  return v;
}

void put_request(Writer& w, const MeshRequest& q) {
  const Plc& p = q.input;
  w.u64(static_cast<std::uint64_t>(p.dimension));
  w.vec(p.points);
  w.vec(p.point_markers);
  w.vec(p.segments);
  w.vec(p.segment_markers);
  w.u64(p.facets.size());
  for (const PlcFacet& f : p.facets) {
    w.u64(f.polygons.size());
    for (const auto& polygon : f.polygons) w.vec(polygon);
    w.vec(f.holes);
    w.u64(static_cast<std::uint64_t>(static_cast<std::int64_t>(f.marker)));
  }
  w.vec(p.holes);
  w.vec(p.regions);  // trivially copyable: a point, an attribute, a size bound
  w.u64(static_cast<std::uint64_t>(q.triangulation));
  w.f64(q.min_angle);
  w.f64(q.radius_edge);
  w.f64(q.min_dihedral);
  w.f64(q.max_size);
  w.u64(q.max_cells);
  w.u64(q.split_boundary ? 1 : 0);
  w.vec(q.extra_points);
  w.u64(q.engine_options.size());
  for (const auto& [name, value] : q.engine_options) {
    w.str(name);
    w.f64(value);
  }
}

MeshRequest get_request(Reader& r) {
  MeshRequest q;
  Plc& p = q.input;
  p.dimension = static_cast<int>(r.u64());
  p.points = r.vec<double>();
  p.point_markers = r.vec<int>();
  p.segments = r.vec<Index>();
  p.segment_markers = r.vec<int>();
  const std::uint64_t facets = r.u64();
  for (std::uint64_t i = 0; i < facets; ++i) {
    PlcFacet f;
    const std::uint64_t polygons = r.u64();
    for (std::uint64_t k = 0; k < polygons; ++k) f.polygons.push_back(r.vec<Index>());
    f.holes = r.vec<double>();
    f.marker = static_cast<int>(static_cast<std::int64_t>(r.u64()));
    p.facets.push_back(std::move(f));
  }
  p.holes = r.vec<double>();
  p.regions = r.vec<PlcRegion>();
  q.triangulation = static_cast<Triangulation>(r.u64());
  q.min_angle = r.f64();
  q.radius_edge = r.f64();
  q.min_dihedral = r.f64();
  q.max_size = r.f64();
  q.max_cells = r.u64();
  q.split_boundary = r.u64() != 0;
  q.extra_points = r.vec<double>();
  const std::uint64_t options = r.u64();
  for (std::uint64_t i = 0; i < options; ++i) {
    std::string name = r.str();
    q.engine_options[name] = r.f64();
  }
  return q;
}

void put_result(Writer& w, const MeshResult& result) {
  const MeshReport& t = result.report;
  w.str(t.engine);
  w.str(t.options);
  w.u64(t.input_points);
  w.u64(t.vertices);
  w.u64(t.cells);
  w.u64(t.steiner_points);
  w.f64(t.seconds);
  w.u64(t.worker_peak_bytes);
  w.u64(t.warnings.size());
  for (const std::string& warning : t.warnings) w.str(warning);
  put_mesh(w, result.mesh);
}

MeshResult get_result(Reader& r) {
  MeshResult result;
  MeshReport& t = result.report;
  t.engine = r.str();
  t.options = r.str();
  t.input_points = r.u64();
  t.vertices = r.u64();
  t.cells = r.u64();
  t.steiner_points = r.u64();
  t.seconds = r.f64();
  t.worker_peak_bytes = r.u64();
  const std::uint64_t warnings = r.u64();
  for (std::uint64_t i = 0; i < warnings; ++i) t.warnings.push_back(r.str());
  result.mesh = get_mesh(r);
  return result;
}

}  // namespace protocol

std::string pack_mesh(const Mesh& mesh) {
  std::string bytes;
  auto put = [&bytes](const void* p, std::size_t n) { bytes.append(static_cast<const char*>(p), n); };
  const std::int64_t header[4] = {mesh.dimension, mesh.cell_dimension, static_cast<std::int64_t>(mesh.vertex_count()),
                                  static_cast<std::int64_t>(mesh.cell_count())};
  put(header, sizeof header);
  const char has_regions = mesh.has_regions() ? 1 : 0;
  put(&has_regions, 1);
  put(mesh.points.data(), mesh.points.size() * sizeof(double));
  put(mesh.cells.data(), mesh.cells.size() * sizeof(Index));
  if (has_regions) put(mesh.regions.data(), mesh.regions.size() * sizeof(Index));
  return bytes;
}

Mesh unpack_mesh(const std::string& bytes, const std::string& what) {
  std::int64_t header[4];
  if (bytes.size() < sizeof header + 1) throw EngineError(what + ": truncated result from the worker process");
  std::memcpy(header, bytes.data(), sizeof header);
  const bool has_regions = bytes[sizeof header] != 0;
  Mesh m;
  m.dimension = static_cast<int>(header[0]);
  m.cell_dimension = static_cast<int>(header[1]);
  const auto nv = static_cast<std::size_t>(header[2]);
  const auto nc = static_cast<std::size_t>(header[3]);
  const auto k = static_cast<std::size_t>(m.cell_dimension + 1);
  const std::size_t expected = sizeof header + 1 + nv * static_cast<std::size_t>(m.dimension) * sizeof(double) +
                               nc * k * sizeof(Index) + (has_regions ? nc * sizeof(Index) : 0);
  if (m.dimension < 2 || m.dimension > 3 || k < 1 || k > 4 || bytes.size() != expected) {
    throw EngineError(what + ": malformed result from the worker process");
  }
  const char* cursor = bytes.data() + sizeof header + 1;
  m.points.resize(nv * static_cast<std::size_t>(m.dimension));
  std::memcpy(m.points.data(), cursor, m.points.size() * sizeof(double));
  cursor += m.points.size() * sizeof(double);
  m.cells.resize(nc * k);
  std::memcpy(m.cells.data(), cursor, m.cells.size() * sizeof(Index));
  cursor += m.cells.size() * sizeof(Index);
  if (has_regions) {
    m.regions.resize(nc);
    std::memcpy(m.regions.data(), cursor, nc * sizeof(Index));
  }
  validate(m, what + " result");
  return m;
}

std::string pack_reply(const std::vector<std::string>& lines, const Mesh& mesh) {
  std::string bytes = std::to_string(lines.size()) + '\n';
  for (const std::string& line : lines) bytes += line.substr(0, line.find('\n')) + '\n';
  return bytes + pack_mesh(mesh);
}

WorkerReply unpack_reply(const std::string& bytes, const std::string& what) {
  std::size_t at = 0;
  auto line = [&] {
    const std::size_t eol = bytes.find('\n', at);
    if (eol == std::string::npos) throw EngineError(what + ": truncated reply from the worker process");
    std::string text = bytes.substr(at, eol - at);
    at = eol + 1;
    return text;
  };
  const std::string count = line();
  char* end = nullptr;
  const unsigned long n = std::strtoul(count.c_str(), &end, 10);
  if (count.empty() || *end != '\0') throw EngineError(what + ": malformed reply from the worker process");
  WorkerReply reply;
  for (unsigned long i = 0; i < n; ++i) reply.lines.push_back(line());
  reply.mesh = unpack_mesh(bytes.substr(at), what);
  return reply;
}

}  // namespace amesh::engines
