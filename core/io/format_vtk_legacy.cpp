// Legacy VTK files (.vtk), own reader and writer so that malformed files get line-exact errors.
// Reads ASCII and BINARY (big endian) UNSTRUCTURED_GRID (classic CELLS and the 5.1
// OFFSETS/CONNECTIVITY layout) and POLYDATA (VERTICES/LINES/POLYGONS); point and cell data as
// SCALARS, VECTORS, NORMALS and FIELD arrays. The cell array "region" becomes the region ids.
// Writes ASCII UNSTRUCTURED_GRID version 4.2.
#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "core/errors.h"
#include "core/numbers.h"
#include "core/io/byte_reader.h"
#include "core/io/formats.h"

namespace amesh::io {
namespace {

enum class Scalar { Int8, UInt8, Int16, UInt16, Int32, UInt32, Int64, UInt64, Float32, Float64 };

bool parse_scalar(std::string_view name, Scalar& s) {
  const std::string n = lower(name);
  static const std::pair<const char*, Scalar> names[] = {
      {"char", Scalar::Int8},           {"unsigned_char", Scalar::UInt8},
      {"short", Scalar::Int16},         {"unsigned_short", Scalar::UInt16},
      {"int", Scalar::Int32},           {"unsigned_int", Scalar::UInt32},
      {"long", Scalar::Int64},          {"unsigned_long", Scalar::UInt64},
      {"vtktypeint64", Scalar::Int64},  {"vtktypeuint64", Scalar::UInt64},
      {"vtkidtype", Scalar::Int32},     {"float", Scalar::Float32},
      {"double", Scalar::Float64},      {"vtktypeint32", Scalar::Int32},
      {"vtktypeuint32", Scalar::UInt32}};
  for (const auto& [key, value] : names) {
    if (n == key) {
      s = value;
      return true;
    }
  }
  return false;
}

std::size_t scalar_size(Scalar s) {
  switch (s) {
    case Scalar::Int8:
    case Scalar::UInt8:
      return 1;
    case Scalar::Int16:
    case Scalar::UInt16:
      return 2;
    case Scalar::Int32:
    case Scalar::UInt32:
    case Scalar::Float32:
      return 4;
    case Scalar::Int64:
    case Scalar::UInt64:
    case Scalar::Float64:
      return 8;
  }
  return 1;
}

class Reader {
 public:
  explicit Reader(const std::string& path) : in_(path) {}

  Mesh read();

 private:
  Scalar type_token(const char* what) {
    Scalar s;
    const std::string_view t = in_.token(what);
    if (!parse_scalar(t, s)) in_.fail("unknown data type '" + std::string(t.substr(0, 30)) + "'");
    return s;
  }

  // Reads `count` numbers of type `s` (ASCII tokens or big-endian binary).
  std::vector<double> numbers(std::int64_t count, Scalar s, const char* what) {
    std::vector<double> out;
    if (binary_) {
      in_.skip_line();
      ByteReader bytes(in_.path(), in_.contents(), in_.position());
      bytes.check_count(static_cast<std::uint64_t>(count), scalar_size(s), what);
      out.resize(static_cast<std::size_t>(count));
      for (auto& v : out) {
        switch (s) {
          case Scalar::Int8:
            v = bytes.read<std::int8_t>(true, what);
            break;
          case Scalar::UInt8:
            v = bytes.read<std::uint8_t>(true, what);
            break;
          case Scalar::Int16:
            v = bytes.read<std::int16_t>(true, what);
            break;
          case Scalar::UInt16:
            v = bytes.read<std::uint16_t>(true, what);
            break;
          case Scalar::Int32:
            v = bytes.read<std::int32_t>(true, what);
            break;
          case Scalar::UInt32:
            v = bytes.read<std::uint32_t>(true, what);
            break;
          case Scalar::Int64:
            v = static_cast<double>(bytes.read<std::int64_t>(true, what));
            break;
          case Scalar::UInt64:
            v = static_cast<double>(bytes.read<std::uint64_t>(true, what));
            break;
          case Scalar::Float32:
            v = bytes.read<float>(true, what);
            break;
          case Scalar::Float64:
            v = bytes.read<double>(true, what);
            break;
        }
        if (!std::isfinite(v)) bytes.fail(std::string(what) + " is not finite");
      }
      in_.set_position(bytes.position(), in_.line());
    } else {
      in_.check_count(count, 2, what);
      out.reserve(static_cast<std::size_t>(count));
      for (std::int64_t i = 0; i < count; ++i) out.push_back(in_.real(what));
    }
    return out;
  }

  std::vector<std::int64_t> integers(std::int64_t count, Scalar s, const char* what) {
    // numbers() checks the claimed count against the bytes that follow before it allocates.
    const std::vector<double> values = numbers(count, s, what);
    std::vector<std::int64_t> out;
    out.reserve(values.size());
    for (double v : values) {
      if (v != std::floor(v)) in_.fail(std::string(what) + " must be integers");
      if (!(std::fabs(v) <= 9.0e15)) in_.fail(std::string(what) + ": " + number_text(v) + " is out of range");
      out.push_back(static_cast<std::int64_t>(v));
    }
    return out;
  }

  void read_points();
  void read_classic_cells(std::int64_t count, std::int64_t size, int fixed_type);
  void read_offsets_cells(std::int64_t offsets_count, std::int64_t connectivity_count, int fixed_type);
  void read_cell_types();
  void read_data(bool cells, std::int64_t count);
  void skip_metadata(std::int64_t components);
  void add_array(bool cells, std::string name, int components, std::vector<double> values);
  bool read_preamble();
  void skip_dataset_field();
  void read_cells_section(std::string_view keyword, bool polydata);
  void check_sizes(bool have_points, std::size_t point_data, std::size_t cell_data) const;
  Mesh build_mesh();

  TextReader in_;
  bool binary_ = false;
  std::vector<double> points_;
  std::vector<std::int64_t> offsets_;  // cell c uses connectivity_[offsets_[c] .. offsets_[c+1])
  std::vector<std::int64_t> connectivity_;
  std::vector<int> types_;  // VTK cell type per cell
  std::vector<Attribute> point_arrays_;
  std::vector<Attribute> cell_arrays_;
  std::int64_t last_components_ = 1;  // of the last array read (its METADATA names them)
};

void Reader::read_points() {
  const auto n = in_.integer("number of points", 0, INT32_MAX);
  const Scalar s = type_token("point data type");
  points_ = numbers(n * 3, s, "point coordinates");
  last_components_ = 3;
}

void Reader::read_classic_cells(std::int64_t count, std::int64_t size, int fixed_type) {
  last_components_ = 1;
  in_.check_count(count, binary_ ? 4 : 2, "cells");
  const std::vector<std::int64_t> data = integers(size, Scalar::Int32, "cell connectivity");
  std::size_t i = 0;
  for (std::int64_t c = 0; c < count; ++c) {
    if (i >= data.size())
      in_.fail("the cell list ends after " + std::to_string(c) + " of " + std::to_string(count) + " cells");
    const std::int64_t n = data[i++];
    if (n < 1 || static_cast<std::size_t>(n) > data.size() - i)
      in_.fail("cell " + std::to_string(c) + " has an invalid vertex count " + std::to_string(n));
    if (offsets_.empty()) offsets_.push_back(static_cast<std::int64_t>(connectivity_.size()));
    connectivity_.insert(connectivity_.end(), data.begin() + static_cast<std::ptrdiff_t>(i),
                         data.begin() + static_cast<std::ptrdiff_t>(i + static_cast<std::size_t>(n)));
    offsets_.push_back(static_cast<std::int64_t>(connectivity_.size()));
    i += static_cast<std::size_t>(n);
    if (fixed_type != 0) {
      int t = fixed_type;
      if (fixed_type == 5 && n != 3) t = n == 1 ? 1 : (n == 2 ? 3 : 7);  // POLYGONS: polygon of n
      if (fixed_type == 3 && n != 2) t = 4;                              // LINES: polyline
      types_.push_back(t);
    }
  }
  if (i != data.size()) in_.fail("the cell list holds more values than its cells use");
}

void Reader::read_offsets_cells(std::int64_t offsets_count, std::int64_t connectivity_count, int fixed_type) {
  last_components_ = 1;
  in_.expect("OFFSETS");
  const auto offsets = integers(offsets_count, type_token("offset type"), "cell offsets");
  in_.expect("CONNECTIVITY");
  const auto conn = integers(connectivity_count, type_token("connectivity type"), "cell connectivity");
  for (std::size_t i = 0; i < offsets.size(); ++i) {
    if (offsets[i] < 0 || offsets[i] > connectivity_count || (i > 0 && offsets[i] < offsets[i - 1])) {
      in_.fail("cell offset " + std::to_string(offsets[i]) + " is out of order or range");
    }
  }
  const std::int64_t base = static_cast<std::int64_t>(connectivity_.size());
  if (offsets_.empty()) offsets_.push_back(0);
  for (std::size_t i = 1; i < offsets.size(); ++i) {
    offsets_.push_back(base + offsets[i]);
    if (fixed_type != 0) {
      const std::int64_t n = offsets[i] - offsets[i - 1];
      types_.push_back(fixed_type == 5 && n != 3 ? 7 : (fixed_type == 3 && n != 2 ? 4 : fixed_type));
    }
  }
  connectivity_.insert(connectivity_.end(), conn.begin(), conn.end());
}

void Reader::read_cell_types() {
  const auto n = in_.integer("number of cell types", 0, INT32_MAX);
  const std::size_t cells = offsets_.empty() ? 0 : offsets_.size() - 1;
  if (static_cast<std::size_t>(n) != cells)
    in_.fail("CELL_TYPES lists " + std::to_string(n) + " types for " + std::to_string(cells) + " cells");
  for (std::int64_t t : integers(n, Scalar::Int32, "cell types")) types_.push_back(static_cast<int>(t));
}

void Reader::add_array(bool cells, std::string name, int components, std::vector<double> values) {
  last_components_ = components;
  (cells ? cell_arrays_ : point_arrays_).push_back({std::move(name), components, std::move(values)});
}

// A METADATA block (its keyword read) after an array of `components` components, as VTK 9 writes
// it: COMPONENT_NAMES (one line per component, empty for an unnamed one) and INFORMATION N (N
// keys of a NAME and a DATA line each), ended by an empty line.
void Reader::skip_metadata(std::int64_t components) {
  std::string_view line;
  in_.next_line(line);  // (the rest of the keyword's line)
  while (in_.next_line(line)) {
    const std::size_t first = line.find_first_not_of(" \t");
    if (first == std::string_view::npos) return;  // the end of the block
    const std::string_view word = line.substr(first, line.find_first_of(" \t", first) - first);
    if (iequals(word, "COMPONENT_NAMES")) {
      for (std::int64_t k = 0; k < components && in_.next_line(line); ++k) {
      }
    } else if (iequals(word, "INFORMATION")) {
      std::int64_t keys = -1;
      const std::string_view count = line.substr(first + word.size());
      const std::size_t digits = count.find_first_not_of(" \t");
      if (digits != std::string_view::npos) {
        keys = 0;
        for (std::size_t i = digits; i < count.size() && count[i] >= '0' && count[i] <= '9' && keys < 100000; ++i)
          keys = keys * 10 + (count[i] - '0');
      }
      if (keys < 0) in_.fail("INFORMATION needs the number of keys");
      for (std::int64_t k = 0; k < 2 * keys && in_.next_line(line); ++k) {  // NAME and DATA lines
      }
    } else {
      in_.fail("unexpected '" + std::string(word.substr(0, 30)) + "' in METADATA (COMPONENT_NAMES or INFORMATION)");
    }
  }
}

void Reader::read_data(bool cells, std::int64_t count) {
  while (!in_.at_end()) {
    const std::string_view keyword = in_.peek();
    if (iequals(keyword, "CELL_DATA") || iequals(keyword, "POINT_DATA")) return;
    in_.token("data keyword");
    if (iequals(keyword, "SCALARS")) {
      std::string name(in_.token("array name"));
      const Scalar s = type_token("array type");
      int components = 1;
      if (in_.more_on_line()) components = static_cast<int>(in_.integer("number of components", 1, 4));
      if (iequals(in_.peek(), "LOOKUP_TABLE")) {
        in_.token("LOOKUP_TABLE");
        in_.token("lookup table name");
      }
      add_array(cells, std::move(name), components, numbers(count * components, s, "array values"));
    } else if (iequals(keyword, "VECTORS") || iequals(keyword, "NORMALS")) {
      std::string name(in_.token("array name"));
      const Scalar s = type_token("array type");
      add_array(cells, std::move(name), 3, numbers(count * 3, s, "array values"));
    } else if (iequals(keyword, "FIELD")) {
      in_.token("field name");
      const auto arrays = in_.integer("number of arrays", 0, 10000);
      for (std::int64_t a = 0; a < arrays; ++a) {
        std::string name(in_.token("array name"));
        const auto components = in_.integer("number of components", 1, 1000);
        const auto tuples = in_.integer("number of tuples", 0, INT32_MAX);
        if (tuples != count)
          in_.fail("array '" + name + "' has " + std::to_string(tuples) + " tuples, expected " + std::to_string(count));
        const Scalar s = type_token("array type");
        add_array(cells, std::move(name), static_cast<int>(components),
                  numbers(tuples * components, s, "array values"));
        if (iequals(in_.peek(), "METADATA")) {
          in_.token("METADATA");
          skip_metadata(components);
        }
      }
    } else if (iequals(keyword, "METADATA")) {
      skip_metadata(last_components_);
    } else {
      in_.fail("unsupported data section '" + std::string(keyword.substr(0, 30)) +
               "' (SCALARS, VECTORS, NORMALS, FIELD)");
    }
  }
}

// The first lines up to the dataset type; returns whether it is POLYDATA.
bool Reader::read_preamble() {
  std::string_view line;
  in_.next_line(line);
  if (line.rfind("# vtk DataFile", 0) != 0)
    in_.fail("not a legacy VTK file (the first line must start with '# vtk DataFile')");
  in_.next_line(line);  // title
  const std::string_view encoding = in_.token("ASCII or BINARY");
  if (iequals(encoding, "BINARY"))
    binary_ = true;
  else if (!iequals(encoding, "ASCII"))
    in_.fail("expected ASCII or BINARY, found '" + std::string(encoding.substr(0, 30)) + "'");
  in_.expect("DATASET");
  const std::string_view dataset = in_.token("dataset type");
  const bool polydata = iequals(dataset, "POLYDATA");
  if (!polydata && !iequals(dataset, "UNSTRUCTURED_GRID")) {
    in_.fail("dataset " + std::string(dataset.substr(0, 30)) + " is not supported (UNSTRUCTURED_GRID or POLYDATA)");
  }
  return polydata;
}

// Dataset-level field data (e.g. TIME), after its keyword: its arrays are skipped.
void Reader::skip_dataset_field() {
  in_.token("field name");
  const auto arrays = in_.integer("number of arrays", 0, 10000);
  for (std::int64_t a = 0; a < arrays; ++a) {
    in_.token("array name");
    const auto components = in_.integer("number of components", 1, 1000);
    const auto tuples = in_.integer("number of tuples", 0, INT32_MAX);
    numbers(components * tuples, type_token("array type"), "field values");
  }
}

// CELLS (or POLYDATA's POLYGONS, LINES, VERTICES), after its keyword, in either layout.
void Reader::read_cells_section(std::string_view keyword, bool polydata) {
  const int fixed = polydata ? (iequals(keyword, "POLYGONS") ? 5 : (iequals(keyword, "LINES") ? 3 : 1)) : 0;
  const auto a = in_.integer("number of cells", 0, INT32_MAX);
  const auto b = in_.integer("size of the cell list", 0, INT32_MAX);
  // Looking ahead for the 5.1 layout's OFFSETS must not move past the end of this line: in a
  // BINARY file of the classic layout the cell list starts right after it.
  const std::size_t at = in_.position();
  const std::int64_t at_line = in_.line();
  if (iequals(in_.peek(), "OFFSETS")) {
    read_offsets_cells(a, b, fixed);
  } else {
    in_.set_position(at, at_line);
    read_classic_cells(a, b, fixed);
  }
}

void Reader::check_sizes(bool have_points, std::size_t point_data, std::size_t cell_data) const {
  if (!have_points) throw ParseError(in_.path(), 0, -1, "no POINTS section");
  const std::size_t cells = offsets_.empty() ? 0 : offsets_.size() - 1;
  if (types_.size() != cells)
    throw ParseError(in_.path(), 0, -1, "CELLS and CELL_TYPES disagree (or CELL_TYPES is missing)");
  const std::size_t nv = points_.size() / 3;
  if (point_data != 0 && point_data != nv)
    throw ParseError(in_.path(), 0, -1,
                     "POINT_DATA has " + std::to_string(point_data) + " tuples for " + std::to_string(nv) + " points");
  if (cell_data != 0 && cell_data != cells)
    throw ParseError(in_.path(), 0, -1,
                     "CELL_DATA has " + std::to_string(cell_data) + " tuples for " + std::to_string(cells) + " cells");
}

Mesh Reader::read() {
  const bool polydata = read_preamble();
  bool have_points = false;
  std::size_t point_data = 0;
  std::size_t cell_data = 0;
  while (!in_.at_end()) {
    const std::string_view keyword = in_.token("section keyword");
    if (iequals(keyword, "POINTS")) {
      read_points();
      have_points = true;
    } else if (iequals(keyword, "FIELD") && !have_points) {
      skip_dataset_field();
    } else if (iequals(keyword, "CELLS") || (polydata && (iequals(keyword, "POLYGONS") || iequals(keyword, "LINES") ||
                                                          iequals(keyword, "VERTICES")))) {
      read_cells_section(keyword, polydata);
    } else if (iequals(keyword, "METADATA")) {
      skip_metadata(last_components_);  // (information keys and component names VTK 9 writes after an array)
    } else if (iequals(keyword, "TRIANGLE_STRIPS")) {
      in_.fail("triangle strips are not supported");
    } else if (iequals(keyword, "CELL_TYPES")) {
      if (polydata) in_.fail("CELL_TYPES in POLYDATA");
      read_cell_types();
    } else if (iequals(keyword, "POINT_DATA") || iequals(keyword, "CELL_DATA")) {
      const bool data_cells = iequals(keyword, "CELL_DATA");
      const auto n = in_.integer("number of data tuples", 0, INT32_MAX);
      (data_cells ? cell_data : point_data) = static_cast<std::size_t>(n);
      read_data(data_cells, n);
    } else {
      in_.fail("unknown section '" + std::string(keyword.substr(0, 30)) + "'");
    }
  }
  check_sizes(have_points, point_data, cell_data);
  return build_mesh();
}

namespace {

// A VTK cell type's dimension and number of vertices; false for the types amesh does not read.
bool cell_shape(int type, int& dimension, std::size_t& vertices) {
  switch (type) {
    case 1:
      dimension = 0, vertices = 1;
      return true;
    case 3:
      dimension = 1, vertices = 2;
      return true;
    case 5:
      dimension = 2, vertices = 3;
      return true;
    case 10:
      dimension = 3, vertices = 4;
      return true;
    default:
      return false;
  }
}

}  // namespace

// The cells checked and sorted by dimension, the mesh of the highest, its cell arrays ("region" as
// the region ids) and point arrays.
Mesh Reader::build_mesh() {
  const std::size_t cells = types_.size();
  const std::size_t nv = points_.size() / 3;
  CellSoup soup;
  soup.points = std::move(points_);
  std::array<std::vector<std::size_t>, 4> kept;  // original cell ids per dimension
  for (std::size_t c = 0; c < cells; ++c) {
    int p = -1;
    std::size_t expected = 0;
    if (!cell_shape(types_[c], p, expected))
      throw ParseError(in_.path(), 0, -1,
                       "cell " + std::to_string(c) + " has VTK cell type " + std::to_string(types_[c]) +
                           ", which is not supported (vertex 1, line 3, triangle 5, tetrahedron 10)");
    const auto begin = static_cast<std::size_t>(offsets_[c]);
    const auto end = static_cast<std::size_t>(offsets_[c + 1]);
    if (end - begin != expected)
      throw ParseError(in_.path(), 0, -1,
                       "cell " + std::to_string(c) + " of type " + std::to_string(types_[c]) + " has " +
                           std::to_string(end - begin) + " vertices");
    for (std::size_t i = begin; i < end; ++i) {
      const std::int64_t v = connectivity_[i];
      if (v < 0 || static_cast<std::size_t>(v) >= nv)
        throw ParseError(in_.path(), 0, -1,
                         "cell " + std::to_string(c) + " refers to point " + std::to_string(v) + ", but there are " +
                             std::to_string(nv));
      if (p > 0) soup.cells[static_cast<std::size_t>(p)].push_back(static_cast<Index>(v));
    }
    kept[static_cast<std::size_t>(p)].push_back(c);
  }
  Mesh m = finish_soup(std::move(soup), in_.path(), true);
  const auto& ids = kept[static_cast<std::size_t>(m.cell_dimension)];
  std::vector<Attribute> cell_attributes;
  for (Attribute& a : cell_arrays_) {
    const auto nc = static_cast<std::size_t>(a.components);
    Attribute b{a.name, a.components, {}};
    b.values.reserve(ids.size() * nc);
    for (std::size_t c : ids)
      for (std::size_t k = 0; k < nc; ++k) b.values.push_back(a.values[c * nc + k]);
    if (b.name == "region" && b.components == 1) {
      // (fuzz_vtk: a region of 2e68 was converted to int, which is undefined.)
      for (std::size_t i = 0; i < b.values.size(); ++i) m.regions.push_back(region_id(b.values[i], in_.path(), ids[i]));
    } else {
      cell_attributes.push_back(std::move(b));
    }
  }
  m.set_cell_attributes(std::move(cell_attributes));
  m.set_vertex_attributes(std::move(point_arrays_));
  return m;
}

std::string safe_name(const std::string& name) {
  std::string s = name.empty() ? std::string("array") : name;
  for (char& c : s)
    if (c == ' ' || c == '\t' || c == '\n') c = '_';
  return s;
}

void write_arrays(std::ostringstream& out, const std::vector<Attribute>& arrays, std::size_t count) {
  if (arrays.empty()) return;
  out << "FIELD FieldData " << arrays.size() << '\n';
  for (const Attribute& a : arrays) {
    out << safe_name(a.name) << ' ' << a.components << ' ' << count << " double\n";
    for (std::size_t i = 0; i < a.values.size(); ++i)
      out << format_double(a.values[i]) << ((i + 1) % 9 == 0 ? '\n' : ' ');
    out << '\n';
  }
}

}  // namespace

Mesh read_vtk_legacy(const std::string& path) { return Reader(path).read(); }

void write_vtk_legacy(const Mesh& mesh, const std::string& path) {
  std::ostringstream out;
  out << "# vtk DataFile Version 4.2\nwritten by amesh\nASCII\nDATASET UNSTRUCTURED_GRID\n";
  const auto d = static_cast<std::size_t>(mesh.dimension);
  out << "POINTS " << mesh.vertex_count() << " double\n";
  for (std::size_t v = 0; v < mesh.vertex_count(); ++v) {
    out << format_double(mesh.points[v * d]) << ' ' << format_double(mesh.points[v * d + 1]) << ' '
        << (d == 3 ? format_double(mesh.points[v * d + 2]) : std::string("0")) << '\n';
  }
  const auto k = static_cast<std::size_t>(mesh.vertices_per_cell());
  const std::size_t n = mesh.cell_count();
  out << "CELLS " << n << ' ' << n * (k + 1) << '\n';
  for (std::size_t c = 0; c < n; ++c) {
    out << k;
    for (std::size_t i = 0; i < k; ++i) out << ' ' << mesh.cells[c * k + i];
    out << '\n';
  }
  static constexpr int types[] = {1, 3, 5, 10};
  out << "CELL_TYPES " << n << '\n';
  for (std::size_t c = 0; c < n; ++c) out << types[mesh.cell_dimension] << '\n';
  if (mesh.has_regions() || !mesh.cell_attributes.empty()) {
    out << "CELL_DATA " << n << '\n';
    if (mesh.has_regions()) {
      out << "SCALARS region int 1\nLOOKUP_TABLE default\n";
      for (std::size_t c = 0; c < n; ++c) out << mesh.regions[c] << '\n';
    }
    write_arrays(out, mesh.cell_attributes, n);
  }
  if (!mesh.vertex_attributes.empty()) {
    out << "POINT_DATA " << mesh.vertex_count() << '\n';
    write_arrays(out, mesh.vertex_attributes, mesh.vertex_count());
  }
  write_text_file(path, out.str());
}

}  // namespace amesh::io
