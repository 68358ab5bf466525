#include "gesture_file.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "args.h"
#include "command_builder.h"

namespace coilsim::cli {
namespace {

using nlohmann::json;

constexpr double kMetrePerMillimetre = 1e-3;
constexpr double kPi = 3.14159265358979323846;

// A finite number under `key`.
bool Number(const json& j, const char* key, double* out) {
  if (!j.contains(key) || !j[key].is_number()) return false;
  *out = j[key].get<double>();
  return std::isfinite(*out);
}

// Three finite numbers under `key`.
bool Triple(const json& j, const char* key, std::array<double, 3>* out) {
  if (!j.contains(key) || !j[key].is_array() || j[key].size() != 3) return false;
  for (size_t i = 0; i < 3; ++i) {
    if (!j[key][i].is_number()) return false;
    (*out)[i] = j[key][i].get<double>();
    if (!std::isfinite((*out)[i])) return false;
  }
  return true;
}

struct SimpleKind {
  const char* name;
  msg::CommandKind kind;
};
constexpr SimpleKind kSimpleKinds[] = {{"pause", msg::COMMAND_PAUSE},
                                       {"resume", msg::COMMAND_RESUME},
                                       {"reset", msg::COMMAND_RESET},
                                       {"next-coil", msg::COMMAND_NEXT_COIL},
                                       {"detach", msg::COMMAND_DETACH}};

}  // namespace

bool ParseGestureJson(const json& j, std::vector<GestureCommand>* out, std::string* error) {
  out->clear();
  if (!j.is_object() || !j.contains("commands") || !j["commands"].is_array()) {
    *error = "a gesture must be an object with a \"commands\" array";
    return false;
  }
  const json& commands = j["commands"];
  for (size_t i = 0; i < commands.size(); ++i) {
    const json& c = commands[i];
    const std::string where = "commands[" + std::to_string(i) + "]";
    GestureCommand g;
    g.tip_pose.orientation().w(1.0);
    if (!c.is_object() || !Number(c, "t_s", &g.time_s) || g.time_s < 0.0) {
      *error = where + ".t_s must be a number >= 0";
      return false;
    }
    if (!c.contains("kind") || !c["kind"].is_string()) {
      *error = where + ".kind must be a string";
      return false;
    }
    g.kind = c["kind"].get<std::string>();
    double v = 0.0;
    if (g.kind == "push" || g.kind == "pull") {
      if (!Number(c, "speed_mm_per_s", &v) || v < 0.0) {
        *error = where + ".speed_mm_per_s must be a number >= 0";
        return false;
      }
      g.command_kind = msg::COMMAND_PUSH_SPEED;
      g.value_si = (g.kind == "push" ? 1.0 : -1.0) * v * kMetrePerMillimetre;
    } else if (g.kind == "stop") {
      g.command_kind = msg::COMMAND_PUSH_SPEED;
      g.value_si = 0.0;
    } else if (g.kind == "target") {
      if (!Number(c, "length_mm", &v) || v < 0.0) {
        *error = where + ".length_mm must be a number >= 0";
        return false;
      }
      g.command_kind = msg::COMMAND_TARGET_LENGTH;
      g.value_si = v * kMetrePerMillimetre;
    } else if (g.kind == "rotate") {
      if (!Number(c, "rate_deg_per_s", &v)) {
        *error = where + ".rate_deg_per_s must be a number";
        return false;
      }
      g.command_kind = msg::COMMAND_ROTATION_RATE;
      g.value_si = v * kPi / 180.0;  // the server's order of operations, so both read the same double
    } else if (g.kind == "tip") {
      std::array<double, 3> p_mm{}, d{};
      const bool ok = Triple(c, "position_mm", &p_mm) && Triple(c, "direction", &d);
      const double norm = ok ? std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]) : 0.0;
      if (!ok || !std::isfinite(norm) || norm < 1e-12) {
        *error = where + " needs position_mm [x,y,z] and a non-zero direction [x,y,z]";
        return false;
      }
      g.command_kind = msg::COMMAND_TIP_POSE;
      g.tip_pose.position().x(p_mm[0] * kMetrePerMillimetre);
      g.tip_pose.position().y(p_mm[1] * kMetrePerMillimetre);
      g.tip_pose.position().z(p_mm[2] * kMetrePerMillimetre);
      g.tip_pose.orientation(QuaternionFromZTo(d));
    } else {
      const auto simple = std::find_if(std::begin(kSimpleKinds), std::end(kSimpleKinds),
                                       [&](const SimpleKind& k) { return g.kind == k.name; });
      if (simple == std::end(kSimpleKinds)) {
        *error = where + ".kind \"" + g.kind +
                 "\" is unknown (push, pull, stop, target, rotate, tip, pause, resume, reset, next-coil, detach)";
        return false;
      }
      g.command_kind = simple->kind;
    }
    out->push_back(std::move(g));
  }
  std::stable_sort(out->begin(), out->end(),
                   [](const GestureCommand& a, const GestureCommand& b) { return a.time_s < b.time_s; });
  return true;
}

bool LoadGestureFile(const std::string& path, std::vector<GestureCommand>* out, std::string* error) {
  std::ifstream in(path);
  if (!in) {
    *error = "cannot open gesture file " + path;
    return false;
  }
  const json j = json::parse(in, nullptr, false);
  if (j.is_discarded()) {
    *error = "gesture file " + path + " is not valid JSON";
    return false;
  }
  if (!ParseGestureJson(j, out, error)) {
    *error = path + ": " + *error;
    return false;
  }
  return true;
}

}  // namespace coilsim::cli
