// A small command-line parser: positional arguments and --options with values or flags.
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <stdexcept>
#include <string>
#include <vector>

#include "core/errors.h"
#include "core/io/output_file.h"

namespace amesh::cli {

// Wrong usage: the CLI prints the message and the command's help and exits with 1.
// The core's remedy for an error in the CLI's terms ("raise the cell budget with --max-cells N"),
// or empty.
std::string remedy_advice(Remedy remedy);

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  // A core error turned into a usage error, with its remedy's advice in the CLI's terms.
  explicit UsageError(const Error& e);
};

class Args {
 public:
  // `flags`: options without a value; `valued`: options that take one value (may repeat).
  // Short aliases such as "-o" are given as keys too.
  Args(const std::vector<std::string>& argv, const std::set<std::string>& flags, const std::set<std::string>& valued);

  const std::vector<std::string>& positional() const { return positional_; }
  bool flag(const std::string& name) const { return flags_.count(name) > 0; }
  std::optional<std::string> value(const std::string& name) const;
  std::vector<std::string> values(const std::string& name) const;
  // Numbers through core/numbers.h (decimal only, whole where a count is meant), in [min, max];
  // UsageError naming the option otherwise.
  int integer(const std::string& name, int fallback, int min, int max) const;
  std::int64_t whole(const std::string& name, std::int64_t fallback, std::int64_t min, std::int64_t max) const;
  double real(const std::string& name, double fallback, double min, double max) const;
  // Exactly `n` positional arguments, named in the message when missing.
  void require_positional(std::size_t n, const std::string& names) const;

 private:
  std::vector<std::string> positional_;
  std::set<std::string> flags_;
  std::map<std::string, std::vector<std::string>> values_;
};

// The files a command reads and writes: refuses (UsageError) an output that is an input or another
// output (also through links). `outputs`: the options among these that were given.
std::vector<io::NamedFile> given_files(const Args& args, const std::vector<std::string>& options);
void refuse_overwrites(const std::vector<io::NamedFile>& inputs, const std::vector<io::NamedFile>& outputs);

}  // namespace amesh::cli
