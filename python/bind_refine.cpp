// Refinement: improving the cells that miss a target, with the report and its history.
#include <cmath>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "core/classify.h"
#include "core/measures.h"
#include "core/refine/refine.h"
#include "core/refine/refine_report.h"
#include "python/bindings.h"

namespace amesh::python {

namespace {

refine::Target make_target(const std::string& measure, std::optional<double> below,
                           const std::vector<std::string>& classes, double min_degree) {
  refine::Target t;
  t.measure = parse_measure(measure);
  if (below) {
    if (!std::isfinite(*below)) throw InvalidArgumentError("refine: below must be a finite number");
    // (A negative threshold stands for the measure's default in core: as the CLI's --below, refused.)
    if (*below < 0) throw InvalidArgumentError("refine: below must not be negative");
    t.threshold = *below;
  }
  for (const std::string& c : classes) t.classes.push_back(parse_cell_class(c));
  if (!(min_degree >= 0.0 && min_degree <= 100.0))
    throw InvalidArgumentError("refine: the minimum class degree must lie in 0..100 %");
  t.min_degree = min_degree;
  return t;
}

}  // namespace

void bind_refine(py::module_& m) {
  m.def(
      "refine",
      [](const Mesh& input, const std::string& measure, std::optional<double> below,
         const std::vector<std::string>& classes, double min_degree, const std::string& boundary,
         const std::string& strategy, int max_iterations, double time_limit, double max_growth, bool insertion,
         const std::map<std::string, double>& also) {
        refine::RefineParams p;
        p.target = make_target(measure, below, classes, min_degree);
        for (const auto& [name, threshold] : also) p.target.also.push_back({parse_measure(name), threshold});
        p.boundary = refine::parse_boundary_policy(boundary);
        p.strategy = refine::parse_strategy(strategy);
        p.max_iterations = max_iterations;
        p.time_limit = time_limit;
        p.max_growth = max_growth;
        p.insertion = insertion;
        p.publish = false;
        refine::RefineResult r;
        {
          py::gil_scoped_release release;
          r = refine::refine(input, p);
        }
        const refine::MeshFigures before = refine::mesh_figures(input, p.target);
        const refine::MeshFigures after = refine::mesh_figures(r.mesh, p.target);
        py::dict d(to_python(refine::report_node(p, r, before, after)));
        return std::make_pair(share(std::move(r.mesh)), d);
      },
      py::arg("mesh"), py::arg("measure") = "shape", py::arg("below") = py::none(),
      py::arg("classes") = std::vector<std::string>{}, py::arg("min_degree") = 0.0, py::arg("boundary") = "keep",
      py::arg("strategy") = "auto", py::arg("max_iterations") = 50, py::arg("time_limit") = 0.0,
      py::arg("max_growth") = 3.0, py::arg("insertion") = true, py::arg("also") = std::map<std::string, double>{},
      "Improves the cells that miss the target without ever making the worst cell worse. also: further bounds every "
      "cell "
      "must meet, e.g. {\"max-dihedral\": 140, \"shape\": 0.3}. Returns (mesh, report with history).");
}

}  // namespace amesh::python
