#include "args.h"

#include <algorithm>
#include <cerrno>
#include <cstdlib>
#include <sstream>

namespace coilsim::cli {
namespace {

const OptionSpec* FindSpec(const std::vector<OptionSpec>& specs, const std::string& name) {
  for (const auto& spec : specs) {
    if (spec.name == name) return &spec;
  }
  return nullptr;
}

}  // namespace

std::optional<std::string> ParsedArgs::Value(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return std::nullopt;
  return it->second;
}

const std::string& ParsedArgs::Required(const std::string& name) const {
  const auto it = values_.find(name);
  if (it == values_.end()) throw UsageError("missing required option --" + name);
  return it->second;
}

std::vector<std::string> ParsedArgs::GivenOptions() const {
  std::vector<std::string> names;
  for (const auto& [name, value] : values_) names.push_back(name);
  return names;
}

ParsedArgs ParseArgs(const std::vector<std::string>& args, const std::vector<OptionSpec>& specs) {
  ParsedArgs parsed;
  bool options_ended = false;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& arg = args[i];
    if (options_ended || arg.size() < 2 || arg[0] != '-') {
      parsed.positionals_.push_back(arg);
      continue;
    }
    if (arg == "--") {
      options_ended = true;
      continue;
    }
    if (arg == "--help" || arg == "-h") {
      parsed.help_ = true;
      continue;
    }
    if (arg.rfind("--", 0) != 0) throw UsageError("unknown option " + arg + " (options are spelled --name)");
    std::string name = arg.substr(2);
    std::optional<std::string> inline_value;
    if (const auto eq = name.find('='); eq != std::string::npos) {
      inline_value = name.substr(eq + 1);
      name.resize(eq);
    }
    const OptionSpec* spec = FindSpec(specs, name);
    if (spec == nullptr) throw UsageError("unknown option --" + name);
    if (parsed.values_.count(name) != 0) throw UsageError("option --" + name + " given twice");
    if (spec->value_name.empty()) {
      if (inline_value) throw UsageError("option --" + name + " takes no value");
      parsed.values_[name] = "";
      continue;
    }
    if (inline_value) {
      parsed.values_[name] = *inline_value;
    } else if (i + 1 < args.size()) {
      parsed.values_[name] = args[++i];  // taken as is, so "-5" is a value
    } else {
      throw UsageError("option --" + name + " needs a value " + spec->value_name);
    }
  }
  return parsed;
}

std::string FormatOptions(const std::vector<OptionSpec>& specs) {
  std::vector<std::string> heads;
  size_t width = 0;
  for (const auto& spec : specs) {
    heads.push_back("--" + spec.name + (spec.value_name.empty() ? "" : " " + spec.value_name));
    width = std::max(width, heads.back().size());
  }
  std::ostringstream out;
  for (size_t i = 0; i < specs.size(); ++i) {
    out << "  " << heads[i] << std::string(width - heads[i].size() + 2, ' ') << specs[i].help << '\n';
  }
  return out.str();
}

double ParseNumber(const std::string& text, const std::string& what) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const double value = std::strtod(begin, &end);
  // ERANGE on underflow still yields a usable (tiny or zero) number; overflow
  // yields +-inf, which the server rejects with a reason.
  if (text.empty() || end != begin + text.size() || text.find_first_of(" \t\n") != std::string::npos) {
    throw UsageError(what + ": '" + text + "' is not a number");
  }
  return value;
}

long long ParseInteger(const std::string& text, const std::string& what, long long min, long long max) {
  const char* begin = text.c_str();
  char* end = nullptr;
  errno = 0;
  const long long value = std::strtoll(begin, &end, 10);
  if (text.empty() || end != begin + text.size() || errno == ERANGE ||
      text.find_first_of(" \t\n") != std::string::npos) {
    throw UsageError(what + ": '" + text + "' is not an integer");
  }
  if (value < min || value > max) {
    throw UsageError(what + ": " + text + " is outside " + std::to_string(min) + ".." + std::to_string(max));
  }
  return value;
}

std::array<double, 3> ParseTriple(const std::string& text, const std::string& what) {
  const std::vector<std::string> items = SplitList(text, ',');
  if (items.size() != 3) throw UsageError(what + ": expected three numbers x,y,z, got '" + text + "'");
  return {ParseNumber(items[0], what), ParseNumber(items[1], what), ParseNumber(items[2], what)};
}

std::vector<std::string> SplitList(const std::string& text, char separator) {
  std::vector<std::string> items;
  size_t start = 0;
  while (true) {
    const size_t pos = text.find(separator, start);
    items.push_back(text.substr(start, pos - start));
    if (pos == std::string::npos) break;
    start = pos + 1;
  }
  return items;
}

}  // namespace coilsim::cli
