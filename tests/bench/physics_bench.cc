// Benchmarks of the coil mechanics (run with `make bench`; never a timed test).
#include <benchmark/benchmark.h>

#include "physics/contact_compliance.h"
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

// The coil's compliance in contact space for m contacts spread along a
// 201-node chain (two nodes each, frame rows [n t s]): W = H C H^T from the
// factors (physics/contact_compliance.h, what the step does), against the
// way it was computed before, X = C H^T by a block-tridiagonal solve of the
// 3m columns and then W = H X. Same W (tests/physics/contact_compliance_test.cc).
struct ComplianceFixture {
  BlockTridiagonal a;
  std::vector<Eigen::Matrix3d> frames;
  std::vector<int> element;
  std::vector<double> xi;
  int m = 0;
  ComplianceFixture(int nodes, int contacts) : m(contacts) {
    a.Resize(nodes);
    for (int i = 0; i < nodes; ++i) {
      a.diag(i) = 10.0 * Mat6::Identity();
      if (i + 1 < nodes) a.upper(i) = -Mat6::Identity() + 0.1 * Mat6::Ones();
    }
    if (!a.Factorize()) std::abort();
    for (int c = 0; c < contacts; ++c) {
      element.push_back((c * 7919) % (nodes - 1));  // spread, out of order
      xi.push_back(0.25 + 0.5 * (c % 2));
      frames.push_back(Eigen::Matrix3d::Identity());
    }
  }
};

void BM_ContactCompliance(benchmark::State& state) {
  ComplianceFixture f(201, static_cast<int>(state.range(0)));
  ContactSpaceCompliance compliance;
  compliance.Resize(201, f.m);
  Eigen::MatrixXd w(3 * f.m, 3 * f.m);
  for (auto _ : state) {
    compliance.Update(f.a);
    compliance.ClearEntries();
    for (int c = 0; c < f.m; ++c) {
      compliance.AddEntry(c, f.element[c], 1.0 - f.xi[c]);
      compliance.AddEntry(c, f.element[c] + 1, f.xi[c]);
    }
    compliance.Compute(f.a, 3, f.frames, f.m, w);
    benchmark::DoNotOptimize(w.data());
  }
}
BENCHMARK(BM_ContactCompliance)->Arg(50)->Arg(200)->Arg(500)->Unit(benchmark::kMicrosecond);

void BM_ContactComplianceByColumns(benchmark::State& state) {
  ComplianceFixture f(201, static_cast<int>(state.range(0)));
  Eigen::MatrixXd x(6 * 201, 3 * f.m);
  Eigen::MatrixXd w(3 * f.m, 3 * f.m);
  for (auto _ : state) {
    x.setZero();
    for (int c = 0; c < f.m; ++c) {
      x.block<3, 3>(6 * f.element[c], 3 * c) += (1.0 - f.xi[c]) * f.frames[c].transpose();
      x.block<3, 3>(6 * f.element[c] + 6, 3 * c) += f.xi[c] * f.frames[c].transpose();
    }
    f.a.SolveColumns(x);
    for (int c = 0; c < f.m; ++c) {
      for (int b = 0; b < f.m; ++b) {
        w.block<3, 3>(3 * c, 3 * b) = (1.0 - f.xi[c]) * f.frames[c] * x.block<3, 3>(6 * f.element[c], 3 * b) +
                                      f.xi[c] * f.frames[c] * x.block<3, 3>(6 * f.element[c] + 6, 3 * b);
      }
    }
    benchmark::DoNotOptimize(w.data());
  }
}
BENCHMARK(BM_ContactComplianceByColumns)->Arg(50)->Arg(200)->Arg(500)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace coilsim::physics

BENCHMARK_MAIN();
