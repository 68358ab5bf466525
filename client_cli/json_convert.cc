#include "json_convert.h"

#include "names.h"

namespace coilsim::cli {
namespace {

using nlohmann::json;

json ToJson(const msg::Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }
json ToJson(const msg::Quat& q) { return json::array({q.w(), q.x(), q.y(), q.z()}); }
json ToJson(const msg::Pose& pose) {
  return {{"position", ToJson(pose.position())}, {"orientation_wxyz", ToJson(pose.orientation())}};
}

}  // namespace

json ToJson(const msg::CoilState& state) {
  return {
      {"topic", "state"},
      {"session", state.session()},
      {"step", state.step()},
      {"sim_time_s", state.sim_time_s()},
      {"coil_index", state.coil_index()},
      {"node_count", state.node_positions().size()},
      {"deployed_length_m", state.deployed_length_m()},
      {"coil_length_m", state.coil_length_m()},
      {"contact_count", state.contact_count()},
      {"solver_iterations", state.solver_iterations()},
      {"solver_residual", state.solver_residual()},
      {"step_wall_time_s", state.step_wall_time_s()},
      {"paused", state.paused()},
  };
}

json ToJson(const msg::Scene& scene) {
  json coils = json::array();
  for (const auto& coil : scene.coils()) {
    coils.push_back({
        {"shape", CoilShapeName(coil.shape())},
        {"length_m", coil.length_m()},
        {"primary_diameter_m", coil.primary_diameter_m()},
        {"loop_diameter_m", coil.loop_diameter_m()},
        {"element_count", coil.element_count()},
    });
  }
  return {
      {"topic", "scene"},
      {"session", scene.session()},
      {"case_name", scene.case_name()},
      {"vertex_count", scene.wall_vertices().size()},
      {"triangle_count", scene.wall_triangles().size()},
      {"coil_count", scene.coils().size()},
      {"coils", coils},
      {"neck_point_m", ToJson(scene.neck_point())},
      {"neck_normal", ToJson(scene.neck_normal())},
      {"catheter_tip", ToJson(scene.catheter_tip())},
      {"time_step_s", scene.time_step_s()},
  };
}

json ToJson(const msg::Metrics& metrics) {
  return {
      {"topic", "metrics"},
      {"session", metrics.session()},
      {"step", metrics.step()},
      {"sim_time_s", metrics.sim_time_s()},
      {"cesr", metrics.cesr()},
      {"cesr_2d", metrics.cesr_2d()},
      {"packing_density", metrics.packing_density()},
      {"neck_coverage", metrics.neck_coverage()},
      {"real_time_factor", metrics.real_time_factor()},
      {"step_time_median_s", metrics.step_time_median_s()},
      {"step_time_max_s", metrics.step_time_max_s()},
      {"overruns", metrics.overruns()},
  };
}

json ToJson(const msg::Event& event) {
  return {
      {"topic", "event"},
      {"session", event.session()},
      {"client_id", event.client_id()},
      {"sequence_number", event.sequence_number()},
      {"accepted", event.accepted()},
      {"reason", EventReasonName(event.reason())},
      {"text", event.text()},
      {"step", event.step()},
      {"sim_time_s", event.sim_time_s()},
  };
}

json ToJson(const msg::Command& command) {
  return {
      {"topic", "command"},
      {"session", command.session()},
      {"client_id", command.client_id()},
      {"sequence_number", command.sequence_number()},
      {"kind", CommandKindName(command.kind())},
      {"value", command.value()},
      {"tip_pose", ToJson(command.tip_pose())},
  };
}

}  // namespace coilsim::cli
