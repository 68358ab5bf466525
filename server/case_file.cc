#include "server/case_file.h"

#include <climits>
#include <cstdlib>

#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "server/wall_builder.h"

namespace coilsim::server {
namespace {

using nlohmann::json;
using physics::Vec3;

// A small reader that remembers the first problem, so parsing code stays flat.
class Reader {
 public:
  explicit Reader(std::string* error) : error_(error) {}
  bool ok() const { return error_->empty(); }
  void Fail(const std::string& what) {
    if (error_->empty()) *error_ = what;
  }

  double Number(const json& j, const char* key, const std::string& where, std::optional<double> fallback) {
    if (!j.contains(key)) {
      if (!fallback) Fail(where + "." + key + " is required");
      return fallback.value_or(0.0);
    }
    if (!j[key].is_number()) {
      Fail(where + "." + key + " must be a number");
      return 0.0;
    }
    const double v = j[key].get<double>();
    if (!std::isfinite(v)) Fail(where + "." + key + " must be finite");
    return v;
  }

  // j[key] as true / false, `fallback` where it is absent.
  bool Bool(const json& j, const char* key, const std::string& where, bool fallback) {
    if (!j.contains(key)) return fallback;
    if (!j[key].is_boolean()) {
      Fail(where + "." + key + " must be true or false");
      return fallback;
    }
    return j[key].get<bool>();
  }

  // A whole number from lo to hi (`fallback` when absent).
  int WholeNumber(const json& j, const char* key, const std::string& where, int fallback, int lo, int hi) {
    const double v = Number(j, key, where, fallback);
    if (ok() && !(v >= lo && v <= hi && v == std::floor(v))) {
      Fail(where + "." + key + " must be a whole number from " + std::to_string(lo) + " to " + std::to_string(hi));
      return fallback;
    }
    return static_cast<int>(v);
  }

  Vec3 Vector(const json& j, const char* key, const std::string& where, std::optional<Vec3> fallback) {
    if (!j.contains(key)) {
      if (!fallback) Fail(where + "." + key + " is required");
      return fallback.value_or(Vec3::Zero());
    }
    const json& a = j[key];
    if (!a.is_array() || a.size() != 3 || !a[0].is_number() || !a[1].is_number() || !a[2].is_number()) {
      Fail(where + "." + key + " must be an array of 3 numbers");
      return Vec3::Zero();
    }
    const Vec3 v(a[0].get<double>(), a[1].get<double>(), a[2].get<double>());
    if (!v.allFinite()) Fail(where + "." + key + " must be finite");
    return v;
  }

  std::string String(const json& j, const char* key, const std::string& where, std::optional<std::string> fallback) {
    if (!j.contains(key)) {
      if (!fallback) Fail(where + "." + key + " is required");
      return fallback.value_or("");
    }
    if (!j[key].is_string()) {
      Fail(where + "." + key + " must be a string");
      return "";
    }
    return j[key].get<std::string>();
  }

 private:
  std::string* error_;
};

Vec3 UnitOrFail(Reader* r, const Vec3& v, const std::string& what) {
  if (!std::isfinite(v.norm()) || v.norm() < 1e-12) {
    r->Fail(what + " must be a non-zero vector of moderate size");
    return Vec3::UnitZ();
  }
  return v.normalized();
}

bool ParseCoil(Reader* r, const json& j, const std::string& where, physics::CoilModel* out, std::string* error) {
  physics::CoilSpec spec;
  const std::string shape = r->String(j, "shape", where, std::nullopt);
  if (shape == "helical") {
    spec.shape.kind = physics::RestShapeKind::kHelical;
  } else if (shape == "3d") {
    spec.shape.kind = physics::RestShapeKind::kThreeD;
  } else if (shape == "straight") {
    spec.shape.kind = physics::RestShapeKind::kStraight;
  } else if (r->ok()) {
    r->Fail(where + ".shape must be \"helical\", \"3d\" or \"straight\", got \"" + shape + "\"");
  }
  spec.shape.length_m = 1e-3 * r->Number(j, "length_mm", where, std::nullopt);
  spec.shape.loop_diameter_m = 1e-3 * r->Number(j, "loop_diameter_mm", where, 6.0);
  spec.primary_diameter_m = 1e-3 * r->Number(j, "primary_diameter_mm", where, 0.254);
  spec.shape.pitch_m = 1e-3 * r->Number(j, "pitch_mm", where, spec.primary_diameter_m * 1e3);
  spec.shape.loop_turn_rad = r->Number(j, "loop_turn_deg", where, 2.4 * 180.0 / M_PI) * M_PI / 180.0;
  spec.shape.element_count = r->WholeNumber(j, "elements", where, 200, 2, 100000);
  if (!r->ok()) return false;
  spec.young_modulus_pa = r->Number(j, "young_modulus_pa", where, spec.young_modulus_pa);
  spec.poisson_ratio = r->Number(j, "poisson_ratio", where, spec.poisson_ratio);
  spec.density_kg_per_m3 = r->Number(j, "density_kg_per_m3", where, spec.density_kg_per_m3);
  spec.rayleigh_mass_per_s = r->Number(j, "rayleigh_mass_per_s", where, spec.rayleigh_mass_per_s);
  spec.rayleigh_stiffness_s = r->Number(j, "rayleigh_stiffness_s", where, spec.rayleigh_stiffness_s);
  if (!r->ok()) return false;
  std::string why;
  if (!physics::BuildCoilModel(spec, out, &why)) {
    r->Fail(where + ": " + why);
    return false;
  }
  (void)error;
  return true;
}

}  // namespace

physics::CatheterPose TipPose(const Vec3& position_m, const Vec3& direction) {
  physics::CatheterPose pose;
  pose.tip_position_m = position_m;
  pose.tip_orientation = physics::Quat::FromTwoVectors(Vec3::UnitZ(), direction.normalized());
  return pose;
}

bool ParseCase(const json& j, const std::string& base_dir, Case* out, std::string* error) {
  error->clear();
  Reader r(error);
  if (!j.is_object()) {
    *error = "a case must be a JSON object";
    return false;
  }
  Case c;
  c.name = r.String(j, "name", "case", std::nullopt);
  c.description = r.String(j, "description", "case", "");
  c.model.time_step_s = r.Number(j, "time_step_s", "case", 1e-3);
  if (r.ok() && !(c.model.time_step_s >= 1e-6 && c.model.time_step_s <= 0.1)) {
    r.Fail("case.time_step_s must lie in [1e-6, 0.1] s");
  }
  c.model.gravity_m_per_s2 = r.Vector(j, "gravity_m_per_s2", "case", Vec3::Zero());

  const json wall = j.value("wall", json{{"kind", "none"}});
  const std::string kind = r.String(wall, "kind", "case.wall", std::nullopt);
  if (kind == "none") {
    c.wall.kind = WallKind::kNone;
  } else if (kind == "sphere") {
    c.wall.kind = WallKind::kSphere;
    c.wall.inner_diameter_m = 1e-3 * r.Number(wall, "inner_diameter_mm", "case.wall", std::nullopt);
    c.wall.center_m = 1e-3 * r.Vector(wall, "center_mm", "case.wall", Vec3::Zero());
    c.wall.subdivisions = static_cast<int>(r.Number(wall, "subdivisions", "case.wall", 4.0));
    if (r.ok() && (c.wall.subdivisions < 1 || c.wall.subdivisions > 7)) r.Fail("case.wall.subdivisions must be 1..7");
  } else if (kind == "ellipsoid") {
    c.wall.kind = WallKind::kEllipsoid;
    c.wall.inner_axes_m = 1e-3 * r.Vector(wall, "inner_axes_mm", "case.wall", std::nullopt);
    if (r.ok() && !(c.wall.inner_axes_m.array() > 0.0).all()) {
      r.Fail("case.wall.inner_axes_mm must be three positive diameters [x, y, z] in mm");
    }
    c.wall.center_m = 1e-3 * r.Vector(wall, "center_mm", "case.wall", Vec3::Zero());
    c.wall.subdivisions = static_cast<int>(r.Number(wall, "subdivisions", "case.wall", 4.0));
    if (r.ok() && (c.wall.subdivisions < 1 || c.wall.subdivisions > 7)) r.Fail("case.wall.subdivisions must be 1..7");
  } else if (kind == "sidewall") {
    c.wall.kind = WallKind::kSidewall;
    c.wall.vessel_radius_m = 1e-3 * r.Number(wall, "vessel_radius_mm", "case.wall", 2.0);
    c.wall.vessel_length_m = 1e-3 * r.Number(wall, "vessel_length_mm", "case.wall", 20.0);
    c.wall.sac_diameter_m = 1e-3 * r.Number(wall, "sac_diameter_mm", "case.wall", 6.0);
    c.wall.neck_diameter_m = 1e-3 * r.Number(wall, "neck_diameter_mm", "case.wall", 4.0);
  } else if (kind == "mesh") {
    c.wall.kind = WallKind::kMesh;
    const std::string file = r.String(wall, "file", "case.wall", std::nullopt);
    c.wall.mesh_path = !file.empty() && file[0] == '/' ? file : base_dir + "/" + file;
    const std::string units = r.String(wall, "units", "case.wall", std::nullopt);
    if (units == "mm") {
      c.wall.mesh_unit_m = 1e-3;
    } else if (units == "m") {
      c.wall.mesh_unit_m = 1.0;
    } else if (r.ok()) {
      r.Fail("case.wall.units must be \"mm\" or \"m\"");
    }
  } else if (r.ok()) {
    r.Fail("case.wall.kind must be \"none\", \"sphere\", \"ellipsoid\", \"sidewall\" or \"mesh\", got \"" + kind +
           "\"");
  }
  c.wall.compliance.elasticity_pa = r.Number(wall, "elasticity_pa", "case.wall", c.wall.compliance.elasticity_pa);
  c.wall.compliance.falloff_m = 1e-3 * r.Number(wall, "falloff_mm", "case.wall", 1e3 * c.wall.compliance.falloff_m);

  const json contact = j.value("contact", json::object());
  physics::ContactParams& cp = c.model.contact;
  cp.enabled = r.Bool(contact, "enabled", "case.contact", true);
  cp.alarm_distance_m = 1e-3 * r.Number(contact, "alarm_distance_mm", "case.contact", 1e3 * cp.alarm_distance_m);
  cp.wall_friction = r.Number(contact, "wall_friction", "case.contact", cp.wall_friction);
  cp.self_friction = r.Number(contact, "self_friction", "case.contact", cp.self_friction);
  cp.catheter_friction = r.Number(contact, "catheter_friction", "case.contact", cp.catheter_friction);
  cp.solver.tolerance = r.Number(contact, "tolerance", "case.contact", cp.solver.tolerance);
  cp.solver.accelerate = r.Bool(contact, "accelerate", "case.contact", cp.solver.accelerate);
  cp.solver.focus_rounds = r.WholeNumber(contact, "focus_rounds", "case.contact", cp.solver.focus_rounds, 0, 100);
  cp.solver.focus_size = r.WholeNumber(contact, "focus_size", "case.contact", cp.solver.focus_size, 1, 10000);
  cp.solver.focus_repeats = r.WholeNumber(contact, "focus_repeats", "case.contact", cp.solver.focus_repeats, 1, 100);
  cp.solver.focus_budget = r.Number(contact, "focus_budget", "case.contact", cp.solver.focus_budget);
  cp.pass_focus_rounds = r.WholeNumber(contact, "pass_focus_rounds", "case.contact", cp.pass_focus_rounds, 0, 100);
  cp.single_precision_w = r.Bool(contact, "single_precision_w", "case.contact", cp.single_precision_w);
  const double max_iterations = r.Number(contact, "max_iterations", "case.contact", cp.solver.max_iterations);
  const double max_contacts = r.Number(contact, "max_contacts", "case.contact", cp.max_contacts);
  cp.projection_passes = r.WholeNumber(contact, "projection_passes", "case.contact", cp.projection_passes, 0, 100);
  cp.projection_stall_passes =
      r.WholeNumber(contact, "projection_stall_passes", "case.contact", cp.projection_stall_passes, 1, 100);
  cp.jam_substeps = r.WholeNumber(contact, "jam_substeps", "case.contact", cp.jam_substeps, 1, 100);
  if (r.ok() && !(cp.alarm_distance_m > 0.0 && cp.wall_friction >= 0.0 && cp.self_friction >= 0.0 &&
                  cp.catheter_friction >= 0.0 &&
                  cp.solver.tolerance > 0.0 && cp.solver.focus_budget >= 0.0 && max_iterations >= 1 &&
                  max_iterations <= 1e6 && max_contacts >= 1 && max_contacts <= 5000)) {
    r.Fail("case.contact: alarm_distance_mm and tolerance must be > 0, frictions and focus_budget >= 0, "
           "max_iterations 1..1e6, max_contacts 1..5000");
  }
  cp.solver.max_iterations = static_cast<int>(max_iterations);
  cp.max_contacts = static_cast<int>(max_contacts);

  const json neck = j.value("neck", json::object());
  c.neck.point_m = 1e-3 * r.Vector(neck, "point_mm", "case.neck", Vec3::Zero());
  c.neck.normal = UnitOrFail(&r, r.Vector(neck, "normal", "case.neck", Vec3::UnitZ()), "case.neck.normal");

  const json catheter = j.value("catheter", json::object());
  const Vec3 tip = 1e-3 * r.Vector(catheter, "tip_mm", "case.catheter", Vec3::Zero());
  const Vec3 dir = UnitOrFail(&r, r.Vector(catheter, "direction", "case.catheter", Vec3::UnitZ()),
                              "case.catheter.direction");
  c.tip = TipPose(tip, dir);
  physics::CatheterShaft& shaft = c.model.catheter_shaft;
  shaft.obstacle = r.Bool(catheter, "obstacle", "case.catheter", shaft.obstacle);
  shaft.outer_radius_m = 0.5e-3 * r.Number(catheter, "outer_diameter_mm", "case.catheter", 2e3 * shaft.outer_radius_m);
  shaft.length_m = 1e-3 * r.Number(catheter, "obstacle_length_mm", "case.catheter", 1e3 * shaft.length_m);
  if (r.ok() && !(shaft.outer_radius_m > 0.0 && shaft.outer_radius_m <= 2.5e-3 && shaft.length_m > 0.0 &&
                  shaft.length_m <= 0.1)) {
    r.Fail("case.catheter: outer_diameter_mm must lie in (0, 5] and obstacle_length_mm in (0, 100]");
  }

  if (!j.contains("coils") || !j["coils"].is_array() || j["coils"].empty()) {
    r.Fail("case.coils must be a non-empty array");
  } else {
    for (size_t i = 0; i < j["coils"].size() && r.ok(); ++i) {
      physics::CoilModel coil;
      if (ParseCoil(&r, j["coils"][i], "case.coils[" + std::to_string(i) + "]", &coil, error)) {
        c.model.coils.push_back(std::move(coil));
      }
    }
  }

  // The shaft is an obstacle of the contact stages, and the wire runs inside it.
  if (r.ok() && shaft.obstacle && !cp.enabled) r.Fail("case.catheter.obstacle needs contact.enabled");
  for (size_t i = 0; r.ok() && shaft.obstacle && i < c.model.coils.size(); ++i) {
    if (!(2.0 * shaft.outer_radius_m > 2.0 * c.model.coils[i].spec.primary_diameter_m)) {
      r.Fail("case.catheter.outer_diameter_mm must exceed twice the primary diameter of coils[" + std::to_string(i) +
             "] (the wire runs inside it)");
    }
  }

  const json run = j.value("run", json::object());
  c.run.push_speed_m_per_s = 1e-3 * r.Number(run, "push_speed_mm_per_s", "case.run", 10.0);
  c.run.settle_time_s = r.Number(run, "settle_time_s", "case.run", 1.0);
  c.run.max_sim_time_s = r.Number(run, "max_sim_time_s", "case.run", 120.0);
  c.model.max_push_speed_m_per_s = 1e-3 * r.Number(run, "max_push_speed_mm_per_s", "case.run", 50.0);
  if (r.ok() && !(c.run.push_speed_m_per_s > 0.0 && c.run.push_speed_m_per_s <= c.model.max_push_speed_m_per_s)) {
    r.Fail("case.run.push_speed_mm_per_s must lie in (0, max_push_speed_mm_per_s]");
  }
  c.run.tip_limits.max_speed_m_per_s = 1e-3 * r.Number(run, "max_tip_speed_mm_per_s", "case.run", 20.0);
  c.run.tip_limits.max_rate_rad_per_s = M_PI / 180.0 * r.Number(run, "max_tip_rate_deg_per_s", "case.run", 57.29577951308232);
  c.run.tip_margin_m = 1e-3 * r.Number(run, "tip_margin_mm", "case.run", 10.0);
  if (r.ok() && !(c.run.tip_limits.max_speed_m_per_s > 0.0 && c.run.tip_limits.max_rate_rad_per_s > 0.0 &&
                  c.run.tip_margin_m >= 0.0)) {
    r.Fail("case.run.max_tip_speed_mm_per_s and max_tip_rate_deg_per_s must be > 0, tip_margin_mm >= 0");
  }
  if (r.ok() && !(c.run.settle_time_s >= 0.0 && c.run.max_sim_time_s > 0.0)) {
    r.Fail("case.run.settle_time_s must be >= 0 and max_sim_time_s > 0");
  }
  if (r.ok() && c.run.max_sim_time_s / c.model.time_step_s > 1e8) {
    r.Fail("case.run.max_sim_time_s / time_step_s exceeds 1e8 steps");
  }
  if (!r.ok()) return false;
  if (!BuildWall(j.contains("neck"), &c, error)) return false;
  *out = std::move(c);
  return true;
}

bool ReadJsonFile(const std::string& path, const std::string& what, json* out, std::string* error) {
  std::ifstream in(path);
  if (!in) {
    *error = "cannot open " + what + " " + path;
    return false;
  }
  *out = json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (out->is_discarded()) {
    *error = what + " " + path + " is not valid JSON";
    return false;
  }
  return true;
}

bool LoadCase(const std::string& path, Case* out, std::string* error, json* json_out, std::string* base_dir) {
  json j;
  if (!ReadJsonFile(path, "case file", &j, error)) return false;
  const size_t slash = path.find_last_of('/');
  std::string dir = slash == std::string::npos ? "." : path.substr(0, slash);
  char resolved[PATH_MAX];
  if (realpath(dir.c_str(), resolved) != nullptr) dir = resolved;
  if (!ParseCase(j, dir, out, error)) {
    *error = path + ": " + *error;
    return false;
  }
  if (json_out != nullptr) *json_out = std::move(j);
  if (base_dir != nullptr) *base_dir = dir;
  return true;
}

const char* DefaultCaseJson() {
  return R"json({
  "name": "default-free-helical",
  "description": "Built-in default: a 100 mm helical 10-coil (loop 6 mm, 200 beams) pushed into free space at 10 mm/s",
  "time_step_s": 0.001,
  "wall": {"kind": "none"},
  "contact": {"enabled": false},
  "catheter": {"tip_mm": [0, 0, 0], "direction": [0, 0, 1]},
  "coils": [{"shape": "helical", "length_mm": 100, "loop_diameter_mm": 6, "primary_diameter_mm": 0.254,
             "pitch_mm": 0.254, "elements": 200}],
  "run": {"push_speed_mm_per_s": 10, "settle_time_s": 1.0, "max_sim_time_s": 60}
})json";
}

const char* DefaultPhantomCaseJson() {
  // Kept identical to server/cases/phantom-sphere.json (a test compares them).
  return R"json({
  "name": "phantom-sphere",
  "description": "Built-in phantom of the live server: a 40 mm 3D framing coil (5 mm loops, 80 beams) pushed at 20 mm/s into a closed 6 mm spherical sac",
  "time_step_s": 0.001,
  "wall": {
    "kind": "sphere",
    "inner_diameter_mm": 6,
    "center_mm": [
      0,
      0,
      0
    ],
    "subdivisions": 4,
    "elasticity_pa": 10000000.0,
    "falloff_mm": 0.5
  },
  "neck": {
    "point_mm": [
      0,
      0,
      -3
    ],
    "normal": [
      0,
      0,
      1
    ]
  },
  "catheter": {
    "tip_mm": [
      0,
      0,
      -1.5
    ],
    "direction": [
      0,
      0,
      1
    ]
  },
  "coils": [
    {
      "shape": "3d",
      "length_mm": 40,
      "loop_diameter_mm": 5,
      "primary_diameter_mm": 0.254,
      "elements": 80,
      "young_modulus_pa": 75000000000.0,
      "poisson_ratio": 0.39,
      "density_kg_per_m3": 21450,
      "rayleigh_mass_per_s": 0,
      "rayleigh_stiffness_s": 0.01,
      "loop_turn_deg": 137.5
    }
  ],
  "run": {
    "push_speed_mm_per_s": 20,
    "max_push_speed_mm_per_s": 50,
    "settle_time_s": 0.3,
    "max_sim_time_s": 10
  },
  "contact": {
    "enabled": true,
    "alarm_distance_mm": 0.05,
    "wall_friction": 0.3,
    "self_friction": 0.2,
    "tolerance": 0.001,
    "max_iterations": 500,
    "max_contacts": 800
  }
})json";
}

}  // namespace coilsim::server
