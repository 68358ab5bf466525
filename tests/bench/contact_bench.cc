// Step time against the number of active contacts: the built-in sphere case
// (100 mm helical coil, 200 beams, closed 6 mm sphere) deployed at 10 mm/s to
// a given length, then timed while the push goes on. Run with `make bench`.
#include <benchmark/benchmark.h>

#include <map>
#include <memory>

#include <nlohmann/json.hpp>

#include "physics/step.h"
#include "server/case_file.h"

namespace coilsim {
namespace {

struct Deployed {
  server::Case c;
  physics::SimData data;
  physics::StepInput input;
};

// One deployment per length, shared by the repetitions.
Deployed& DeployedTo(double length_mm) {
  static std::map<double, std::unique_ptr<Deployed>> cache;
  auto& slot = cache[length_mm];
  if (!slot) {
    slot = std::make_unique<Deployed>();
    std::string error;
    if (!server::LoadCase(std::string(COILSIM_CASES_DIR) + "/sphere-helical.json", &slot->c, &error)) std::abort();
    if (!physics::MakeSimData(slot->c.model, slot->c.tip, &slot->data, &error)) std::abort();
    slot->input.tip_pose = slot->c.tip;
    slot->input.push_speed_m_per_s = slot->c.run.push_speed_m_per_s;
    while (slot->data.catheter.deployed_length_m < 1e-3 * length_mm) physics::Step(slot->c.model, slot->input, &slot->data);
  }
  return *slot;
}

void BM_SphereStep(benchmark::State& state) {
  Deployed& d = DeployedTo(static_cast<double>(state.range(0)));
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
BENCHMARK(BM_SphereStep)->Arg(3)->Arg(15)->Arg(40)->Arg(80)->Unit(benchmark::kMillisecond)->Iterations(50);

}  // namespace
}  // namespace coilsim

BENCHMARK_MAIN();
