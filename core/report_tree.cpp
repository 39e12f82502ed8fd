#include "core/report_tree.h"

#include <cmath>
#include <cstdio>

#include "core/errors.h"
#include "core/hull.h"

namespace amesh::report {

Node::Node(const std::vector<std::string>& list) : kind_(Kind::List) {
  for (const std::string& s : list) items_.emplace_back(s);
}

Node Node::ints(std::vector<std::int64_t> values) {
  Node n(Kind::Ints);
  n.ints_ = std::move(values);
  return n;
}

Node Node::reals(std::vector<double> values) {
  Node n(Kind::Reals);
  n.reals_ = std::move(values);
  return n;
}

Node& Node::set(const std::string& key, Node value) {
  if (kind_ != Kind::Map) throw InvalidArgumentError("report: set('" + key + "') on a value that is not a map");
  for (std::size_t i = 0; i < keys_.size(); ++i) {
    if (keys_[i] == key) {
      items_[i] = std::move(value);
      return *this;
    }
  }
  keys_.push_back(key);
  items_.push_back(std::move(value));
  return *this;
}

Node& Node::push(Node value) {
  if (kind_ != Kind::List) throw InvalidArgumentError("report: push on a value that is not a list");
  items_.push_back(std::move(value));
  return *this;
}

const Node* Node::find(const std::string& key) const {
  for (std::size_t i = 0; i < keys_.size(); ++i)
    if (keys_[i] == key) return &items_[i];
  return nullptr;
}

void append_json_string(std::string& out, const std::string& s) {
  out += '"';
  for (char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += c;
    } else if (static_cast<unsigned char>(c) < 0x20) {
      char buffer[8];
      std::snprintf(buffer, sizeof buffer, "\\u%04x", static_cast<unsigned>(static_cast<unsigned char>(c)));
      out += buffer;
    } else {
      out += c;
    }
  }
  out += '"';
}

namespace {

void append_real(std::string& out, double x) {
  if (!std::isfinite(x)) {
    out += "null";
    return;
  }
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", x);
  out += buffer;
}

void write(std::string& out, const Node& n) {
  switch (n.kind()) {
    case Node::Kind::Null:
      out += "null";
      return;
    case Node::Kind::Bool:
      out += n.as_bool() ? "true" : "false";
      return;
    case Node::Kind::Int:
      out += std::to_string(n.as_int());
      return;
    case Node::Kind::UInt:
      out += std::to_string(n.as_uint());
      return;
    case Node::Kind::Real:
      append_real(out, n.as_real());
      return;
    case Node::Kind::Text:
      append_json_string(out, n.as_text());
      return;
    case Node::Kind::List:
      out += '[';
      for (std::size_t i = 0; i < n.items().size(); ++i) {
        if (i) out += ',';
        write(out, n.items()[i]);
      }
      out += ']';
      return;
    case Node::Kind::Map:
      out += '{';
      for (std::size_t i = 0; i < n.items().size(); ++i) {
        if (i) out += ',';
        append_json_string(out, n.keys()[i]);
        out += ':';
        write(out, n.items()[i]);
      }
      out += '}';
      return;
    case Node::Kind::Ints:
      out += '[';
      for (std::size_t i = 0; i < n.int_values().size(); ++i) {
        if (i) out += ',';
        out += std::to_string(n.int_values()[i]);
      }
      out += ']';
      return;
    case Node::Kind::Reals:
      out += '[';
      for (std::size_t i = 0; i < n.real_values().size(); ++i) {
        if (i) out += ',';
        append_real(out, n.real_values()[i]);
      }
      out += ']';
      return;
  }
}

}  // namespace

std::string to_json(const Node& node) {
  std::string out;
  write(out, node);
  return out;
}

Node histogram_node(const Histogram& h) {
  Node n = Node::map();
  n.set("lower", h.lower).set("upper", h.upper).set("bin_width", h.bin_width());
  n.set("counts", Node::ints(h.counts));
  n.set("below", static_cast<long long>(h.below)).set("above", static_cast<long long>(h.above));
  return n;
}

Node summary_node(const QualitySummary& s) {
  Node n = Node::map();
  n.set("measure", measure_name(s.measure)).set("count", s.count);
  n.set("min", s.min).set("min_cell", s.min_cell).set("max", s.max).set("max_cell", s.max_cell).set("mean", s.mean);
  n.set("worst", s.worst).set("worst_cell", s.worst_cell).set("non_finite", s.non_finite);
  n.set("histogram", histogram_node(s.histogram));
  return n;
}

Node class_counts_node(const std::vector<ClassCount>& counts) {
  Node list = Node::list();
  for (const ClassCount& k : counts) {
    Node c = Node::map();
    c.set("class", class_name(k.cell_class)).set("count", k.count).set("percent", k.percent);
    list.push(std::move(c));
  }
  return list;
}

Node hull_node(const HullReport& r) {
  Node n = Node::map();
  n.set("faces", r.faces).set("interface_faces", r.interface_faces).set("vertices", r.vertices);
  n.set("components", r.components).set("closed", r.closed).set("manifold", r.manifold);
  n.set("euler_characteristic", static_cast<long long>(r.euler_characteristic));
  n.set("genus", r.genus ? Node(static_cast<long long>(*r.genus)) : Node());
  n.set("area", r.area);
  if (r.volume_check) n.set("mesh_measure", r.mesh_measure).set("enclosed_measure", r.enclosed_measure);
  return n;
}

}  // namespace amesh::report
