#pragma once
// A tiny "--name value" argument list for coilsim-segment (header-only):
// every option takes one value; unknown or repeated options are errors.
#include <cmath>
#include <map>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace coilsim::segmentation::cli {

class Args {
 public:
  // argv[first..argc) against the allowed option names (without "--").
  bool Parse(int argc, char** argv, int first, const std::set<std::string>& allowed, std::string* error) {
    for (int i = first; i < argc; ++i) {
      const std::string key = argv[i];
      if (key.rfind("--", 0) != 0 || allowed.count(key.substr(2)) == 0) {
        *error = "unknown option '" + key + "'";
        return false;
      }
      if (i + 1 >= argc) {
        *error = "option '" + key + "' needs a value";
        return false;
      }
      if (!values_.emplace(key.substr(2), argv[++i]).second) {
        *error = "option '" + key + "' given twice";
        return false;
      }
    }
    return true;
  }
  bool Has(const std::string& name) const { return values_.count(name) != 0; }
  std::string String(const std::string& name, const std::string& fallback = "") const {
    const auto it = values_.find(name);
    return it == values_.end() ? fallback : it->second;
  }
  // A finite number; false (with a message) when present but malformed.
  bool Number(const std::string& name, double* out, std::string* error) const {
    if (!Has(name)) return true;
    std::istringstream in(String(name));
    double x;
    std::string rest;
    if (!(in >> x) || (in >> rest) || !std::isfinite(x)) {
      *error = "option '--" + name + "' needs a number, got '" + String(name) + "'";
      return false;
    }
    *out = x;
    return true;
  }
  // "x,y,z" (three finite numbers).
  bool Vector(const std::string& name, std::optional<Eigen::Vector3d>* out, std::string* error) const {
    if (!Has(name)) return true;
    std::string text = String(name);
    for (char& c : text) {
      if (c == ',') c = ' ';
    }
    std::istringstream in(text);
    Eigen::Vector3d v;
    std::string rest;
    if (!(in >> v[0] >> v[1] >> v[2]) || (in >> rest) || !v.allFinite()) {
      *error = "option '--" + name + "' needs x,y,z, got '" + String(name) + "'";
      return false;
    }
    *out = v;
    return true;
  }

 private:
  std::map<std::string, std::string> values_;
};

}  // namespace coilsim::segmentation::cli
