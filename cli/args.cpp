#include "cli/args.h"

#include <charconv>
#include <cmath>

namespace amesh::cli {

Args::Args(const std::vector<std::string>& argv, const std::set<std::string>& flags,
           const std::set<std::string>& valued) {
  for (std::size_t i = 0; i < argv.size(); ++i) {
    std::string a = argv[i];
    if (a.size() > 1 && a[0] == '-' &&
        !(a.size() > 1 && (std::isdigit(static_cast<unsigned char>(a[1])) || a[1] == '.'))) {
      std::string inline_value;
      bool has_inline = false;
      const auto eq = a.find('=');
      if (a.rfind("--", 0) == 0 && eq != std::string::npos) {
        inline_value = a.substr(eq + 1);
        a = a.substr(0, eq);
        has_inline = true;
      }
      if (flags.count(a)) {
        if (has_inline) throw UsageError("option " + a + " takes no value");
        flags_.insert(a);
      } else if (valued.count(a)) {
        if (has_inline) {
          values_[a].push_back(inline_value);
        } else {
          if (i + 1 >= argv.size()) throw UsageError("option " + a + " needs a value");
          values_[a].push_back(argv[++i]);
        }
      } else {
        throw UsageError("unknown option " + a);
      }
    } else {
      positional_.push_back(a);
    }
  }
}

std::optional<std::string> Args::value(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  if (it->second.size() > 1) throw UsageError("option " + name + " given more than once");
  return it->second.front();
}

std::vector<std::string> Args::values(const std::string& name) const {
  const auto it = values_.find(name);
  return it == values_.end() ? std::vector<std::string>{} : it->second;
}

int Args::integer(const std::string& name, int fallback, int min, int max) const {
  const auto v = value(name);
  if (!v) return fallback;
  int x = 0;
  const auto [end, ec] = std::from_chars(v->data(), v->data() + v->size(), x);
  if (ec != std::errc() || end != v->data() + v->size()) throw UsageError(name + " needs an integer, not '" + *v + "'");
  if (x < min || x > max)
    throw UsageError(name + " must be between " + std::to_string(min) + " and " + std::to_string(max));
  return x;
}

double Args::real(const std::string& name, double fallback, double min, double max) const {
  const auto v = value(name);
  if (!v) return fallback;
  double x = 0;
  const auto [end, ec] = std::from_chars(v->data(), v->data() + v->size(), x);
  if (ec != std::errc() || end != v->data() + v->size() || !std::isfinite(x))
    throw UsageError(name + " needs a number, not '" + *v + "'");
  if (x < min || x > max)
    throw UsageError(name + " must be between " + std::to_string(min) + " and " + std::to_string(max));
  return x;
}

void Args::require_positional(std::size_t n, const std::string& names) const {
  if (positional_.size() < n) throw UsageError("missing " + names);
  if (positional_.size() > n) throw UsageError("unexpected argument '" + positional_[n] + "'");
}

std::string remedy_advice(Remedy remedy) {
  switch (remedy) {
    case Remedy::None:
      return {};
    case Remedy::RaiseCellBudget:
      return "loosen the bounds, or raise the cell budget with --max-cells N";
    case Remedy::PlainDelaunay:
      return "--delaunay triangulates the points alone";
    case Remedy::ColourByQuality:
      return "try --color-by quality";
    case Remedy::TetrahedraliseB:
      return "tetrahedralise B first with amesh remesh B -o B.vtu, or use --mode overlap";
  }
  return {};
}

UsageError::UsageError(const Error& e)
    : std::runtime_error(remedy_advice(e.remedy()).empty()
                             ? std::string(e.what())
                             : std::string(e.what()) + " (" + remedy_advice(e.remedy()) + ")") {}

std::vector<io::NamedFile> given_files(const Args& args, const std::vector<std::string>& options) {
  std::vector<io::NamedFile> files;
  for (const std::string& o : options)
    for (const std::string& v : args.values(o)) files.push_back({o, v});
  return files;
}

void refuse_overwrites(const std::vector<io::NamedFile>& inputs, const std::vector<io::NamedFile>& outputs) {
  try {
    io::check_distinct(inputs, outputs);
  } catch (const InvalidArgumentError& e) {
    throw UsageError(e.what());
  }
}

}  // namespace amesh::cli
