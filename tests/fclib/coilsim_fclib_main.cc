// coilsim-fclib FILE.hdf5 [--tol 1e-8] [--max-iter N] [--solution OUT.json] [--accelerate | --focus]
//
// Solves one FCLIB problem (local or global) with the contact solver and
// prints one JSON object: contacts, iterations, residual, converged, time_s
// (time_s: wall time of the solve alone, excluding reading and, for a global
// problem, the condensation W = H^T M^-1 H). With --solution, also writes
// {"r": [...], "u": [...]} (flat, [n, t, s] per contact) and, for a global
// problem, "v" = M^-1 (H r + f).
// Exit status: 0 converged, 1 not converged, 2 usage or file error.
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "physics/contact.h"
#include "physics/contact_solver.h"
#include "tests/fclib/fclib_problem.h"

namespace {

constexpr int kDefaultMaxIterations = 100000;

void PrintUsage(std::ostream& out) {
  out << "usage: coilsim-fclib FILE.hdf5 [--tol T] [--max-iter N] [--solution OUT.json] [--accelerate | --focus]\n"
         "  --tol T            natural-map residual to reach (default 1e-8)\n"
         "  --max-iter N       Gauss-Seidel sweeps at most (default "
      << kDefaultMaxIterations
      << ")\n"
         "  --solution OUT     write r, u (and v for a global problem) as JSON\n"
         "  --accelerate       accelerated sweeps (NNCG; default: plain Gauss-Seidel)\n"
         "  --focus            sweeps with the coil's focused rounds (8 rounds of the 10 contacts that\n"
         "                     changed most, within twice the sweep's column updates)\n"
         "prints {contacts, iterations, residual, converged, time_s}; exit 0 converged, 1 not, 2 error\n";
}

bool ParseDouble(const std::string& text, double* value) {
  if (text.empty()) return false;
  char* end = nullptr;
  *value = std::strtod(text.c_str(), &end);
  return end == text.c_str() + text.size() && std::isfinite(*value);
}

bool ParseInt(const std::string& text, int* value) {
  if (text.empty()) return false;
  char* end = nullptr;
  const long parsed = std::strtol(text.c_str(), &end, 10);
  if (end != text.c_str() + text.size() || parsed < 1 || parsed > 2000000000L) return false;
  *value = static_cast<int>(parsed);
  return true;
}

std::vector<double> ToVector(const Eigen::VectorXd& v) { return std::vector<double>(v.data(), v.data() + v.size()); }

int UsageError(const std::string& message) {
  std::cerr << "coilsim-fclib: " << message << "\n";
  PrintUsage(std::cerr);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  std::string file, solution_path;
  coilsim::physics::ContactSolverParams params;
  params.tolerance = 1e-8;
  params.max_iterations = kDefaultMaxIterations;
  for (int k = 1; k < argc; ++k) {
    const std::string arg = argv[k];
    if (arg == "-h" || arg == "--help") {
      PrintUsage(std::cout);
      return 0;
    }
    if (arg == "--accelerate") {
      params.accelerate = true;
      continue;
    }
    if (arg == "--focus") {
      params.focus_rounds = coilsim::physics::ContactParams{}.solver.focus_rounds;
      continue;
    }
    if (arg == "--tol" || arg == "--max-iter" || arg == "--solution") {
      if (k + 1 >= argc) return UsageError(arg + " needs a value");
      const std::string value = argv[++k];
      if (arg == "--tol") {
        if (!ParseDouble(value, &params.tolerance) || !(params.tolerance > 0.0)) {
          return UsageError("--tol wants a positive number, got '" + value + "'");
        }
      } else if (arg == "--max-iter") {
        if (!ParseInt(value, &params.max_iterations)) {
          return UsageError("--max-iter wants a positive integer, got '" + value + "'");
        }
      } else {
        solution_path = value;
      }
    } else if (!arg.empty() && arg[0] == '-') {
      return UsageError("unknown option " + arg);
    } else if (file.empty()) {
      file = arg;
    } else {
      return UsageError("more than one input file");
    }
  }
  if (file.empty()) return UsageError("no input file");
  if (params.accelerate && params.focus_rounds > 0) return UsageError("--accelerate and --focus are exclusive");

  coilsim::fclib::FclibProblem problem;
  std::string error;
  if (!coilsim::fclib::ReadFclibProblem(file, &problem, &error)) {
    std::cerr << "coilsim-fclib: " << error << "\n";
    return 2;
  }

  Eigen::VectorXd r = Eigen::VectorXd::Zero(3 * problem.local.contact_count);
  Eigen::VectorXd u;
  const auto start = std::chrono::steady_clock::now();
  const coilsim::physics::ContactSolverStats stats = coilsim::physics::SolveContacts(problem.local, params, &r, &u);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const bool converged = stats.status == coilsim::physics::ContactSolverStatus::kConverged;

  nlohmann::ordered_json summary;
  summary["contacts"] = problem.local.contact_count;
  summary["iterations"] = stats.iterations;
  summary["residual"] = stats.residual;  // null when non-finite
  summary["converged"] = converged;
  summary["time_s"] = seconds;
  std::cout << summary.dump() << std::endl;

  if (!solution_path.empty()) {
    nlohmann::ordered_json solution;
    solution["r"] = ToVector(r);
    solution["u"] = ToVector(u);
    if (problem.kind == coilsim::fclib::ProblemKind::kGlobal) solution["v"] = ToVector(problem.GlobalVelocity(r));
    std::ofstream out(solution_path);
    out << solution.dump() << "\n";
    out.close();
    if (!out) {
      std::cerr << "coilsim-fclib: cannot write " << solution_path << "\n";
      return 2;
    }
  }
  return converged ? 0 : 1;
}
