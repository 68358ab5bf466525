#pragma once
// Case files (JSON, docs/case-format.md): the wall, neck, catheter tip, coil
// sequence, time step and run settings of one simulation. Millimetres and
// degrees exist only here, in keys named with their unit; everything past
// LoadCase is SI.
#include <optional>
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "physics/sim.h"
#include "server/gesture.h"

namespace coilsim::server {

enum class WallKind { kNone, kSphere, kEllipsoid, kSidewall, kMesh };

struct WallSpec {
  WallKind kind = WallKind::kNone;
  double inner_diameter_m = 0.0;                       // m, sphere
  physics::Vec3 inner_axes_m = physics::Vec3::Zero();  // m, ellipsoid: inner diameters along x, y, z of W
  physics::Vec3 center_m = physics::Vec3::Zero();      // m, sphere / ellipsoid centre in W
  int subdivisions = 4;                                // 1, sphere / ellipsoid: icosphere levels (20 * 4^s triangles)
  double vessel_radius_m = 2e-3;                       // m, sidewall: parent vessel radius
  double vessel_length_m = 20e-3;                      // m, sidewall: parent vessel length (along x)
  double sac_diameter_m = 6e-3;                        // m, sidewall: sac diameter
  double neck_diameter_m = 4e-3;                       // m, sidewall: neck length along the vessel
  std::string mesh_path;                               // mesh file (kind mesh)
  double mesh_unit_m = 1e-3;                           // m per file unit
  physics::WallCompliance compliance;
};

struct NeckPlane {
  physics::Vec3 point_m = physics::Vec3::Zero();   // m, in W
  physics::Vec3 normal = physics::Vec3::UnitZ();   // 1, into the sac
};

struct RunSettings {
  double push_speed_m_per_s = 0.01;  // m/s, default push when there is no gesture
  double settle_time_s = 1.0;        // s, simulated after the last command / full deployment
  double max_sim_time_s = 120.0;     // s, hard stop
  TipLimits tip_limits;              // how fast the catheter tip follows commanded poses
  double tip_margin_m = 0.01;        // m, a commanded tip may lie this far outside the wall's bounding box
};

struct Case {
  std::string name;
  std::string description;
  WallSpec wall;
  physics::WallMesh wall_mesh;  // the built wall (empty for free space)
  NeckPlane neck;
  physics::CatheterPose tip;
  physics::SimModel model;
  RunSettings run;
};

// Parses a case; on failure returns false and says which key is wrong.
bool ParseCase(const nlohmann::json& json, const std::string& base_dir, Case* out, std::string* error);
// With `json` and `base_dir`, also returns the case as read and the absolute
// folder its relative paths are relative to (for the live server's session log).
bool LoadCase(const std::string& path, Case* out, std::string* error, nlohmann::json* json = nullptr,
              std::string* base_dir = nullptr);

// Reads a JSON file; `what` names it in the error ("case file", "gesture file", ...).
bool ReadJsonFile(const std::string& path, const std::string& what, nlohmann::json* out, std::string* error);

// The built-in default case of batch runs (a free-space helical coil).
const char* DefaultCaseJson();
// The built-in phantom of the live server (a 3D coil into a closed 6 mm
// sphere); also shipped as server/cases/phantom-sphere.json.
const char* DefaultPhantomCaseJson();

// Tip pose whose local z axis is `direction` (a unit vector), at `position_m`.
physics::CatheterPose TipPose(const physics::Vec3& position_m, const physics::Vec3& direction);

}  // namespace coilsim::server
