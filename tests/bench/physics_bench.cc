// Benchmarks of the coil mechanics (run with `make bench`; never a timed test).
#include <benchmark/benchmark.h>

#include "physics/step.h"

namespace coilsim::physics {
namespace {

SimModel MakeModel(RestShapeKind kind, int elements, double length_m) {
  SimModel model;
  CoilSpec spec;
  spec.shape.kind = kind;
  spec.shape.length_m = length_m;
  spec.shape.loop_diameter_m = 6e-3;
  spec.shape.element_count = elements;
  CoilModel coil;
  std::string error;
  if (!BuildCoilModel(spec, &coil, &error)) std::abort();
  model.coils.push_back(coil);
  model.contact.enabled = false;  // free motion alone
  return model;
}

// One free-motion step (catheter advance + assembly + block-tridiagonal
// solve + line-search check) of a coil half pushed out at 10 mm/s.
void BM_FreeMotionStep(benchmark::State& state) {
  const int elements = static_cast<int>(state.range(0));
  const SimModel model = MakeModel(RestShapeKind::kHelical, elements, 0.1 * elements / 200.0);
  SimData data;
  std::string error;
  if (!MakeSimData(model, CatheterPose{}, &data, &error)) std::abort();
  StepInput input;
  input.push_speed_m_per_s = 0.01;
  while (data.catheter.deployed_length_m < 0.5 * model.coils[0].length_m) Step(model, input, &data);
  for (auto _ : state) {
    Step(model, input, &data);
    benchmark::DoNotOptimize(data.coils[0].pose.x_m.data());
  }
  state.counters["line_searches"] = static_cast<double>(data.counters.line_searches);
}
BENCHMARK(BM_FreeMotionStep)->Arg(200)->Arg(1000)->Unit(benchmark::kMicrosecond);

// The linear solve alone: factorisation and solve of the 6x6-block tridiagonal matrix.
void BM_BlockTridiagonalSolve(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  BlockTridiagonal a;
  a.Resize(n);
  for (int i = 0; i < n; ++i) {
    a.diag(i) = 10.0 * Mat6::Identity();
    if (i + 1 < n) a.upper(i) = -Mat6::Identity();
  }
  Eigen::VectorXd b = Eigen::VectorXd::Ones(6 * n);
  for (auto _ : state) {
    a.Factorize();
    Eigen::VectorXd x = b;
    a.Solve(&x);
    benchmark::DoNotOptimize(x.data());
  }
}
BENCHMARK(BM_BlockTridiagonalSolve)->Arg(201)->Arg(1001)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace coilsim::physics

BENCHMARK_MAIN();
