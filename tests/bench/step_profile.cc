// coilsim_step_profile: deploys a case's first coil to a length at a set-up
// speed, then times a number of steps at the case's push speed and prints the
// median / p90 / max step time with the mean contact count, Gauss-Seidel sweeps
// and projection passes. A tool for profiling the contact step (run it under
// `perf record`, with COILSIM_PROFILE_NO_SURVEY=1 to leave out the O(N^2)
// penetration survey after each step); `make bench` uses the Google Benchmark
// executables.
//   coilsim_step_profile CASE.json DEPLOYED_MM [STEPS] [SETUP_SPEED_MM_PER_S]
// Environment: COILSIM_PROFILE_COIL (which coil of the sequence is timed),
// COILSIM_PROFILE_COMPLIANCE (how the timed steps form W), both below.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "physics/collision.h"
#include "physics/step.h"
#include "server/case_file.h"

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: coilsim_step_profile CASE.json DEPLOYED_MM [STEPS] [SETUP_SPEED_MM_PER_S]\n");
    return 2;
  }
  coilsim::server::Case c;
  std::string error;
  if (!coilsim::server::LoadCase(argv[1], &c, &error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 2;
  }
  const double length_m = 1e-3 * std::atof(argv[2]);
  const int steps = argc > 3 ? std::atoi(argv[3]) : 200;
  const double setup_speed_m_per_s = 1e-3 * (argc > 4 ? std::atof(argv[4]) : 50.0);
  coilsim::physics::SimData data;
  if (!coilsim::physics::MakeSimData(c.model, c.tip, &data, &error)) {
    std::fprintf(stderr, "%s\n", error.c_str());
    return 2;
  }
  coilsim::physics::StepInput input;
  input.tip_pose = c.tip;
  input.push_speed_m_per_s = setup_speed_m_per_s;
  const auto t0 = std::chrono::steady_clock::now();
  int setup_steps = 0;
  // COILSIM_PROFILE_COIL=k: the coils before k of the case's sequence are
  // deployed in full first, left 0.3 s, detached and the next loaded (as
  // server/gestures/embolize-5.json does), and coil k is the one timed.
  const char* profile_coil = std::getenv("COILSIM_PROFILE_COIL");
  const int coil = profile_coil != nullptr ? std::atoi(profile_coil) : 0;
  for (int k = 0; k < coil && k + 1 < static_cast<int>(c.model.coils.size()); ++k) {
    input.push_speed_m_per_s = setup_speed_m_per_s;
    while (data.catheter.deployed_length_m < c.model.coils[k].length_m - 1e-9) {
      coilsim::physics::Step(c.model, input, &data);
      ++setup_steps;
    }
    input.push_speed_m_per_s = 0.0;
    for (int i = 0; i < static_cast<int>(0.3 / c.model.time_step_s); ++i) coilsim::physics::Step(c.model, input, &data);
    data.coils[data.active_coil].detached = true;
    for (int i = 0; i < static_cast<int>(0.1 / c.model.time_step_s); ++i) coilsim::physics::Step(c.model, input, &data);
    coilsim::physics::LoadCoil(c.model, k + 1, &data);
  }
  input.push_speed_m_per_s = setup_speed_m_per_s;
  while (data.catheter.deployed_length_m < length_m) {
    coilsim::physics::Step(c.model, input, &data);
    ++setup_steps;
  }
  const double setup_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  input.push_speed_m_per_s = c.run.push_speed_m_per_s;
  // COILSIM_PROFILE_COMPLIANCE=whole|parts: how the timed steps form W
  // (ContactParams::compliance_form; the set-up steps keep the case's), for
  // an A/B from the same state.
  if (const char* form = std::getenv("COILSIM_PROFILE_COMPLIANCE")) {
    const std::string f = form;
    c.model.contact.compliance_form = f == "whole"   ? coilsim::physics::ComplianceForm::kWhole
                                      : f == "parts" ? coilsim::physics::ComplianceForm::kByParts
                                                     : coilsim::physics::ComplianceForm::kAuto;
  }
  std::vector<double> times_ms;
  double contacts = 0, sweeps = 0, passes = 0, wall_pen = 0, self_pen = 0;
  int not_converged = 0, capped = 0;
  coilsim::physics::StepTimings sum;
  const char* no_survey = std::getenv("COILSIM_PROFILE_NO_SURVEY");
  const bool survey_each_step = no_survey == nullptr || std::string(no_survey) != "1";
  for (int k = 0; k < steps; ++k) {
    const auto a = std::chrono::steady_clock::now();
    coilsim::physics::Step(c.model, input, &data);
    times_ms.push_back(1e3 * std::chrono::duration<double>(std::chrono::steady_clock::now() - a).count());
    const auto& t = data.timings;
    sum.free_motion_s += t.free_motion_s;
    sum.detection_s += t.detection_s;
    sum.compliance_s += t.compliance_s;
    sum.solve_s += t.solve_s;
    sum.correction_s += t.correction_s;
    sum.passes_s += t.passes_s;
    const auto& s = data.contact_stats;
    contacts += s.count;
    sweeps += s.iterations;
    passes += s.projection_passes;
    if (survey_each_step) {
      const coilsim::physics::PenetrationSurvey survey = coilsim::physics::SurveyPenetration(c.model, &data);
      wall_pen = std::max(wall_pen, survey.max_wall_penetration_m);
      self_pen = std::max(self_pen, survey.max_self_penetration_m);
    }
    if (s.projection_passes >= c.model.contact.projection_passes) ++capped;
    if (s.count > 0 && s.solver_status != coilsim::physics::ContactSolverStatus::kConverged) ++not_converged;
  }
  std::vector<double> sorted = times_ms;
  std::sort(sorted.begin(), sorted.end());
  auto pct = [&](double p) { return sorted[std::min(sorted.size() - 1, static_cast<size_t>(p * sorted.size()))]; };
  std::printf("setup %d steps in %.1f s; %d steps at %.1f mm deployed: median %.3f ms, p90 %.3f, p99 %.3f, max %.3f; "
              "contacts %.1f, sweeps %.1f, passes %.2f, not converged %d, passes capped %d, wall/self pen %.2f/%.2f um\n",
              setup_steps, setup_s, steps, 1e3 * data.catheter.deployed_length_m, pct(0.5), pct(0.9), pct(0.99),
              sorted.back(), contacts / steps, sweeps / steps, passes / steps, not_converged, capped, 1e6 * wall_pen,
              1e6 * self_pen);
  std::printf("mean per step (ms): free motion %.3f, detection %.3f, compliance %.3f, solve %.3f, correction %.3f, "
              "passes %.3f\n",
              1e3 * sum.free_motion_s / steps, 1e3 * sum.detection_s / steps, 1e3 * sum.compliance_s / steps,
              1e3 * sum.solve_s / steps, 1e3 * sum.correction_s / steps, 1e3 * sum.passes_s / steps);
  return 0;
}
