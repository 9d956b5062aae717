// Command-line flags: `--name value`, `--name=value` and boolean `--name`. Every flag a
// subcommand accepts is declared with its help line, so unknown or repeated flags are errors
// and help text cannot drift from what is parsed.
#pragma once

#include <map>
#include <optional>
#include <string>
#include <vector>

namespace nlos::cli {

struct FlagSpec {
  std::string name;  // without the leading dashes
  std::string value_name;  // empty for boolean flags
  std::string help;
  bool repeatable = false;
};

class Arguments {
 public:
  Arguments(std::vector<FlagSpec> specs, const std::vector<std::string>& args);  // throws InputError

  bool help_requested() const { return help_; }
  const std::vector<std::string>& positional() const { return positional_; }
  bool flag(const std::string& name) const;
  std::optional<std::string> text(const std::string& name) const;
  std::optional<double> number(const std::string& name) const;
  std::optional<int> integer(const std::string& name) const;
  std::vector<std::string> all(const std::string& name) const;  // every value of a repeatable flag
  // The value, if given, checked against a lower bound ("--NAME must be > LOW" / ">= LOW").
  std::optional<double> number_above(const std::string& name, double low) const;
  std::optional<double> number_at_least(const std::string& name, double low) const;
  std::optional<int> integer_at_least(const std::string& name, int low) const;
  // ... and against an upper bound as well ("--NAME must be at most HIGH").
  std::optional<int> integer_between(const std::string& name, int low, int high) const;

  static std::string describe(const std::vector<FlagSpec>& specs);

  // The flags of a single-purpose program (a benchmark, a paper tool): argv parsed against
  // `specs`, at most `max_positional` plain arguments (more: InputError). On --help prints
  // `usage`, a blank line and the flag list, and returns nothing: the program exits 0.
  static std::optional<Arguments> for_program(const std::string& usage, std::vector<FlagSpec> specs, int argc,
                                              char** argv, std::size_t max_positional = 0);

 private:
  const FlagSpec& spec(const std::string& name) const;
  std::vector<FlagSpec> specs_;
  std::map<std::string, std::vector<std::string>> values_;
  std::vector<std::string> positional_;
  bool help_ = false;
};

}  // namespace nlos::cli
