// Step time against the number of active contacts: the sphere case (100 mm
// helical coil, closed 6 mm sphere) deployed to a given length, then timed
// while the push goes on. Run with `make bench`.
//   BM_SphereStep       the shipped sphere-helical case (200 beams, 10 mm/s): 0 to ~200 contacts;
//   BM_DenseSphereStep  the same coil cut into 500 beams (0.2 mm segments), deployed at the
//                       case's maximum speed (50 mm/s) and timed at 10 mm/s: ~200 to ~500 contacts
//                       (one coil of 200 beams never holds 500; several coils would).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <fstream>
#include <map>
#include <memory>
#include <utility>

#include <nlohmann/json.hpp>

#include "physics/contact_solver.h"
#include "physics/step.h"
#include "server/case_file.h"

namespace coilsim {
namespace {

struct Deployed {
  server::Case c;
  physics::SimData data;
  physics::StepInput input;
};

// The sphere-helical case with `elements` beams (contact storage to match).
server::Case SphereCase(int elements) {
  std::ifstream in(std::string(COILSIM_CASES_DIR) + "/sphere-helical.json");
  nlohmann::json json = nlohmann::json::parse(in);
  json["coils"][0]["elements"] = elements;
  json["contact"]["max_contacts"] = std::max(800, 3 * elements);
  server::Case c;
  std::string error;
  if (!server::ParseCase(json, COILSIM_CASES_DIR, &c, &error)) std::abort();
  return c;
}

// One deployment per beam count, shared by the benchmarks in the order they
// run (increasing lengths): pushed on at `setup_speed_mm_per_s` to the
// requested length, then timed at the case's speed.
Deployed& DeployedTo(int elements, double length_mm, double setup_speed_mm_per_s) {
  static std::map<int, std::unique_ptr<Deployed>> cache;
  auto& slot = cache[elements];
  if (!slot) {
    slot = std::make_unique<Deployed>();
    slot->c = SphereCase(elements);
    std::string error;
    if (!physics::MakeSimData(slot->c.model, slot->c.tip, &slot->data, &error)) std::abort();
    slot->input.tip_pose = slot->c.tip;
  }
  slot->input.push_speed_m_per_s = 1e-3 * setup_speed_mm_per_s;
  while (slot->data.catheter.deployed_length_m < 1e-3 * length_mm) physics::Step(slot->c.model, slot->input, &slot->data);
  slot->input.push_speed_m_per_s = slot->c.run.push_speed_m_per_s;
  return *slot;
}

void TimeSteps(benchmark::State& state, Deployed& d) {
  double contacts = 0.0;
  int64_t steps = 0;
  for (auto _ : state) {
    physics::Step(d.c.model, d.input, &d.data);
    contacts += d.data.contact_stats.count;
    ++steps;
  }
  state.counters["contacts"] = steps > 0 ? contacts / static_cast<double>(steps) : 0.0;
  state.counters["deployed_mm"] = 1e3 * d.data.catheter.deployed_length_m;
}

void BM_SphereStep(benchmark::State& state) {
  TimeSteps(state, DeployedTo(200, static_cast<double>(state.range(0)), 10.0));
}
BENCHMARK(BM_SphereStep)->Arg(3)->Arg(15)->Arg(40)->Arg(80)->Unit(benchmark::kMillisecond)->Iterations(50);

void BM_DenseSphereStep(benchmark::State& state) {
  TimeSteps(state, DeployedTo(500, static_cast<double>(state.range(0)), 50.0));
}
BENCHMARK(BM_DenseSphereStep)->Arg(50)->Arg(85)->Unit(benchmark::kMillisecond)->Iterations(20);

// The frictional Gauss-Seidel solve alone (physics/contact_solver.h) on the
// W, q and mu of one main solve of the sphere case at 80 mm (the state
// BM_SphereStep/80 left; one more step taken with W formed whole and no
// passes, so that the step's storage holds them, scaled as the solver sees
// them), from a cold start (the step warm-starts it from the last step's
// forces, and takes fewer sweeps). The time a sweep costs is the time over
// the sweeps it reports. Argument: 0 the default (sweeps with focused
// rounds), 1 accelerated (NNCG), 2 plain sweeps alone, on the same W.
void BM_GaussSeidel(benchmark::State& state) {
  struct Problem {
    physics::ContactSolverParams solver;
    Eigen::MatrixXd w;
    Eigen::VectorXd q, mu;
  };
  // Formed once: every run of this benchmark (each argument, each of Google
  // Benchmark's calls) sees the same W.
  static const Problem problem = [] {
    Deployed& d = DeployedTo(200, 80.0, 10.0);
    physics::SimModel model = d.c.model;
    model.contact.projection_passes = 0;
    model.contact.compliance_form = physics::ComplianceForm::kWhole;
    physics::Step(model, d.input, &d.data);
    const int m = static_cast<int>(d.data.contacts.size());
    const double length_scale = model.coils[d.data.active_coil].spec.primary_diameter_m;
    return Problem{model.contact.solver, d.data.contact_w.topLeftCorner(3 * m, 3 * m),
                   d.data.contact_q.head(3 * m) / length_scale, d.data.contact_mu.head(m)};
  }();
  const Eigen::MatrixXd& w = problem.w;
  const Eigen::VectorXd& q = problem.q;
  const Eigen::VectorXd& mu = problem.mu;
  const int m = static_cast<int>(mu.size());
  Eigen::VectorXd r(3 * m), u(3 * m);
  physics::ContactSolverParams params = problem.solver;
  params.accelerate = state.range(0) == 1;
  if (state.range(0) == 2) params.focus_rounds = 0;
  int sweeps = 0;
  for (auto _ : state) {
    r.setZero();
    sweeps = physics::SolveContacts(w, q, mu, params, r, u).iterations;
    benchmark::DoNotOptimize(r.data());
  }
  state.counters["contacts"] = m;
  state.counters["sweeps"] = sweeps;
}
BENCHMARK(BM_GaussSeidel)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace coilsim

BENCHMARK_MAIN();
