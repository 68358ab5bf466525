#include "server/batch.h"

#include <dirent.h>

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>

namespace coilsim::server {
namespace {

using nlohmann::json;

json FreeCase() {
  return json::parse(R"({
    "name": "t", "time_step_s": 0.001,
    "coils": [{"shape": "helical", "length_mm": 40, "loop_diameter_mm": 6, "elements": 80}],
    "run": {"push_speed_mm_per_s": 10, "settle_time_s": 0.2, "max_sim_time_s": 30}
  })");
}

// Runs `c` with the gesture `gesture` (JSON text); a gesture that does not parse fails the test.
json RunGesture(const Case& c, const char* gesture, const std::string& timeline_path = "") {
  BatchOptions options;
  options.timeline_path = timeline_path;
  options.has_gesture = true;
  std::string error;
  EXPECT_TRUE(ParseGesture(json::parse(gesture), &options.gesture, &error)) << error;
  return RunBatch(c, options);
}

TEST(CaseFile, ShippedCasesLoad) {
  DIR* dir = opendir(COILSIM_CASES_DIR);
  ASSERT_NE(dir, nullptr);
  int count = 0;
  while (dirent* e = readdir(dir)) {
    const std::string name = e->d_name;
    if (name.size() < 5 || name.substr(name.size() - 5) != ".json") continue;
    Case c;
    std::string error;
    EXPECT_TRUE(LoadCase(std::string(COILSIM_CASES_DIR) + "/" + name, &c, &error)) << error;
    ++count;
  }
  closedir(dir);
  EXPECT_GE(count, 2);
}

TEST(CaseFile, BuiltInPhantomIsTheShippedPhantomCase) {
  std::ifstream in(std::string(COILSIM_CASES_DIR) + "/phantom-sphere.json");
  ASSERT_TRUE(in);
  EXPECT_EQ(json::parse(in), json::parse(DefaultPhantomCaseJson()));
  Case c;
  std::string error;
  ASSERT_TRUE(ParseCase(json::parse(DefaultPhantomCaseJson()), ".", &c, &error)) << error;
  EXPECT_FALSE(c.wall_mesh.triangles.empty());
  EXPECT_TRUE(c.model.contact.enabled);
}

TEST(CaseFile, UnitsAreConvertedAtTheEdge) {
  Case c;
  std::string error;
  ASSERT_TRUE(ParseCase(FreeCase(), ".", &c, &error)) << error;
  EXPECT_DOUBLE_EQ(c.model.coils[0].spec.shape.length_m, 0.04);
  EXPECT_DOUBLE_EQ(c.model.coils[0].spec.shape.loop_diameter_m, 0.006);
  EXPECT_DOUBLE_EQ(c.run.push_speed_m_per_s, 0.01);
}

TEST(CaseFile, TheSolversAccelerationIsOffUnlessTheCaseTurnsItOn) {
  Case c;
  std::string error;
  ASSERT_TRUE(ParseCase(FreeCase(), ".", &c, &error)) << error;
  EXPECT_FALSE(c.model.contact.solver.accelerate);
  const json on = FreeCase().patch(json::parse(R"([{"op": "add", "path": "/contact", "value": {"accelerate": true}}])"));
  ASSERT_TRUE(ParseCase(on, ".", &c, &error)) << error;
  EXPECT_TRUE(c.model.contact.solver.accelerate);
}

// The focused rounds are on by default in the main solve (ContactParams: 8
// rounds), off in the projection passes, and a case can set either; so is
// the main solve's W in single precision.
TEST(CaseFile, TheSolverSettingsHaveTheirDefaultsUnlessTheCaseSetsThem) {
  Case c;
  std::string error;
  ASSERT_TRUE(ParseCase(FreeCase(), ".", &c, &error)) << error;
  EXPECT_EQ(c.model.contact.solver.focus_rounds, 8);
  EXPECT_EQ(c.model.contact.pass_focus_rounds, 0);
  EXPECT_TRUE(c.model.contact.single_precision_w);
  const json set = FreeCase().patch(json::parse(
      R"([{"op": "add", "path": "/contact", "value": {"focus_rounds": 0, "focus_size": 20, "focus_repeats": 2, "focus_budget": 4, "pass_focus_rounds": 8, "single_precision_w": false}}])"));
  ASSERT_TRUE(ParseCase(set, ".", &c, &error)) << error;
  EXPECT_FALSE(c.model.contact.single_precision_w);
  EXPECT_EQ(c.model.contact.solver.focus_rounds, 0);
  EXPECT_EQ(c.model.contact.pass_focus_rounds, 8);
  EXPECT_EQ(c.model.contact.solver.focus_size, 20);
  EXPECT_EQ(c.model.contact.solver.focus_repeats, 2);
  EXPECT_DOUBLE_EQ(c.model.contact.solver.focus_budget, 4.0);
}

// The catheter's shaft is no obstacle unless the case makes it one; its
// size and friction are read in mm and as a Coulomb mu.
TEST(CaseFile, TheCathetersShaftIsAnObstacleOnlyWhereTheCaseSaysSo) {
  Case c;
  std::string error;
  ASSERT_TRUE(ParseCase(FreeCase(), ".", &c, &error)) << error;
  EXPECT_FALSE(c.model.catheter_shaft.obstacle);
  EXPECT_DOUBLE_EQ(c.model.catheter_shaft.outer_radius_m, 0.285e-3);
  const json on = FreeCase().patch(json::parse(R"([
      {"op": "add", "path": "/catheter", "value": {"obstacle": true, "outer_diameter_mm": 0.7, "obstacle_length_mm": 4}},
      {"op": "add", "path": "/contact", "value": {"catheter_friction": 0.05}}])"));
  ASSERT_TRUE(ParseCase(on, ".", &c, &error)) << error;
  EXPECT_TRUE(c.model.catheter_shaft.obstacle);
  EXPECT_DOUBLE_EQ(c.model.catheter_shaft.outer_radius_m, 0.35e-3);
  EXPECT_DOUBLE_EQ(c.model.catheter_shaft.length_m, 4e-3);
  EXPECT_DOUBLE_EQ(c.model.contact.catheter_friction, 0.05);
}

TEST(CaseFile, BadCasesSayWhatIsWrong) {
  struct Bad {
    const char* patch;
    const char* mentions;
  };
  const Bad bad[] = {
      {R"([{"op": "remove", "path": "/coils"}])", "coils"},
      {R"([{"op": "replace", "path": "/coils/0/shape", "value": "spiral"}])", "shape"},
      {R"([{"op": "replace", "path": "/coils/0/length_mm", "value": -4}])", "length"},
      {R"([{"op": "replace", "path": "/coils/0/elements", "value": 10.5}])", "elements"},
      {R"([{"op": "replace", "path": "/time_step_s", "value": 0}])", "time_step_s"},
      {R"([{"op": "add", "path": "/wall", "value": {"kind": "mesh", "file": "w.stl", "units": "inch"}}])", "units"},
      {R"([{"op": "add", "path": "/catheter", "value": {"direction": [0, 0, 0]}}])", "direction"},
      {R"([{"op": "replace", "path": "/run/push_speed_mm_per_s", "value": 500}])", "push_speed"},
      {R"([{"op": "replace", "path": "/coils/0/elements", "value": 1e10}])", "elements"},
      {R"([{"op": "replace", "path": "/time_step_s", "value": 1e-300}])", "time_step_s"},
      {R"([{"op": "replace", "path": "/run/max_sim_time_s", "value": 1e9}])", "max_sim_time_s"},
      {R"([{"op": "add", "path": "/catheter", "value": {"direction": [1e200, 1e200, 0]}}])", "direction"},
      {R"([{"op": "add", "path": "/contact", "value": {"jam_substeps": 0}}])", "jam_substeps"},
      {R"([{"op": "add", "path": "/contact", "value": {"jam_substeps": 2.5}}])", "jam_substeps"},
      {R"([{"op": "add", "path": "/contact", "value": {"projection_stall_passes": 0}}])", "stall"},
      {R"([{"op": "add", "path": "/contact", "value": {"accelerate": "yes"}}])", "accelerate"},
      {R"([{"op": "add", "path": "/contact", "value": {"focus_rounds": -1}}])", "focus_rounds"},
      {R"([{"op": "add", "path": "/contact", "value": {"focus_size": 0}}])", "focus_size"},
      {R"([{"op": "add", "path": "/contact", "value": {"focus_budget": -2}}])", "focus_budget"},
      {R"([{"op": "add", "path": "/contact", "value": {"pass_focus_rounds": -1}}])", "pass_focus_rounds"},
      {R"([{"op": "add", "path": "/contact", "value": {"pass_focus_rounds": 101}}])", "pass_focus_rounds"},
      {R"([{"op": "add", "path": "/contact", "value": {"pass_focus_rounds": 1.5}}])", "pass_focus_rounds"},
      {R"([{"op": "add", "path": "/contact", "value": {"single_precision_w": 1}}])", "single_precision_w"},
      {R"([{"op": "add", "path": "/contact", "value": {"catheter_friction": -0.1}}])", "frictions"},
      {R"([{"op": "add", "path": "/catheter", "value": {"obstacle": "on"}}])", "obstacle"},
      {R"([{"op": "add", "path": "/catheter", "value": {"outer_diameter_mm": 0}}])", "outer_diameter_mm"},
      {R"([{"op": "add", "path": "/catheter", "value": {"outer_diameter_mm": 6}}])", "outer_diameter_mm"},
      {R"([{"op": "add", "path": "/catheter", "value": {"obstacle_length_mm": -1}}])", "obstacle_length_mm"},
      {R"([{"op": "add", "path": "/catheter", "value": {"obstacle": true, "outer_diameter_mm": 0.2}}])", "primary diameter"},
      {R"([{"op": "add", "path": "/catheter", "value": {"obstacle": true}}, {"op": "add", "path": "/contact", "value": {"enabled": false}}])", "contact.enabled"},
  };
  for (const Bad& b : bad) {
    const json j = FreeCase().patch(json::parse(b.patch));
    Case c;
    std::string error;
    EXPECT_FALSE(ParseCase(j, ".", &c, &error)) << b.patch;
    EXPECT_NE(error.find(b.mentions), std::string::npos) << error;
  }
}

TEST(Gesture, ParsesSortsAndRejectsUnknownKinds) {
  std::vector<TimedCommand> g;
  std::string error;
  ASSERT_TRUE(ParseGesture(json::parse(R"({"commands": [
      {"t_s": 2, "kind": "pull", "speed_mm_per_s": 5},
      {"t_s": 0, "kind": "push", "speed_mm_per_s": 10},
      {"t_s": 3, "kind": "rotate", "rate_deg_per_s": 180}]})"),
                           &g, &error))
      << error;
  ASSERT_EQ(g.size(), 3u);
  EXPECT_EQ(g[0].time_s, 0.0);
  EXPECT_DOUBLE_EQ(g[1].command.value_si, -0.005);
  EXPECT_DOUBLE_EQ(g[2].command.value_si, M_PI);
  EXPECT_FALSE(ParseGesture(json::parse(R"({"commands": [{"t_s": 0, "kind": "wiggle"}]})"), &g, &error));
  EXPECT_NE(error.find("wiggle"), std::string::npos);
  EXPECT_FALSE(ParseGesture(json::parse(R"({"commands": [{"t_s": -1, "kind": "pause"}]})"), &g, &error));
  EXPECT_FALSE(ParseGesture(json::parse(R"({"commands": [{"t_s": 0, "kind": 3}]})"), &g, &error));
  EXPECT_NE(error.find("kind"), std::string::npos);
}

// Feeding follows the commanded speeds exactly: 10 mm/s for 2 s, a 1 s
// pause, then 4 mm/s of pull for 1.5 s: 20 - 6 = 14 mm deployed.
TEST(Batch, DeployedLengthFollowsTheGesture) {
  Case c;
  std::string error;
  ASSERT_TRUE(ParseCase(FreeCase(), ".", &c, &error)) << error;
  const json r = RunGesture(c, R"({"commands": [
      {"t_s": 0, "kind": "push", "speed_mm_per_s": 10},
      {"t_s": 2, "kind": "pause"},
      {"t_s": 3, "kind": "resume"},
      {"t_s": 3, "kind": "pull", "speed_mm_per_s": 4},
      {"t_s": 4.5, "kind": "stop"}]})");
  EXPECT_EQ(r["status"], "ok");
  EXPECT_EQ(r["jammed_at_end_steps"], 0);
  EXPECT_NEAR(r["deployed_length_m"].get<double>(), 0.014, 1e-9);
  EXPECT_NEAR(r["sim_time_s"].get<double>(), 4.5 + 0.2, 1e-9);
  EXPECT_EQ(r["nodes_m"].size(), 81u);
}

TEST(Batch, DefaultPushDeploysAndSettlesIntoTheRestShape) {
  Case c;
  std::string error;
  ASSERT_TRUE(ParseCase(FreeCase(), ".", &c, &error)) << error;
  const json r = RunBatch(c, BatchOptions{});
  EXPECT_EQ(r["status"], "ok");
  EXPECT_NEAR(r["deployed_length_m"].get<double>(), 0.04, 1e-12);
  EXPECT_LT(r["rest_shape_rms_m"].get<double>(), 0.01 * 0.006);
  EXPECT_TRUE(r["max_wall_penetration_m"].is_null());
  for (const char* key : {"steps", "sim_time_s", "nodes_m", "step_time_ms", "contacts_max", "max_self_penetration_m",
                          "cesr", "cesr_2d", "packing_density", "neck_coverage", "status"}) {
    EXPECT_TRUE(r.contains(key)) << key;
  }
}

// A run that ends in a jam is not "ok", however long its gesture pushed:
// the status says so, with the coil and how much of it is out, and
// jammed_at_end_steps counts the jammed steps in a row at the end. Here
// every step jams (an overlap budget below zero), so nothing comes out.
TEST(Batch, ARunThatEndsJammedSaysSo) {
  Case c;
  std::string error;
  ASSERT_TRUE(ParseCase(FreeCase(), ".", &c, &error)) << error;
  ASSERT_TRUE(c.model.contact.enabled);
  c.model.contact.jam_overlap_m = -1.0;  // m: every step jams
  const json r = RunGesture(c, R"({"commands": [
      {"t_s": 0, "kind": "push", "speed_mm_per_s": 10},
      {"t_s": 0.1, "kind": "stop"}]})");
  const std::string status = r["status"].get<std::string>();
  EXPECT_EQ(status.rfind("ended jammed: the last ", 0), 0u) << status;
  EXPECT_NE(status.find("coil 1 of 1 deployed 0.0 of 40.0 mm"), std::string::npos) << status;
  EXPECT_GT(r["steps"].get<int64_t>(), 100);
  EXPECT_EQ(r["jammed_at_end_steps"], r["steps"]);
  EXPECT_EQ(r["jammed_steps"], r["steps"]);
  EXPECT_EQ(r["deployed_length_m"].get<double>(), 0.0);
}

// Detach only once fully deployed; reset puts the coil back in the catheter
// while simulated time goes on; a run cut by max_sim_time_s is not "ok".
TEST(Batch, DetachResetAndUnfinishedRuns) {
  json j = FreeCase();
  j["run"]["max_sim_time_s"] = 2.0;
  Case c;
  std::string error;
  ASSERT_TRUE(ParseCase(j, ".", &c, &error)) << error;
  const json r = RunGesture(c, R"({"commands": [
      {"t_s": 0, "kind": "push", "speed_mm_per_s": 10},
      {"t_s": 0.5, "kind": "detach"},
      {"t_s": 1.0, "kind": "reset"},
      {"t_s": 1.0, "kind": "push", "speed_mm_per_s": 10},
      {"t_s": 1.5, "kind": "stop"},
      {"t_s": 5.0, "kind": "pause"}]})");
  ASSERT_EQ(r["rejected_commands"].size(), 1u);
  EXPECT_NE(r["rejected_commands"][0].get<std::string>().find("fully deployed"), std::string::npos);
  EXPECT_NEAR(r["deployed_length_m"].get<double>(), 0.005, 1e-9);  // 0.5 s at 10 mm/s after the reset
  EXPECT_NEAR(r["sim_time_s"].get<double>(), 2.0, 1e-9);
  EXPECT_NE(r["status"].get<std::string>().find("max_sim_time_s"), std::string::npos);
}

// Steps that jam are taken again in sub-steps. A jam (an overlap above the
// 5 um tolerance left after the projection passes) comes where the free
// motion carries the coil far into what it rests on: in the five-coil
// embolization the second coil, pushed against the first, jams from about
// 8.7 s on at h = 1 ms (docs/BENCHMARKS.md). Whether and when such a
// chaotic run jams moves with round-off, so this test makes jams common
// instead: with one projection pass a step (60 by default) the sphere-3d
// deployment leaves more than 5 um in hundreds of steps of its first 3 s.
// Taken again in 10 sub-steps (ContactParams::jam_substeps), whose smaller
// motions one pass can hold, most of them go through, and no overlap above
// the jam tolerance is left.
TEST(Batch, JammedStepsAreTakenAgainInSubsteps) {
  Case c;
  std::string error;
  ASSERT_TRUE(LoadCase(std::string(COILSIM_CASES_DIR) + "/sphere-3d.json", &c, &error)) << error;
  c.model.contact.projection_passes = 1;
  c.run.max_sim_time_s = 3.0;
  const std::string timeline = ::testing::TempDir() + "coilsim_batch_substeps_" + std::to_string(getpid()) + ".csv";
  const json r = RunGesture(c, R"({"commands": [
      {"t_s": 0, "kind": "push", "speed_mm_per_s": 10},
      {"t_s": 3.0, "kind": "stop"}]})",
                            timeline);
  EXPECT_EQ(r["rejected_commands"].size(), 0u);
  const int64_t substepped = r["counters"]["substepped_steps"].get<int64_t>();
  const int64_t jammed = r["counters"]["jammed_steps"].get<int64_t>();
  EXPECT_GE(substepped, 20);
  EXPECT_LE(2 * jammed, substepped);  // most go through
  EXPECT_EQ(r["counters"]["recoveries"], 0);
  EXPECT_LT(r["max_wall_penetration_m"].get<double>(), 5e-6);
  EXPECT_LT(r["max_self_penetration_m"].get<double>(), 5e-6);
  // The counters of the contacts count each step once, as its timeline row
  // reports it: a failed attempt and the sub-steps are not added on their own.
  std::ifstream in(timeline);
  ASSERT_TRUE(in) << timeline;
  std::string line;
  ASSERT_TRUE(std::getline(in, line));
  std::vector<std::string> header;
  for (std::stringstream cells(line); std::getline(cells, line, ',');) header.push_back(line);
  auto column = [&](const std::string& name) {
    const auto at = std::find(header.begin(), header.end(), name);
    EXPECT_NE(at, header.end()) << name;
    return at - header.begin();
  };
  const auto sticking = column("sticking"), sliding = column("sliding"), substeps = column("substeps");
  int64_t stick = 0, slip = 0, rows_substepped = 0, rows = 0;
  while (std::getline(in, line)) {
    std::vector<std::string> cells;
    for (std::stringstream row(line); std::getline(row, line, ',');) cells.push_back(line);
    ASSERT_EQ(cells.size(), header.size());
    stick += std::stoll(cells[sticking]);
    slip += std::stoll(cells[sliding]);
    rows_substepped += std::stoll(cells[substeps]) > 0 ? 1 : 0;
    ++rows;
  }
  std::remove(timeline.c_str());
  EXPECT_EQ(rows, r["steps"].get<int64_t>());
  EXPECT_EQ(rows_substepped, substepped);
  EXPECT_EQ(r["stick_contact_steps"].get<int64_t>(), stick);
  EXPECT_EQ(r["slip_contact_steps"].get<int64_t>(), slip);
}

// A coil pushed into a closed 6 mm sphere meets the wall after about 4 mm
// (tip 1.5 mm below the centre, straight up): contacts appear and are solved.
TEST(Batch, SphereWallProducesContacts) {
  json j = FreeCase();
  j["wall"] = {{"kind", "sphere"}, {"inner_diameter_mm", 6}, {"subdivisions", 3}};
  j["catheter"] = {{"tip_mm", {0, 0, -1.5}}, {"direction", {0, 0, 1}}};
  j["coils"][0]["rayleigh_stiffness_s"] = 1e-2;
  j["run"]["max_sim_time_s"] = 0.5;
  Case c;
  std::string error;
  ASSERT_TRUE(ParseCase(j, ".", &c, &error)) << error;
  ASSERT_NE(c.model.wall, nullptr);
  EXPECT_EQ(c.model.wall->mesh().triangles.size(), 1280u);
  const json r = RunBatch(c, BatchOptions{});
  EXPECT_GT(r["contacts_max"].get<int>(), 0);
  EXPECT_TRUE(r["max_wall_penetration_m"].is_number());
  EXPECT_EQ(r["counters"]["recoveries"], 0);
}

// The tiny-model pipeline: a 30 mm helical coil (60 beams, loop 6 mm)
// deployed at 10 mm/s into a closed 6 mm sphere. Every node ends inside the
// sphere (radius 3 mm less the wire radius, plus what the compliant wall gave
// way), surfaces never overlap by more than 5 um (2 % of d) after a step,
// both stick and slip occur, every contact solve converges.
TEST(Batch, DeploymentIntoASphereStaysInside) {
  json j = FreeCase();
  j["coils"][0]["length_mm"] = 30;
  j["coils"][0]["elements"] = 60;
  j["coils"][0]["rayleigh_stiffness_s"] = 1e-2;
  j["wall"] = {{"kind", "sphere"}, {"inner_diameter_mm", 6}, {"elasticity_pa", 1e7}, {"falloff_mm", 0.5}};
  j["catheter"] = {{"tip_mm", {0, 0, -1.5}}, {"direction", {0, 0, 1}}};
  j["run"]["settle_time_s"] = 0.2;
  Case c;
  std::string error;
  ASSERT_TRUE(ParseCase(j, ".", &c, &error)) << error;
  const json r = RunBatch(c, BatchOptions{});
  ASSERT_EQ(r["status"], "ok") << r["status"];
  EXPECT_NEAR(r["deployed_length_m"].get<double>(), 0.03, 1e-12);
  EXPECT_GT(r["contacts_max"].get<int>(), 5);
  EXPECT_LT(r["max_wall_penetration_m"].get<double>(), 5e-6);
  EXPECT_LT(r["max_self_penetration_m"].get<double>(), 5e-6);
  EXPECT_GT(r["stick_contact_steps"].get<int64_t>(), 0);
  EXPECT_GT(r["slip_contact_steps"].get<int64_t>(), 0);
  EXPECT_EQ(r["counters"]["non_finite_states"], 0);
  const double limit = 3e-3 - 0.127e-3 + r["max_wall_indentation_m"].get<double>() + 5e-6;
  int outside = 0;
  for (const auto& x : r["nodes_m"]) {
    const double radius = std::sqrt(x[0].get<double>() * x[0].get<double>() + x[1].get<double>() * x[1].get<double>() +
                                    x[2].get<double>() * x[2].get<double>());
    // Nodes still in the catheter lie on its axis below the tip, outside the sac.
    if (x[2].get<double>() < -1.5e-3 - 1e-9) continue;
    if (radius > limit) ++outside;
  }
  EXPECT_EQ(outside, 0);
}

TEST(CaseFile, EllipsoidWallLoads) {
  json j = FreeCase();
  j["wall"] = {{"kind", "ellipsoid"}, {"inner_axes_mm", {5, 6, 8}}, {"center_mm", {1, 0, -2}}, {"subdivisions", 3}};
  Case c;
  std::string error;
  ASSERT_TRUE(ParseCase(j, ".", &c, &error)) << error;
  EXPECT_EQ(c.wall.kind, WallKind::kEllipsoid);
  EXPECT_DOUBLE_EQ(c.wall.inner_axes_m.x(), 5e-3);
  EXPECT_DOUBLE_EQ(c.wall.inner_axes_m.y(), 6e-3);
  EXPECT_DOUBLE_EQ(c.wall.inner_axes_m.z(), 8e-3);
  EXPECT_DOUBLE_EQ(c.wall.center_m.z(), -2e-3);
  EXPECT_EQ(c.wall_mesh.triangles.size(), 20u * 64u);
  ASSERT_NE(c.model.wall, nullptr);
  double z_min = 1.0, z_max = -1.0;
  for (const physics::Vec3& v : c.wall_mesh.vertices_m) {
    z_min = std::min(z_min, v.z());
    z_max = std::max(z_max, v.z());
  }
  EXPECT_NEAR(z_min, -6e-3, 1e-15);  // the poles of the long axis
  EXPECT_NEAR(z_max, 2e-3, 1e-15);
  j["wall"].erase("subdivisions");
  ASSERT_TRUE(ParseCase(j, ".", &c, &error)) << error;
  EXPECT_EQ(c.wall.subdivisions, 4);  // the default, as for the sphere
}

TEST(CaseFile, BadEllipsoidWallsSayWhatIsWrong) {
  struct Bad {
    json wall;
    const char* mentions;
  };
  const Bad bad[] = {
      {{{"kind", "ellipsoid"}}, "case.wall.inner_axes_mm is required"},
      {{{"kind", "ellipsoid"}, {"inner_axes_mm", {5, -5, 8}}}, "inner_axes_mm must be three positive"},
      {{{"kind", "ellipsoid"}, {"inner_axes_mm", {5, 0, 8}}}, "inner_axes_mm must be three positive"},
      {{{"kind", "ellipsoid"}, {"inner_axes_mm", {5, 8}}}, "inner_axes_mm must be an array of 3 numbers"},
      {{{"kind", "ellipsoid"}, {"inner_axes_mm", {5, "5", 8}}}, "inner_axes_mm must be an array of 3 numbers"},
      {{{"kind", "ellipsoid"}, {"inner_axes_mm", 5}}, "inner_axes_mm must be an array of 3 numbers"},
      {{{"kind", "ellipsoid"}, {"inner_axes_mm", {5, 5, 8}}, {"subdivisions", 0}}, "subdivisions must be 1..7"},
      {{{"kind", "ellipsoid"}, {"inner_axes_mm", {5, 5, 8}}, {"center_mm", {0, 0}}}, "center_mm"},
      {{{"kind", "ellipsoid"}, {"inner_diameter_mm", 5}}, "inner_axes_mm is required"},
      {{{"kind", "ellipse"}, {"inner_axes_mm", {5, 5, 8}}}, "\"ellipsoid\""},
  };
  for (const Bad& b : bad) {
    json j = FreeCase();
    j["wall"] = b.wall;
    Case c;
    std::string error;
    EXPECT_FALSE(ParseCase(j, ".", &c, &error)) << b.wall.dump();
    EXPECT_NE(error.find(b.mentions), std::string::npos) << error;
  }
  // Non-finite axes (a JSON file cannot hold them: the parser rejects 1e999,
  // but a json value built in code can).
  for (const double bad_axis : {HUGE_VAL, std::nan("")}) {
    json j = FreeCase();
    j["wall"] = {{"kind", "ellipsoid"}, {"inner_axes_mm", {5.0, 5.0, bad_axis}}};
    Case c;
    std::string error;
    EXPECT_FALSE(ParseCase(j, ".", &c, &error));
    EXPECT_NE(error.find("inner_axes_mm must be finite"), std::string::npos) << error;
  }
}

// The ellipsoid Table 1 cases (docs/metrics.md) are the sphere5 cases in
// another sac: the same coil, run and contact settings; only the name, the
// description, the wall, the neck plane (at the bottom pole) and the catheter
// tip differ, and the tip starts inside the sac.
TEST(CaseFile, EllipsoidCasesAreTheSphere5CasesInAnotherSac) {
  for (const char* coil : {"3d", "helical"}) {
    const std::string dir = COILSIM_CASES_DIR;
    json sphere, ellipsoid;
    std::string error;
    ASSERT_TRUE(ReadJsonFile(dir + "/sphere5-" + coil + ".json", "case file", &sphere, &error)) << error;
    ASSERT_TRUE(ReadJsonFile(dir + "/ellipsoid-" + coil + ".json", "case file", &ellipsoid, &error)) << error;
    for (const char* key : {"name", "description", "wall", "neck"}) {
      sphere.erase(key);
      ellipsoid.erase(key);
    }
    sphere["catheter"].erase("tip_mm");
    const json tip_mm = ellipsoid["catheter"]["tip_mm"];
    ellipsoid["catheter"].erase("tip_mm");
    EXPECT_EQ(sphere, ellipsoid) << coil << ": " << json::diff(sphere, ellipsoid).dump();

    Case c;
    ASSERT_TRUE(LoadCase(dir + "/ellipsoid-" + coil + ".json", &c, &error)) << error;
    ASSERT_EQ(c.wall.kind, WallKind::kEllipsoid);
    const physics::Vec3 u = (c.tip.tip_position_m - c.wall.center_m).cwiseQuotient(0.5 * c.wall.inner_axes_m);
    EXPECT_LT(u.squaredNorm(), 1.0) << coil << ": the catheter tip must start inside the sac";
    EXPECT_EQ(tip_mm.size(), 3u);
    // The neck plane touches the bottom pole of the long axis (z), normal into the sac.
    EXPECT_NEAR(c.neck.point_m.z(), c.wall.center_m.z() - 0.5 * c.wall.inner_axes_m.z(), 1e-15);
    EXPECT_NEAR(c.neck.normal.z(), 1.0, 1e-15);
  }
}

TEST(CaseFile, BadWallsAreRejected) {
  json j = FreeCase();
  j["wall"] = {{"kind", "mesh"}, {"file", "/nonexistent/wall.stl"}, {"units", "mm"}};
  Case c;
  std::string error;
  EXPECT_FALSE(ParseCase(j, ".", &c, &error));
  EXPECT_NE(error.find("wall.stl"), std::string::npos) << error;
  j["wall"] = {{"kind", "sidewall"}, {"sac_diameter_mm", 6}, {"neck_diameter_mm", 9}};
  EXPECT_FALSE(ParseCase(j, ".", &c, &error));
}

}  // namespace
}  // namespace coilsim::server
