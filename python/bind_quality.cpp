// Evaluation: the quality measures, per-cell quality and its summary, the classification of the
// cells, their angles and the angle histogram.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/classify.h"
#include "core/evaluation.h"
#include "core/geometry.h"
#include "core/measures.h"
#include "core/quality.h"
#include "core/report_tree.h"
#include "python/bindings.h"

namespace amesh::python {

namespace {

py::dict histogram_dict(const Histogram& h) { return py::dict(to_python(report::histogram_node(h))); }

py::dict summary_dict(const QualitySummary& s) { return py::dict(to_python(report::summary_node(s))); }

py::dict class_counts_dict(const std::vector<ClassCount>& counts) {
  py::dict d;
  for (const ClassCount& c : counts) d[py::str(std::string(class_name(c.cell_class)))] = c.count;
  return d;
}

py::dict classification_dict(Classification&& c) {
  py::dict d;
  d["counts"] = class_counts_dict(class_counts(c));
  d["degenerate_count"] = degenerate_count(c);
  std::vector<std::uint8_t> codes(c.classes.size());
  for (std::size_t i = 0; i < codes.size(); ++i) codes[i] = static_cast<std::uint8_t>(c.classes[i]);
  d["classes"] = to_numpy(std::move(codes));
  d["degrees"] = to_numpy(std::move(c.degrees));
  d["degenerate"] = to_numpy(std::move(c.degenerate));
  return d;
}

// The measures, the class names, per-cell quality and its summary.
void bind_measures(py::module_& m) {
  m.def("measures", [] {
    std::vector<std::string> out;
    for (QualityMeasure q : all_quality_measures()) out.emplace_back(measure_name(q));
    return out;
  });
  m.def(
      "class_names",
      [] {
        std::vector<std::string> out;
        for (int c = 0; c <= static_cast<int>(CellClass::Sliver); ++c)
          out.emplace_back(class_name(static_cast<CellClass>(c)));
        return out;
      },
      "Names of the class codes evaluate() and classify() return, by code.");
  m.def(
      "quality",
      [](const Mesh& mesh, const std::string& measure) {
        const QualityMeasure q = parse_measure(measure);
        std::vector<double> values;
        {
          py::gil_scoped_release release;
          values = cell_quality(mesh, q);
        }
        return to_numpy(std::move(values));
      },
      py::arg("mesh"), py::arg("measure") = "shape", "Per-cell quality (measures() lists the names).");
  m.def(
      "quality_summary",
      [](const Mesh& mesh, const std::string& measure) {
        const QualityMeasure q = parse_measure(measure);
        QualitySummary s;
        {
          py::gil_scoped_release release;
          HistogramOptions options;
          options.cell_dimension = mesh.cell_dimension;  // (the CLI's and the studio's ranges)
          s = quality_summary(cell_quality(mesh, q), q, options);
        }
        return summary_dict(s);
      },
      py::arg("mesh"), py::arg("measure") = "shape");
}

// Evaluation and classification of the cells, angles, the angle histogram.
void bind_evaluation(py::module_& m) {
  m.def(
      "evaluate",
      [](const Mesh& mesh) {
        CellEvaluation e;
        {
          py::gil_scoped_release release;
          e = evaluate_cells(mesh);
        }
        py::dict d = classification_dict(std::move(e.classification));
        d["shape"] = to_numpy(std::move(e.shape));
        d["min_angle"] = to_numpy(std::move(e.min_angle));
        d["max_angle"] = to_numpy(std::move(e.max_angle));
        return d;
      },
      py::arg("mesh"),
      "Shape quality, min and max (dihedral) angle in degrees, class code, degree (percent) and "
      "degenerate flag of every cell, with the counts per class.");
  m.def(
      "classify",
      [](const Mesh& mesh) {
        Classification c;
        {
          py::gil_scoped_release release;
          c = classify_cells(mesh);
        }
        return classification_dict(std::move(c));
      },
      py::arg("mesh"));
  m.def(
      "cell_angles",
      [](const Mesh& mesh, std::int64_t cell) {
        // (A signed index: -1 is out of range with the reason, not pybind11's "incompatible arguments".)
        if (cell < 0 || static_cast<std::size_t>(cell) >= mesh.cell_count())
          throw InvalidArgumentError("cell " + std::to_string(cell) + " is out of range (the mesh has " +
                                     std::to_string(mesh.cell_count()) + " cells)");
        return cell_angles(mesh, static_cast<std::size_t>(cell));
      },
      py::arg("mesh"), py::arg("cell"), "The angles (triangles) or dihedral angles (tetrahedra) of one cell, degrees.");
  m.def(
      "angle_histogram",
      [](const Mesh& mesh, double bin_width) { return histogram_dict(angle_histogram(mesh, bin_width)); },
      py::arg("mesh"), py::arg("bin_width") = 5.0);
  m.def(
      "total_measure", [](const Mesh& mesh) { return total_measure(mesh); }, py::arg("mesh"));
}

}  // namespace

void bind_quality(py::module_& m) {
  bind_measures(m);
  bind_evaluation(m);
}

}  // namespace amesh::python
