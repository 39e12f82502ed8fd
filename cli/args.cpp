#include "cli/args.h"

#include "core/numbers.h"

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
  return static_cast<int>(whole(name, fallback, min, max));
}

std::int64_t Args::whole(const std::string& name, std::int64_t fallback, std::int64_t min, std::int64_t max) const {
  const auto v = value(name);
  if (!v) return fallback;
  try {
    const std::int64_t x = parse_whole(*v, name);
    check_range(static_cast<double>(x), static_cast<double>(min), static_cast<double>(max), name);
    return x;
  } catch (const InvalidArgumentError& e) {
    throw UsageError(e.what());
  }
}

double Args::real(const std::string& name, double fallback, double min, double max) const {
  const auto v = value(name);
  if (!v) return fallback;
  try {
    const double x = parse_real(*v, name);
    check_range(x, min, max, name);
    return x;
  } catch (const InvalidArgumentError& e) {
    throw UsageError(e.what());
  }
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
