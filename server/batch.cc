#include "server/batch.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <sys/stat.h>

#include "physics/collision.h"
#include "physics/shape_compare.h"
#include "physics/step.h"
#include "segmentation/mesh_io.h"

namespace coilsim::server {
namespace {

using nlohmann::json;

double Percentile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

// Free nodes of the active coil that escaped the lumen: outside the wall mesh
// (winding number below 1/2) with no wall near either of their segments (a
// node pressed into the compliant wall is outside the undeformed mesh, by the
// wall's indentation, and is measured by the penetration survey instead).
int NodesEscaped(const physics::SimModel& model, physics::SimData* data) {
  const physics::CoilData& coil = data->coils[data->active_coil];
  const int elements = static_cast<int>(coil.pose.x_m.size()) - 1;
  int escaped = 0;
  for (int i = 0; i <= elements; ++i) {
    if (coil.held[i] || physics::WindingNumber(model.wall->mesh(), coil.pose.x_m[i]) >= 0.5) continue;
    const bool near_wall = (i > 0 && std::isfinite(physics::WallGap(model, data, i - 1, 1 << 16))) ||
                           (i < elements && std::isfinite(physics::WallGap(model, data, i, 1 << 16)));
    if (!near_wall) ++escaped;
  }
  return escaped;
}
constexpr int64_t kInsideCheckEvery = 100;  // steps between checks (each costs O(nodes x triangles))

// The per-step timeline (docs/case-format.md, "Timeline").
constexpr const char* kTimelineHeader =
    "step,sim_time_s,deployed_length_m,contacts,wall_contacts,self_contacts,iterations,residual,"
    "projection_passes,sticking,sliding,step_time_ms,max_wall_penetration_m,max_self_penetration_m,"
    "worst_wall_element,free_motion_ms,detection_ms,compliance_ms,solve_ms,correction_ms,passes_ms,active_coil,"
    "obstacle_contacts,overlap_after_passes_m,status,substeps,w_columns\n";

void WriteTimelineRow(std::FILE* out, const physics::SimData& data, double step_ms) {
  const physics::ContactStepStats& cs = data.contact_stats;
  const physics::StepTimings& t = data.timings;
  std::fprintf(out, "%lld,%.6f,%.9g,%d,%d,%d,%d,%.3g,%d,%d,%d,%.4f,%.4g,%.4g,%d,%.4f,%.4f,%.4f,%.4f,%.4f,%.4f,%d,%d,%.4g,%s,%d,%d\n",
               static_cast<long long>(data.step), data.time_s, data.catheter.deployed_length_m, cs.count, cs.wall,
               cs.self + cs.obstacle, cs.iterations, cs.residual, cs.projection_passes, cs.sticking, cs.sliding,
               step_ms, cs.max_wall_penetration_m, cs.max_self_penetration_m, cs.worst_wall_element,
               1e3 * t.free_motion_s, 1e3 * t.detection_s, 1e3 * t.compliance_s, 1e3 * t.solve_s,
               1e3 * t.correction_s, 1e3 * t.passes_s, data.active_coil, cs.obstacle, cs.max_overlap_after_passes_m,
               StepStatusName(data.stats.status), data.stats.substeps, cs.w_columns);
}

}  // namespace

json RunBatch(const Case& c, const BatchOptions& options) {
  json result;
  result["case"] = c.name;
  physics::SimData data;
  std::string error;
  if (!physics::MakeSimData(c.model, c.tip, &data, &error)) {
    result["status"] = "invalid case: " + error;
    return result;
  }
  Controls controls = InitialControls(c.tip);
  if (!options.has_gesture) controls.input.push_speed_m_per_s = c.run.push_speed_m_per_s;

  const double h = c.model.time_step_s;
  const double last_command_s = options.gesture.empty() ? 0.0 : options.gesture.back().time_s;
  size_t next = 0;
  double settle_from_s = -1.0;  // when the run starts settling
  bool finished = false;        // settled to the end before max_sim_time_s
  int64_t jammed_at_end = 0;    // jammed steps in a row up to the last step taken (pauses take none)
  std::vector<double> step_ms;
  step_ms.reserve(static_cast<size_t>(std::min(c.run.max_sim_time_s / h + 1.0, 1e7)));
  std::vector<std::string> rejected;
  int contacts_max = 0, max_iterations = 0, nodes_escaped_max = 0;
  double max_wall_penetration = 0.0, max_self_penetration = 0.0, max_indentation = 0.0, max_residual = 0.0;
  double max_catheter_penetration = 0.0;
  int catheter_contacts_max = 0;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> timeline(nullptr, &std::fclose);
  if (!options.timeline_path.empty()) {
    timeline.reset(std::fopen(options.timeline_path.c_str(), "w"));
    if (!timeline) {
      result["status"] = "cannot write the timeline " + options.timeline_path;
      return result;
    }
    std::fputs(kTimelineHeader, timeline.get());
  }
  const auto wall_start = std::chrono::steady_clock::now();

  while (data.time_s < c.run.max_sim_time_s - 0.5 * h) {
    while (next < options.gesture.size() && options.gesture[next].time_s <= data.time_s + 0.5 * h) {
      std::string why;
      if (!ApplyControl(c.model, c.tip, options.gesture[next].command, &controls, &data, &why)) {
        rejected.push_back("t=" + std::to_string(options.gesture[next].time_s) + " s: " + why);
      }
      ++next;
    }
    const physics::CoilModel& coil = c.model.coils[data.active_coil];
    if (settle_from_s < 0.0) {
      const bool deployed = data.catheter.deployed_length_m >= coil.length_m - 1e-12;
      const bool gesture_done = next >= options.gesture.size() && data.time_s + 0.5 * h >= last_command_s;
      if (options.has_gesture ? gesture_done : deployed) settle_from_s = data.time_s;
    }
    if (settle_from_s >= 0.0 && data.time_s >= settle_from_s + c.run.settle_time_s - 0.5 * h) {
      finished = true;
      break;
    }
    if (controls.paused) {
      ++data.step;  // simulated time goes on, the coil does not move
      data.time_s = static_cast<double>(data.step) * h;
      continue;
    }
    AdvanceControls(c.run.tip_limits, h, &controls);
    const auto t0 = std::chrono::steady_clock::now();
    physics::Step(c.model, controls.input, &data);
    jammed_at_end = data.stats.status == physics::StepStatus::kJammed ? jammed_at_end + 1 : 0;
    const auto t1 = std::chrono::steady_clock::now();
    step_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    // Penetrations are measured on the corrected geometry at every step, over
    // every segment and pair, contact or not (not part of the timed step).
    physics::ContactStepStats& cs = data.contact_stats;
    if (c.model.contact.enabled) {
      const physics::PenetrationSurvey survey = physics::SurveyPenetration(c.model, &data);
      cs.max_wall_penetration_m = survey.max_wall_penetration_m;
      cs.max_self_penetration_m = survey.max_self_penetration_m;
      cs.max_catheter_penetration_m = survey.max_catheter_penetration_m;
      cs.worst_wall_element = survey.worst_wall_element;
    }
    if (c.model.wall && (data.step % kInsideCheckEvery == 0)) {
      nodes_escaped_max = std::max(nodes_escaped_max, NodesEscaped(c.model, &data));
    }
    if (timeline) WriteTimelineRow(timeline.get(), data, step_ms.back());
    contacts_max = std::max(contacts_max, cs.count);
    max_wall_penetration = std::max(max_wall_penetration, cs.max_wall_penetration_m);
    max_self_penetration = std::max(max_self_penetration, cs.max_self_penetration_m);
    max_catheter_penetration = std::max(max_catheter_penetration, cs.max_catheter_penetration_m);
    catheter_contacts_max = std::max(catheter_contacts_max, cs.catheter);
    max_indentation = std::max(max_indentation, cs.max_wall_indentation_m);
    max_iterations = std::max(max_iterations, cs.iterations);
    if (cs.count > 0) max_residual = std::max(max_residual, cs.residual);
  }
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  const bool timeline_failed = timeline && (std::fflush(timeline.get()) != 0 || std::ferror(timeline.get()));

  if (c.model.wall) nodes_escaped_max = std::max(nodes_escaped_max, NodesEscaped(c.model, &data));
  const physics::CoilModel& coil = c.model.coils[data.active_coil];
  const physics::CoilData& state = data.coils[data.active_coil];
  json nodes = json::array();
  for (const auto& x : state.pose.x_m) nodes.push_back({x.x(), x.y(), x.z()});
  result["steps"] = data.step;
  result["sim_time_s"] = data.time_s;
  result["wall_time_s"] = wall_s;
  result["real_time_factor"] = wall_s > 0.0 ? data.time_s / wall_s : 0.0;
  result["active_coil"] = data.active_coil;
  result["coil_length_m"] = coil.length_m;
  result["deployed_length_m"] = data.catheter.deployed_length_m;
  result["nodes_m"] = nodes;
  result["step_time_ms"] = {{"median", Percentile(step_ms, 0.5)},
                            {"p90", Percentile(step_ms, 0.9)},
                            {"p99", Percentile(step_ms, 0.99)},
                            {"max", step_ms.empty() ? 0.0 : *std::max_element(step_ms.begin(), step_ms.end())}};
  result["rest_shape_rms_m"] = physics::RigidAlignedRms(coil.rest_positions_m, state.pose.x_m);
  const bool contacts = c.model.contact.enabled;
  result["contacts_max"] = contacts_max;
  result["max_wall_penetration_m"] = contacts && c.model.wall ? json(max_wall_penetration) : json(nullptr);
  result["max_self_penetration_m"] = contacts ? json(max_self_penetration) : json(nullptr);
  // Against the catheter's shaft, where it is an obstacle (case.catheter.obstacle).
  const bool shaft = contacts && c.model.catheter_shaft.obstacle;
  result["max_catheter_penetration_m"] = shaft ? json(max_catheter_penetration) : json(nullptr);
  result["catheter_contacts_max"] = shaft ? json(catheter_contacts_max) : json(nullptr);
  result["nodes_escaped_max"] = c.model.wall ? json(nodes_escaped_max) : json(nullptr);
  result["max_wall_indentation_m"] = contacts && c.model.wall ? json(max_indentation) : json(nullptr);
  result["contact_solver"] = {{"max_iterations", max_iterations},
                              {"max_residual", max_residual},
                              {"not_converged_steps", data.counters.contact_not_converged},
                              {"overflow_steps", data.counters.contact_overflows}};
  result["stick_contact_steps"] = data.counters.stick_contact_steps;
  // Steps that stopped because the coil could not move on without an overlap,
  // even in sub-steps (physics::StepStatus::kJammed); the run goes on, the
  // feed held briefly.
  result["jammed_steps"] = data.counters.jammed_steps;
  // Of them, those in a row up to the end: the run ended in a jam (the coil
  // stuck where it was, however long the gesture went on pushing).
  result["jammed_at_end_steps"] = jammed_at_end;
  result["slip_contact_steps"] = data.counters.slip_contact_steps;
  AddMetrics(c, data, options.metrics, &result);  // cesr, cesr_2d, packing_density, neck_coverage (docs/metrics.md)
  result["counters"] = {{"recoveries", data.counters.recoveries},
                        {"factorization_failures", data.counters.factorization_failures},
                        {"non_finite_states", data.counters.non_finite_states},
                        {"jammed_steps", data.counters.jammed_steps},
                        {"substepped_steps", data.counters.substepped_steps},
                        {"line_searches", data.counters.line_searches},
                        {"rejected_passes", data.counters.rejected_passes}};
  result["rejected_commands"] = rejected;
  if (timeline_failed) {
    result["status"] = "writing the timeline " + options.timeline_path + " failed";
  } else if (data.counters.recoveries > 0) {
    result["status"] = "recovered: " + std::to_string(data.counters.recoveries) +
                       " steps failed and were undone (see counters)";
  } else if (!finished) {
    result["status"] = "stopped at max_sim_time_s before the run finished";
  } else if (jammed_at_end >= physics::FeedHoldSteps(c.model)) {
    // Jammed through at least the feed's hold after a jam, up to the end.
    char what[160];
    std::snprintf(what, sizeof what, "ended jammed: the last %lld steps jammed, coil %d of %zu deployed %.1f of %.1f mm",
                  static_cast<long long>(jammed_at_end), data.active_coil + 1, c.model.coils.size(),
                  1e3 * data.catheter.deployed_length_m, 1e3 * coil.length_m);
    result["status"] = what;
  } else {
    result["status"] = "ok";
  }
  return result;
}

bool ExportFinalState(const Case& c, const json& result, const std::string& dir, std::string* error) {
  ::mkdir(dir.c_str(), 0755);
  const std::string coil_path = dir + "/coil.vtk";
  std::ofstream out(coil_path);
  if (!out || !result.contains("nodes_m")) {
    *error = "cannot write " + coil_path;
    return false;
  }
  const json& nodes = result["nodes_m"];
  out << "# vtk DataFile Version 3.0\ncoilsim final coil (mm)\nASCII\nDATASET POLYDATA\nPOINTS " << nodes.size()
      << " double\n";
  for (const auto& x : nodes) out << 1e3 * x[0].get<double>() << " " << 1e3 * x[1].get<double>() << " " << 1e3 * x[2].get<double>() << "\n";
  out << "LINES 1 " << nodes.size() + 1 << "\n" << nodes.size();
  for (size_t i = 0; i < nodes.size(); ++i) out << " " << i;
  out << "\n";
  if (!out) {
    *error = "writing " + coil_path + " failed";
    return false;
  }
  if (c.wall_mesh.triangles.empty()) return true;
  segmentation::TriMesh mesh;
  mesh.vertices_m.resize(static_cast<Eigen::Index>(c.wall_mesh.vertices_m.size()), 3);
  for (size_t i = 0; i < c.wall_mesh.vertices_m.size(); ++i) mesh.vertices_m.row(i) = c.wall_mesh.vertices_m[i].transpose();
  mesh.triangles.resize(static_cast<Eigen::Index>(c.wall_mesh.triangles.size()), 3);
  for (size_t f = 0; f < c.wall_mesh.triangles.size(); ++f) mesh.triangles.row(f) = c.wall_mesh.triangles[f].transpose();
  return segmentation::WriteMesh(dir + "/wall.vtp", mesh, 1e-3, error);
}

}  // namespace coilsim::server
