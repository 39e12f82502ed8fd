// The class Plc: a mesher's input, a 2D PSLG built from arrays or a 3D PLC read from a file.
#include <memory>
#include <string>
#include <vector>

#include "core/plc.h"
#include "python/bindings.h"

namespace amesh::python {

void bind_plc(py::module_& m) {
  py::class_<Plc, std::shared_ptr<Plc>>(m, "Plc",
                                        R"(A mesher's input: a 2D PSLG (points and segments) or a 3D PLC (facets).

Plc(points, segments=None, holes=None, regions=None) builds a 2D PSLG: points (n, 2), segments
(k, 2) point ids, holes (h, 2) seed points, regions a list of (x, y, id[, max_area]). A 3D PLC comes
from read_plc (.poly) or plc_from_surface.)")
      .def(py::init([](const py::object& points, const py::object& segments, const py::object& holes,
                       const py::object& regions) {
             auto plc = std::make_shared<Plc>();
             plc->dimension = 2;
             plc->points = from_numpy<double>(points, "points", 2);
             if (!segments.is_none()) plc->segments = from_numpy<Index>(segments, "segments", 2);
             for (Index s : plc->segments) {
               if (s < 0 || static_cast<std::size_t>(s) >= plc->point_count()) {
                 throw InvalidArgumentError("segments: point id " + std::to_string(s) + " is out of range");
               }
             }
             if (!holes.is_none()) plc->holes = from_numpy<double>(holes, "holes", 2);
             if (!regions.is_none()) {
               for (const auto& r : regions.cast<std::vector<std::vector<double>>>()) {
                 if (r.size() < 3 || r.size() > 4)
                   throw InvalidArgumentError("regions: each is (x, y, id[, max_area])");
                 plc->regions.push_back({{r[0], r[1], 0.0}, r[2], r.size() == 4 ? r[3] : -1.0});
               }
             }
             return plc;
           }),
           py::arg("points"), py::arg("segments") = py::none(), py::arg("holes") = py::none(),
           py::arg("regions") = py::none())
      .def_property_readonly("dimension", [](const Plc& self) { return self.dimension; })
      .def_property_readonly("point_count", &Plc::point_count)
      .def_property_readonly(
          "points",
          [](py::object self) {
            const Plc& plc = self.cast<const Plc&>();
            return view(plc.points, {static_cast<py::ssize_t>(plc.point_count()), plc.dimension}, self);
          })
      .def_property_readonly("segment_count", [](const Plc& self) { return self.segments.size() / 2; })
      .def_property_readonly("facet_count", [](const Plc& self) { return self.facets.size(); })
      .def("__repr__", [](const Plc& self) {
        return "<amesh.Plc: " + std::to_string(self.dimension) + "D, " + std::to_string(self.point_count()) +
               " points, " +
               (self.dimension == 2 ? std::to_string(self.segments.size() / 2) + " segments>"
                                    : std::to_string(self.facets.size()) + " facets>");
      });
}

}  // namespace amesh::python
