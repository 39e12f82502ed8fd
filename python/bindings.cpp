// The shared conversions of bindings.h that are not templates.
#include "python/bindings.h"

namespace amesh::python {

py::object to_python(const report::Node& n) {
  using K = report::Node::Kind;
  switch (n.kind()) {
    case K::Null:
      return py::none();
    case K::Bool:
      return py::bool_(n.as_bool());
    case K::Int:
      return py::int_(n.as_int());
    case K::UInt:
      return py::int_(n.as_uint());
    case K::Real:
      return py::float_(n.as_real());
    case K::Text:
      return py::str(n.as_text());
    case K::List: {
      py::list l;
      for (const auto& item : n.items()) l.append(to_python(item));
      return l;
    }
    case K::Map: {
      py::dict d;
      for (std::size_t i = 0; i < n.keys().size(); ++i) d[py::str(n.keys()[i])] = to_python(n.items()[i]);
      return d;
    }
    case K::Ints:
      return to_numpy(std::vector<std::int64_t>(n.int_values()));
    case K::Reals:
      return to_numpy(std::vector<double>(n.real_values()));
  }
  return py::none();
}

}  // namespace amesh::python
