#include "cli/commands.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

#include "cli/args.h"
#include "cli/json.h"
#include "cli/collide_command.h"
#include "cli/compare_command.h"
#include "cli/image_commands.h"
#include "core/image/image.h"
#include "core/io/image_io.h"
#include "cli/mesh_commands.h"
#include "cli/progress_line.h"
#include "cli/refine_command.h"
#include "cli/volume_commands.h"
#include "cli/report.h"
#include "core/classify.h"
#include "core/errors.h"
#include "core/evaluation.h"
#include "core/geometry.h"
#include "core/hull.h"
#include "core/io/mesh_io.h"
#include "core/io/poly_io.h"
#include "core/quality.h"
#include "core/sample_meshes.h"
#include "core/topology.h"

namespace amesh::cli {
namespace {

QualityMeasure measure_option(const Args& args) {
  const auto v = args.value("--measure");
  if (!v) return QualityMeasure::Shape;
  try {
    return parse_measure(*v);
  } catch (const InvalidArgumentError& e) {
    throw UsageError(e);
  }
}

// ---------------------------------------------------------------- info

void print_plc_info(std::ostream& out, const std::string& path, const Plc& plc, bool json) {
  if (json) {
    Json j;
    j.begin_object().key("file").value(path).key("kind").value(plc.dimension == 2 ? "pslg" : "plc");
    j.key("points").value(static_cast<unsigned long long>(plc.point_count()));
    j.key("segments").value(static_cast<unsigned long long>(plc.segments.size() / 2));
    j.key("facets").value(static_cast<unsigned long long>(plc.facets.size()));
    j.key("holes").value(static_cast<unsigned long long>(plc.holes.size() / static_cast<std::size_t>(plc.dimension)));
    j.key("regions").value(static_cast<unsigned long long>(plc.regions.size())).end_object();
    out << j.str() << '\n';
    return;
  }
  out << path << ": " << (plc.dimension == 2 ? "2D PSLG" : "3D PLC") << '\n';
  out << "  points    " << plc.point_count() << '\n';
  if (plc.dimension == 2)
    out << "  segments  " << plc.segments.size() / 2 << '\n';
  else
    out << "  facets    " << plc.facets.size() << '\n';
  out << "  holes     " << plc.holes.size() / static_cast<std::size_t>(plc.dimension) << '\n';
  out << "  regions   " << plc.regions.size() << '\n';
  for (const PlcRegion& r : plc.regions) {
    out << "    attribute " << r.attribute << " at (" << r.point[0] << ", " << r.point[1];
    if (plc.dimension == 3) out << ", " << r.point[2];
    out << ")" << (r.max_size > 0 ? ", max size " + fixed(r.max_size, 6) : std::string()) << '\n';
  }
}

// What `amesh info` says of a mesh besides its counts.
struct MeshFacts {
  std::size_t d = 0;
  std::array<double, 3> lo{0, 0, 0}, hi{0, 0, 0};  // bounds
  std::map<Index, std::size_t> regions;            // cells per region
  bool measurable = false;                         // cells of dimension 2 or 3
  double measure = 0.0;
  std::size_t inverted = 0;
  bool flipped = false;
};

MeshFacts facts_of(const Mesh& m) {
  MeshFacts f;
  f.d = static_cast<std::size_t>(m.dimension);
  for (std::size_t v = 0; v < m.vertex_count(); ++v)
    for (std::size_t x = 0; x < f.d; ++x) {
      const double c = m.points[v * f.d + x];
      f.lo[x] = v == 0 ? c : std::min(f.lo[x], c);
      f.hi[x] = v == 0 ? c : std::max(f.hi[x], c);
    }
  for (Index r : m.regions) ++f.regions[r];
  f.measurable = m.cell_dimension >= 2;
  f.measure = f.measurable ? total_measure(m) : 0.0;
  if (f.measurable && m.cell_dimension == m.dimension) {
    // Inverted: oriented against the others; a mesh of negative cells only is its mirror.
    const OrientationCount o = count_orientations(m);
    f.flipped = o.consistently_flipped();
    f.inverted = o.mixed() ? std::min(o.negative, o.positive) : 0;
    if (f.flipped) f.measure = -f.measure;
  }
  return f;
}

void print_mesh_info_json(std::ostream& out, const std::string& path, const std::string& format, const Mesh& m,
                          const MeshFacts& f) {
  Json j;
  j.begin_object().key("file").value(path);
  j.key("format").value(format);
  j.key("dimension").value(m.dimension).key("cell_dimension").value(m.cell_dimension);
  j.key("cell_kind").value(std::string(cell_kind_name(m.cell_dimension)));
  j.key("vertices").value(static_cast<unsigned long long>(m.vertex_count()));
  j.key("cells").value(static_cast<unsigned long long>(m.cell_count()));
  j.key("bounds").begin_array();
  for (std::size_t x = 0; x < f.d; ++x) j.begin_array().value(f.lo[x]).value(f.hi[x]).end_array();
  j.end_array();
  if (f.measurable)
    j.key("total_measure").value(f.measure).key("inverted_cells").value(static_cast<unsigned long long>(f.inverted));
  if (f.measurable && m.cell_dimension == m.dimension) j.key("consistently_flipped").value(f.flipped);
  j.key("regions").begin_object();
  for (const auto& [r, n] : f.regions) j.key(std::to_string(r)).value(static_cast<unsigned long long>(n));
  j.end_object();
  j.key("vertex_attributes").begin_array();
  for (const auto& a : m.vertex_attributes) j.value(a.name);
  j.end_array().key("cell_attributes").begin_array();
  for (const auto& a : m.cell_attributes) j.value(a.name);
  j.end_array().end_object();
  out << j.str() << '\n';
}

void print_mesh_info_text(std::ostream& out, const std::string& path, const std::string& format, const Mesh& m,
                          const MeshFacts& f) {
  out << mesh_headline(path, m) << '\n';
  out << "  format    " << format << '\n';
  out << "  bounds   ";
  for (std::size_t x = 0; x < f.d; ++x) out << " [" << f.lo[x] << ", " << f.hi[x] << "]";
  out << '\n';
  if (f.measurable) {
    out << "  " << (m.cell_dimension == 3 ? "volume" : "area") << "    " << f.measure << '\n';
    if (m.cell_dimension == m.dimension)
      out << "  inverted  " << f.inverted << " cells"
          << (f.flipped ? " (every cell is negatively oriented: consistently flipped, measured as its mirror)" : "")
          << '\n';
  }
  if (f.regions.empty()) {
    out << "  regions   none\n";
  } else {
    out << "  regions   " << f.regions.size() << ":";
    int shown = 0;
    for (const auto& [r, n] : f.regions) {
      if (shown++ == 12) {
        out << " ...";
        break;
      }
      out << ' ' << r << " (" << n << ")";
    }
    out << '\n';
  }
  // (At most 24 names: a PLY header may declare 100,000 properties.)
  auto list = [&out](const char* label, const std::vector<Attribute>& attributes) {
    constexpr std::size_t kShown = 24;
    out << "  " << label;
    if (attributes.empty()) out << " none";
    for (std::size_t i = 0; i < std::min(attributes.size(), kShown); ++i) {
      const Attribute& a = attributes[i];
      out << ' ' << a.name << (a.components > 1 ? "[" + std::to_string(a.components) + "]" : "");
    }
    if (attributes.size() > kShown) out << " ... (" << attributes.size() << " in all)";
    out << '\n';
  };
  list("vertex attributes:", m.vertex_attributes);
  list("cell attributes:  ", m.cell_attributes);
}

int run_info(const std::vector<std::string>& argv, std::ostream& out) {
  const Args args(argv, {"--json"}, {"--format", "--spacing", "--frame"});
  args.require_positional(1, "FILE");
  const std::string& path = args.positional()[0];
  const auto format = format_option(args, "--format");
  if (!format && io::is_volume_path(path))
    return print_volume_info(out, path, volume_options(args), args.flag("--json"));
  if ((format ? *format : io::format_for_path(path)) == io::MeshFormat::Poly) {
    print_plc_info(out, path, io::read_poly(path), args.flag("--json"));
    return 0;
  }
  const Mesh m = io::read_mesh(path, format, progress_line());
  const MeshFacts facts = facts_of(m);
  const io::FormatInfo& info = io::format_info(format ? *format : io::detect_format(path));
  if (args.flag("--json"))
    print_mesh_info_json(out, path, std::string(info.name), m, facts);
  else
    print_mesh_info_text(out, path, std::string(info.description), m, facts);
  return 0;
}

// ---------------------------------------------------------------- quality

int run_quality(const std::vector<std::string>& argv, std::ostream& out) {
  const Args args(argv, {"--json"}, {"--measure", "--bins", "--cells", "--format", "--angle-bin"});
  args.require_positional(1, "FILE");
  const std::string& path = args.positional()[0];
  const QualityMeasure measure = measure_option(args);
  HistogramOptions options;
  options.bins = args.integer("--bins", 10, 1, 10000);
  const double angle_bin = args.real("--angle-bin", 5.0, 0.01, 180.0);
  refuse_overwrites({{"FILE", path}}, given_files(args, {"--cells"}));
  const Mesh m = io::read_mesh(path, format_option(args, "--format"), progress_line());
  if (m.cell_dimension < 2)
    throw InvalidMeshError(path + ": quality needs triangles or tetrahedra, the file holds " + plural_cells(m));
  const CellEvaluation e = evaluate_cells(m, progress_line());
  const std::vector<double> values = measure == QualityMeasure::Shape ? e.shape : cell_quality(m, measure);
  options.cell_dimension = m.cell_dimension;
  const QualitySummary s = quality_summary(values, measure, options);
  const Histogram angles = angle_histogram(m, angle_bin);

  if (const auto csv = args.value("--cells")) {
    std::ostringstream f;
    // One column per quantity: the measure's own column only when it is not shape.
    const bool extra = measure != QualityMeasure::Shape;
    f << "cell,region,";
    if (extra) f << measure_name(measure) << ',';
    f << "shape,min_angle,max_angle,class,degree,degenerate\n";
    f << std::setprecision(17);
    for (std::size_t c = 0; c < m.cell_count(); ++c) {
      f << c << ',' << (m.has_regions() ? std::to_string(m.regions[c]) : std::string()) << ',';
      if (extra) f << values[c] << ',';
      f << e.shape[c] << ',' << e.min_angle[c] << ',' << e.max_angle[c] << ','
        << class_name(e.classification.classes[c]) << ',' << e.classification.degrees[c] << ','
        << int{e.classification.degenerate[c]} << '\n';
    }
    io::write_file(*csv, f.str());
  }

  if (args.flag("--json")) {
    Json j;
    j.begin_object().key("file").value(path);
    j.key("cell_kind").value(std::string(cell_kind_name(m.cell_dimension)));
    j.key("cells").value(static_cast<unsigned long long>(m.cell_count()));
    j.key("vertices").value(static_cast<unsigned long long>(m.vertex_count()));
    j.key("measure").value(std::string(measure_name(measure)));
    j.key("description").value(measure_description(measure, m.cell_dimension));
    j.key("count").value(static_cast<unsigned long long>(s.count));
    j.key("min").value(s.min).key("min_cell").value(static_cast<unsigned long long>(s.min_cell));
    j.key("max").value(s.max).key("max_cell").value(static_cast<unsigned long long>(s.max_cell));
    j.key("mean").value(s.mean);
    j.key("worst").value(s.worst).key("worst_cell").value(static_cast<unsigned long long>(s.worst_cell));
    j.key("non_finite").value(static_cast<unsigned long long>(s.non_finite));
    j.key("histogram");
    histogram_json(j, s.histogram);
    j.key(m.cell_dimension == 3 ? "dihedral_angles" : "angles");
    histogram_json(j, angles);
    classes_json(j, e.classification);
    j.end_object();
    out << j.str() << '\n';
    return 0;
  }
  out << mesh_headline(path, m) << '\n' << orientation_note(m);
  out << "measure: " << measure_name(measure) << " = " << measure_description(measure, m.cell_dimension) << "\n\n";
  out << "  count  " << s.count << '\n';
  out << "  min    " << fixed(s.min, 6) << "   (cell " << s.min_cell << ")\n";
  out << "  max    " << fixed(s.max, 6) << "   (cell " << s.max_cell << ")\n";
  out << "  mean   " << fixed(s.mean, 6) << '\n';
  if (s.non_finite) out << "  non-finite values (degenerate cells): " << s.non_finite << '\n';
  describe_cell(out, m, s.worst_cell, e);
  out << "\ndistribution of " << measure_name(measure) << " (" << s.histogram.counts.size() << " bins)\n";
  print_histogram(out, s.histogram, measure_info(measure).range == NaturalRange::Unit ? 2 : 1);
  out << '\n'
      << (m.cell_dimension == 3 ? "dihedral angles" : "angles") << " (degrees, " << fixed(angle_bin, 1)
      << " per bin)\n";
  print_histogram(out, angles, 0);
  out << "\nclassification\n";
  print_classes(out, e.classification);
  return 0;
}

// ---------------------------------------------------------------- classify

int run_classify(const std::vector<std::string>& argv, std::ostream& out) {
  const Args args(argv, {"--json"}, {"--class", "--min-degree", "--format", "--list"});
  args.require_positional(1, "FILE");
  const std::string& path = args.positional()[0];
  std::vector<CellClass> wanted;
  for (const std::string& name : args.values("--class")) {
    try {
      wanted.push_back(parse_cell_class(name));
    } catch (const InvalidArgumentError& e) {
      throw UsageError(e);
    }
  }
  const double min_degree = args.real("--min-degree", 0.0, 0.0, 100.0);
  const int list = args.integer("--list", 20, 0, 1 << 30);
  const Mesh m = io::read_mesh(path, format_option(args, "--format"), progress_line());
  if (m.cell_dimension < 2) throw InvalidMeshError(path + ": classification needs triangles or tetrahedra");
  const Classification c = classify_cells(m);
  std::vector<Index> selected;
  if (!wanted.empty()) selected = filter_cells(c, wanted, min_degree);
  if (args.flag("--json")) {
    Json j;
    j.begin_object().key("file").value(path).key("cells").value(static_cast<unsigned long long>(m.cell_count()));
    classes_json(j, c);
    if (!wanted.empty()) {
      j.key("selected").begin_array();
      for (Index i : selected) j.value(i);
      j.end_array();
    }
    j.end_object();
    out << j.str() << '\n';
    return 0;
  }
  out << mesh_headline(path, m) << "\n\n";
  print_classes(out, c);
  if (!wanted.empty()) {
    out << "\nselected (";
    for (std::size_t i = 0; i < wanted.size(); ++i) out << (i ? ", " : "") << class_name(wanted[i]);
    out << " of " << fixed(min_degree, 1) << " % and above): " << selected.size() << " cells\n";
    for (std::size_t i = 0; i < selected.size() && i < static_cast<std::size_t>(list); ++i) {
      const auto id = static_cast<std::size_t>(selected[i]);
      out << "  cell " << id << "  " << class_name(c.classes[id]) << ' ' << fixed(c.degrees[id], 1) << " %\n";
    }
    if (selected.size() > static_cast<std::size_t>(list))
      out << "  ... (" << selected.size() - static_cast<std::size_t>(list) << " more; --list N shows more)\n";
  }
  return 0;
}

// ---------------------------------------------------------------- hull

int run_hull(const std::vector<std::string>& argv, std::ostream& out) {
  const Args args(argv, {"--interfaces", "--no-boundary", "--json"}, {"-o", "--output", "--format", "--to"});
  args.require_positional(1, "IN");
  const std::string& path = args.positional()[0];
  auto output = args.value("-o");
  if (!output) output = args.value("--output");
  if (!output) throw UsageError("missing -o OUT");
  HullOptions options;
  options.interfaces = args.flag("--interfaces");
  options.boundary = !args.flag("--no-boundary");
  if (!options.boundary && !options.interfaces) throw UsageError("--no-boundary without --interfaces selects nothing");
  refuse_overwrites({{"IN", path}}, {{"-o", *output}});
  const Mesh m = io::read_mesh(path, format_option(args, "--format"), progress_line());
  if (m.cell_dimension < 1) throw InvalidMeshError(path + ": a mesh of points has no hull");
  const Mesh h = hull(m, options);
  io::write_mesh(h, *output, format_option(args, "--to"));
  const HullReport r = hull_report(m, h, options);
  if (args.flag("--json")) {
    Json j;
    j.begin_object().key("input").value(path).key("output").value(*output);
    j.members(report::hull_node(r)).end_object();
    out << j.str() << '\n';
    return 0;
  }
  out << path << " -> " << *output << '\n' << orientation_note(m);
  out << "  faces       " << r.faces << " " << plural_cells(h);
  if (options.interfaces) out << " (" << r.interface_faces << " on region interfaces)";
  out << "\n  vertices    " << r.vertices << '\n';
  out << "  components  " << r.components << '\n';
  out << "  closed      " << (r.closed ? "yes" : "no") << ", manifold " << (r.manifold ? "yes" : "no") << '\n';
  out << "  Euler characteristic " << r.euler_characteristic;
  if (r.genus) out << ", genus " << *r.genus;
  out << '\n';
  out << "  " << (h.cell_dimension == 1 ? "length" : "area") << "        " << r.area << '\n';
  if (r.volume_check) {
    out << "  " << (m.cell_dimension == 3 ? "volume" : "area") << " of the cells " << r.mesh_measure
        << ", enclosed by the hull " << r.enclosed_measure << '\n';
  }
  return 0;
}

// ---------------------------------------------------------------- convert

int run_convert(const std::vector<std::string>& argv, std::ostream& out) {
  const Args args(argv, {}, {"--from", "--to"});
  args.require_positional(2, "IN and OUT");
  const std::string& in_path = args.positional()[0];
  const std::string& out_path = args.positional()[1];
  const auto to = format_option(args, "--to");
  refuse_overwrites({{"IN", in_path}}, {{"OUT", out_path}});
  const Mesh m = io::read_mesh(in_path, format_option(args, "--from"), progress_line());
  io::write_mesh(m, out_path, to);
  out << in_path << " -> " << out_path << " (" << io::format_info(to ? *to : io::format_for_path(out_path)).description
      << "): " << m.cell_count() << ' ' << plural_cells(m) << ", " << m.vertex_count() << " vertices\n";
  return 0;
}

// ---------------------------------------------------------------- generate

int run_generate(const std::vector<std::string>& argv, std::ostream& out) {
  const Args args(argv, {"--one-region"},
                  {"-o", "--output", "--n", "--jitter", "--bad-fraction", "--seed", "--to", "--width", "--height"});
  args.require_positional(1, "KIND (box, square, picture, house or prism)");
  auto output = args.value("-o");
  if (!output) output = args.value("--output");
  if (!output) throw UsageError("missing -o OUT");
  const std::string& kind = args.positional()[0];
  if (kind == "picture") {
    const image::Image picture =
        image::sample_picture(args.integer("--width", 320, 16, 8192), args.integer("--height", 240, 16, 8192));
    io::write_image(*output, picture);
    out << "generated picture: " << picture.width << " x " << picture.height << " pixels -> " << *output << '\n';
    return 0;
  }
  if (kind == "house" || kind == "prism") {
    const Plc plc = kind == "house" ? house_plc() : slanted_prism_plc();
    io::write_poly(plc, *output);
    out << "generated " << kind << ": a PLC of " << plc.facets.size() << " facets, " << plc.point_count()
        << " points -> " << *output << '\n';
    return 0;
  }
  // (At most the default cell budget of 50 M cells: box 6 n^3 tetrahedra, square 2 n^2 triangles.)
  const int n = args.integer("--n", 6, 1, kind == "box" ? 200 : 5000);
  const double jitter = args.real("--jitter", 0.15, 0.0, 0.3);
  const double bad = args.real("--bad-fraction", kind == "box" ? 0.02 : 0.05, 0.0, 1.0);
  const int seed = args.integer("--seed", 1, 0, 1 << 30);
  Mesh m;
  if (kind == "box") {
    BoxSampleParams p;
    p.nx = p.ny = p.nz = n;
    p.jitter = jitter;
    p.bad_fraction = bad;
    p.seed = static_cast<std::uint64_t>(seed);
    p.two_regions = !args.flag("--one-region");
    m = box_tetrahedra(p);
  } else if (kind == "square") {
    SquareSampleParams p;
    p.nx = p.ny = n;
    p.jitter = jitter;
    p.bad_fraction = bad;
    p.seed = static_cast<std::uint64_t>(seed);
    m = square_triangles(p);
  } else {
    throw UsageError("unknown sample kind '" + kind + "' (box, square, picture, house or prism)");
  }
  io::write_mesh(m, *output, format_option(args, "--to"));
  out << "generated " << kind << ": " << m.cell_count() << ' ' << plural_cells(m) << ", " << m.vertex_count()
      << " vertices -> " << *output << '\n';
  return 0;
}

// ---------------------------------------------------------------- formats

int run_formats(const std::vector<std::string>& argv, std::ostream& out) {
  const Args args(argv, {}, {});
  args.require_positional(0, "");
  out << "  " << std::left << std::setw(11) << "name" << std::setw(7) << "ext" << std::setw(36) << "format"
      << "holds\n";
  for (const io::FormatInfo& f : io::mesh_formats()) {
    out << "  " << std::left << std::setw(11) << f.name << std::setw(7) << f.extension << std::setw(36) << f.description
        << f.holds << '\n';
  }
  return 0;
}

}  // namespace

const std::vector<Command>& commands() {
  static const std::vector<Command> list{
      {"info", "counts, bounds, regions and attributes of a mesh (or a .poly PLC, or a 3D image)",
       "usage: amesh info FILE [--format F] [--json] [--spacing X[,Y,Z]] [--frame N]\n"
       "  Prints the cell kind, vertex and cell counts, bounding box, total area/volume,\n"
       "  inverted cells (against the others' orientation), regions and attributes. For a .poly file: its points, "
       "segments or\n"
       "  facets, holes and regions. For a 3D image (.inr, .inr.gz, .nii, .nii.gz, .mha, .mhd, .nrrd, .nhdr, or a\n"
       "  folder of 2D slices): dimensions, voxel type, spacing (--spacing sets it), origin, value range and, for\n"
       "  integer images, every label with its voxel count and volume; --frame N picks a frame of a 4D image.\n",
       run_info},
      {"quality", "quality distribution, worst cell, angle histogram and class counts",
       "usage: amesh quality FILE [--measure M] [--bins N] [--angle-bin DEG] [--json] [--cells out.csv]\n"
       "  --measure M     shape (default: area/l_rms^2, volume/l_rms^3), radius-ratio,\n"
       "                  min-angle (min-dihedral), max-angle (max-dihedral), radius-edge\n"
       "  --bins N        histogram bins (default 10)\n"
       "  --angle-bin D   width of the angle / dihedral-angle bins in degrees (default 5)\n"
       "  --cells F.csv   writes one row per cell: measure, shape, angles, class, degree\n"
       "  --json          machine-readable output\n",
       run_quality},
      {"classify", "class (round, dagger, blade; ... sliver) and degree of every cell",
       "usage: amesh classify FILE [--json] [--class C]... [--min-degree PCT] [--list N]\n"
       "  Counts the cells per class. With --class (repeatable) and --min-degree, selects the\n"
       "  cells of those classes with at least that degree, e.g. --class sliver --min-degree 90.\n"
       "  Classes: round, dagger, blade (triangles); round, wedge, slat, needle, spindle, spade,\n"
       "  cap, sliver (tetrahedra).\n",
       run_classify},
      {"hull", "boundary faces (and region interfaces), outward oriented",
       "usage: amesh hull IN -o OUT [--interfaces] [--no-boundary] [--to F] [--json]\n"
       "  Writes the faces that belong to exactly one cell; --interfaces adds the faces between\n"
       "  cells of different regions (cell attribute neighbour_region tells the other side).\n",
       run_hull},
      {"convert", "converts between mesh formats",
       "usage: amesh convert IN OUT [--from F] [--to F]\n"
       "  The formats follow from the extensions; --from/--to override them (amesh formats lists\n"
       "  the names, e.g. msh2, stl-ascii, ply-ascii).\n",
       run_convert},
      {"generate", "writes a generated sample mesh with deliberately bad cells, or a sample picture",
       "usage: amesh generate box|square -o OUT [--n N] [--jitter J] [--bad-fraction F] [--seed S] [--one-region]\n"
       "       amesh generate picture -o OUT.png [--width W] [--height H]\n"
       "  picture: shapes on a transparent background (a disc with a thick outline, a gradient square,\n"
       "  a triangle, a thin line), antialiased: a sample for image meshing.\n"
       "  box: N^3 cubes of 6 tetrahedra each in [0,1]^3, two regions; square: N^2 squares of 2\n"
       "  triangles. Interior vertices are jittered by J (fraction of a cell, default 0.15) and a\n"
       "  fraction F of them pushed hard, making slivers, caps, needles and daggers.\n"
       "       amesh generate house|prism -o OUT.poly\n"
       "  house: walls and a gabled roof; prism: a triangular prism with slanted sides. PLCs of flat\n"
       "  facets meeting at oblique angles, for amesh mesh and then amesh refine --boundary shape.\n",
       run_generate},
      {"mesh", "meshes a 2D PSLG or 3D PLC (.poly) with a mesher engine", kMeshHelp, run_mesh},
      {"remesh", "a new tetrahedral mesh from the hull of a mesh or a closed surface", kRemeshHelp, run_remesh},
      {"compare-engines", "meshes one input with every engine that takes it: one table of counts, angles, time, memory",
       kCompareEnginesHelp, run_compare_engines},
      {"refine", "improves the cells that miss a quality target; never worsens the worst cell", kRefineHelp,
       run_refine},
      {"image", "meshes an image: vertices where the colour changes, thinned, remeshed", kImageHelp, run_image},
      {"collide", "cells of A that collide with B moving along a path; the collision-free mesh", kCollideHelp,
       run_collide},
      {"render", "draws a mesh into a PNG (2D from above, 3D as its shaded boundary)", kRenderHelp, run_render},
      {"volume", "tetrahedral mesh of a 3D image (labels kept as regions), with volume and Dice per label", kVolumeHelp,
       run_volume},
      {"formats", "lists the mesh formats", "usage: amesh formats\n", run_formats},
  };
  return list;
}

}  // namespace amesh::cli
