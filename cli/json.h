// Minimal streaming JSON writer for the CLI's --json output. Reports built in core (report
// trees) are written through it with node() / members(), so their schema stays core's.
#pragma once

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "core/report_tree.h"

namespace amesh::cli {

class Json {
 public:
  Json& begin_object() {
    separator();
    out_ += '{';
    first_.push_back(true);
    return *this;
  }
  Json& end_object() {
    out_ += '}';
    first_.pop_back();
    return *this;
  }
  Json& begin_array() {
    separator();
    out_ += '[';
    first_.push_back(true);
    return *this;
  }
  Json& end_array() {
    out_ += ']';
    first_.pop_back();
    return *this;
  }
  Json& key(const std::string& k) {
    separator();
    quote(k);
    out_ += ':';
    pending_value_ = true;
    return *this;
  }
  Json& value(const std::string& s) {
    separator();
    quote(s);
    return *this;
  }
  Json& value(const char* s) { return value(std::string(s)); }
  Json& value(bool b) {
    separator();
    out_ += b ? "true" : "false";
    return *this;
  }
  Json& value(double x) {
    separator();
    if (!std::isfinite(x)) {
      out_ += "null";  // JSON has no infinity
    } else {
      char buffer[32];
      std::snprintf(buffer, sizeof buffer, "%.17g", x);
      out_ += buffer;
    }
    return *this;
  }
  Json& value(long long x) {
    separator();
    out_ += std::to_string(x);
    return *this;
  }
  Json& value(unsigned long long x) {
    separator();
    out_ += std::to_string(x);
    return *this;
  }
  Json& value(int x) { return value(static_cast<long long>(x)); }
  Json& value(long x) { return value(static_cast<long long>(x)); }
  Json& value(unsigned long x) { return value(static_cast<unsigned long long>(x)); }
  // A report tree as one value.
  Json& node(const report::Node& n) {
    using K = report::Node::Kind;
    switch (n.kind()) {
      case K::Null:
        separator();
        out_ += "null";
        return *this;
      case K::Bool:
        return value(n.as_bool());
      case K::Int:
        return value(n.as_int());
      case K::UInt:
        return value(n.as_uint());
      case K::Real:
        return value(n.as_real());
      case K::Text:
        return value(n.as_text());
      case K::Map:
        begin_object();
        members(n);
        return end_object();
      case K::List:
        begin_array();
        for (const auto& item : n.items()) node(item);
        return end_array();
      case K::Ints:
        begin_array();
        for (auto v : n.int_values()) value(static_cast<long long>(v));
        return end_array();
      case K::Reals:
        begin_array();
        for (double v : n.real_values()) value(v);
        return end_array();
    }
    return *this;
  }
  // A map's members into the object being written.
  Json& members(const report::Node& map) {
    for (std::size_t i = 0; i < map.keys().size(); ++i) key(map.keys()[i]).node(map.items()[i]);
    return *this;
  }
  const std::string& str() const { return out_; }

 private:
  void separator() {
    if (pending_value_) {
      pending_value_ = false;
      return;
    }
    if (!first_.empty()) {
      if (!first_.back()) out_ += ',';
      first_.back() = false;
    }
  }
  void quote(const std::string& s) {
    out_ += '"';
    for (char c : s) {
      if (c == '"' || c == '\\') {
        out_ += '\\';
        out_ += c;
      } else if (static_cast<unsigned char>(c) < 0x20) {
        char buffer[8];
        std::snprintf(buffer, sizeof buffer, "\\u%04x", c);
        out_ += buffer;
      } else {
        out_ += c;
      }
    }
    out_ += '"';
  }
  std::string out_;
  std::vector<bool> first_;
  bool pending_value_ = false;
};

}  // namespace amesh::cli
