#pragma once
// A small command-line parser shared by the subcommands (no third-party library).
// Options are long options only: "--name value" or "--name=value"; a flag takes
// no value. "--help" / "-h" is always accepted. Parsing errors throw UsageError,
// which the dispatcher turns into a message on stderr and exit code 2.
#include <array>
#include <map>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace coilsim::cli {

class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct OptionSpec {
  std::string name;        // without the leading dashes, e.g. "domain"
  std::string value_name;  // shown in the help, e.g. "N"; empty for a flag
  std::string help;        // one line
};

class ParsedArgs {
 public:
  bool help() const { return help_; }
  bool Has(const std::string& name) const { return values_.count(name) != 0; }
  // The option's value, or nullopt when it was not given.
  std::optional<std::string> Value(const std::string& name) const;
  // The option's value; throws UsageError naming the option when it is missing.
  const std::string& Required(const std::string& name) const;
  const std::vector<std::string>& positionals() const { return positionals_; }
  // Names of the options that were given, in no particular order.
  std::vector<std::string> GivenOptions() const;

 private:
  friend ParsedArgs ParseArgs(const std::vector<std::string>& args, const std::vector<OptionSpec>& specs);
  bool help_ = false;
  std::map<std::string, std::string> values_;  // flags map to ""
  std::vector<std::string> positionals_;
};

// Parses `args` (without the program and subcommand names) against `specs`.
// An option not in `specs`, a repeated option, or a missing value is a UsageError.
ParsedArgs ParseArgs(const std::vector<std::string>& args, const std::vector<OptionSpec>& specs);

// The "Options:" block of a help text, one option a line, aligned.
std::string FormatOptions(const std::vector<OptionSpec>& specs);

// Number parsing for option values; `what` names the option in the error message.
// ParseNumber accepts anything strtod reads completely (including "nan", "inf"):
// range checks are the server's job.
double ParseNumber(const std::string& text, const std::string& what);
long long ParseInteger(const std::string& text, const std::string& what, long long min, long long max);
// "x,y,z" -> three numbers.
std::array<double, 3> ParseTriple(const std::string& text, const std::string& what);
// "a,b,c" -> {"a", "b", "c"}; empty items are kept (callers reject them).
std::vector<std::string> SplitList(const std::string& text, char separator);

}  // namespace coilsim::cli
