// Reports as one tree of values, built once in core and rendered by each front end: as JSON by the
// CLI (to_json), as dicts by the Python module, as tables by the studio. A report's schema is
// therefore written in one place (its *_node function); docs/reports.md describes the schemas.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "core/classify.h"
#include "core/quality.h"

namespace amesh::report {

class Node {
 public:
  enum class Kind { Null, Bool, Int, UInt, Real, Text, List, Map, Ints, Reals };

  Node() = default;
  Node(bool b) : kind_(Kind::Bool), bool_(b) {}  // NOLINT: implicit on purpose (set("k", true))
  Node(int i) : kind_(Kind::Int), int_(i) {}
  Node(long i) : kind_(Kind::Int), int_(i) {}
  Node(long long i) : kind_(Kind::Int), int_(i) {}
  Node(unsigned i) : kind_(Kind::UInt), uint_(i) {}
  Node(unsigned long i) : kind_(Kind::UInt), uint_(i) {}
  Node(unsigned long long i) : kind_(Kind::UInt), uint_(i) {}
  Node(double r) : kind_(Kind::Real), real_(r) {}
  Node(float r) : kind_(Kind::Real), real_(r) {}
  Node(std::string s) : kind_(Kind::Text), text_(std::move(s)) {}
  Node(const char* s) : kind_(Kind::Text), text_(s) {}
  Node(std::string_view s) : kind_(Kind::Text), text_(s) {}
  Node(const std::vector<std::string>& list);
  // (Any other pointer would silently become a bool: refused.)
  template <class T>
  Node(T*) = delete;
  Node(std::nullptr_t) = delete;

  static Node map() { return Node(Kind::Map); }
  static Node list() { return Node(Kind::List); }
  // Numeric arrays (numpy arrays in Python, JSON arrays elsewhere).
  static Node ints(std::vector<std::int64_t> values);
  static Node reals(std::vector<double> values);

  // A map's member (replaced when the key exists; order of first insertion kept).
  Node& set(const std::string& key, Node value);
  // A list's next item.
  Node& push(Node value);
  // The member of a map, or null when absent.
  const Node* find(const std::string& key) const;

  Kind kind() const { return kind_; }
  bool as_bool() const { return bool_; }
  long long as_int() const { return int_; }
  unsigned long long as_uint() const { return uint_; }
  double as_real() const { return real_; }
  const std::string& as_text() const { return text_; }
  const std::vector<Node>& items() const { return items_; }       // list items, map values
  const std::vector<std::string>& keys() const { return keys_; }  // map keys, parallel to items()
  const std::vector<std::int64_t>& int_values() const { return ints_; }
  const std::vector<double>& real_values() const { return reals_; }

 private:
  explicit Node(Kind k) : kind_(k) {}
  Kind kind_ = Kind::Null;
  bool bool_ = false;
  long long int_ = 0;
  unsigned long long uint_ = 0;
  double real_ = 0.0;
  std::string text_;
  std::vector<Node> items_;
  std::vector<std::string> keys_;
  std::vector<std::int64_t> ints_;
  std::vector<double> reals_;
};

// Compact JSON; non-finite numbers become null (JSON has no infinity), doubles with 17 digits.
std::string to_json(const Node& node);
// Appends a JSON string literal of `s` (quotes and escapes) to `out`.
void append_json_string(std::string& out, const std::string& s);

// Shared pieces of several reports.
Node histogram_node(const Histogram& h);                        // lower, upper, bin_width, counts, below, above
Node summary_node(const QualitySummary& s);                     // measure, count, min, ..., histogram
Node class_counts_node(const std::vector<ClassCount>& counts);  // [{class, count, percent}, ...]

}  // namespace amesh::report

namespace amesh {
struct HullReport;
namespace report {
// The hull report (amesh hull --json, Python's hull_report): faces, interface_faces, vertices,
// components, closed, manifold, euler_characteristic, genus (null where not defined), area (the
// faces' total measure: a length for segments), and with the volume check mesh_measure and
// enclosed_measure.
Node hull_node(const HullReport& r);
}  // namespace report

}  // namespace amesh
