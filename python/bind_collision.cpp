// Collision: the cells of A that collide with B along B's motion, and A without them.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/collision/collision.h"
#include "python/bindings.h"

namespace amesh::python {

namespace {

std::array<double, 3> triple(const std::vector<double>& v, const char* what) {
  if (v.size() != 3 && v.size() != 2) throw InvalidArgumentError(std::string(what) + ": 2 or 3 numbers");
  return {v[0], v[1], v.size() == 3 ? v[2] : 0.0};
}

}  // namespace

void bind_collision(py::module_& m) {
  m.def(
      "collide",
      [](const Mesh& a, const Mesh& b, const std::string& mode, bool contact, const std::vector<double>& move,
         double degrees, const std::vector<double>& axis, const std::vector<double>& pivot, int steps) {
        if (steps < 1) throw InvalidArgumentError("steps must be at least 1");
        collision::Options o;
        o.mode = collision::parse_mode(mode);
        o.contact = contact;
        collision::Path path;
        path.move = triple(move, "move");
        path.degrees = degrees;
        path.axis = triple(axis, "axis");
        path.pivot = triple(pivot, "pivot");
        path.steps = steps;
        collision::check_path(path);  // (the CLI's checks: finite numbers, at most kMaxSteps steps)
        // Without a motion B stays in place: one step.
        const bool moves = steps > 1 || degrees != 0 || path.move != std::array<double, 3>{0, 0, 0};
        const int last = moves ? steps : 0;
        std::vector<collision::StepResult> results;
        {
          py::gil_scoped_release release;
          collision::Collider collider(a, b, o);
          for (int k = 0; k <= last; ++k) results.push_back(collider.run(path.at_step(k)));
        }
        py::list out;
        for (collision::StepResult& s : results) {
          py::dict d;
          d["tagged_count"] = s.tagged_count;
          d["involved_count"] = s.involved_count;
          d["vertices_inside"] = s.vertices_inside;
          d["vertex_rule_count"] = s.vertex_rule_count;
          d["seconds"] = s.seconds;
          d["tagged"] = to_numpy(std::move(s.tagged));
          d["involved"] = to_numpy(std::move(s.involved));
          out.append(d);
        }
        return out;
      },
      py::arg("a"), py::arg("b"), py::arg("mode") = "vertex", py::arg("contact") = false,
      py::arg("move") = std::vector<double>{0, 0, 0}, py::arg("degrees") = 0.0,
      py::arg("axis") = std::vector<double>{0, 0, 1}, py::arg("pivot") = std::vector<double>{0, 0, 0},
      py::arg("steps") = 1,
      R"(The cells of A that collide with B as B moves (rotation about pivot by up to `degrees`, translation
by up to `move`, in `steps` steps; without a move, one step with B in place). Returns one dict per
step with the per-cell flags "tagged" (A) and "involved" (B) and their counts.)");
  m.def(
      "collision_free",
      [](const Mesh& a, const py::object& tagged) {
        collision::StepResult s;
        std::size_t n = 0;
        s.tagged = from_numpy<std::uint8_t>(tagged, "tagged", 1, &n);
        if (n != a.cell_count())
          throw InvalidArgumentError("tagged: " + std::to_string(n) + " flags for " + std::to_string(a.cell_count()) +
                                     " cells");
        return share(collision::collision_free(a, s));
      },
      py::arg("a"), py::arg("tagged"), "A without its tagged cells (vertices compacted; regions and attributes kept).");
}

}  // namespace amesh::python
