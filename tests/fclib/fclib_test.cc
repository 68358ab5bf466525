// The contact solver on the FCLIB problems of ../shared/data/fclib (see
// ../shared/data/README.md), with plain sweeps and with the coil's focused
// rounds: each must reach the natural-map residual 1e-8, recomputed here
// independently of the solver, and its answer must satisfy
// the Signorini and Coulomb conditions. The files' /solution and /guesses are
// not used (they are no reference). Also: the reader's error messages.
#include "tests/fclib/fclib_problem.h"

#include <gtest/gtest.h>
#include <hdf5.h>

#include <Eigen/Eigenvalues>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>

#include "physics/contact.h"
#include "physics/contact_solver.h"

namespace coilsim::fclib {
namespace {

namespace fs = std::filesystem;

constexpr double kTolerance = 1e-8;
constexpr int kMaxIterations = 100000;

// ---- Independent natural map (not the solver's code) -----------------------

// Projection onto {|x_T| <= mu x_n}: inside, polar cone (to the apex), or
// onto the boundary ray in the plane of e_n and x_T.
Eigen::Vector3d ConeProjection(const Eigen::Vector3d& x, double mu) {
  const double xn = x[0];
  const double xt = std::hypot(x[1], x[2]);
  if (xt <= mu * xn) return x;
  if (mu * xt <= -xn) return Eigen::Vector3d::Zero();
  const double rn = (xn + mu * xt) / (1.0 + mu * mu);
  if (xt == 0.0) return Eigen::Vector3d(rn, 0.0, 0.0);  // only when mu == 0 and xn > 0
  return Eigen::Vector3d(rn, mu * rn * x[1] / xt, mu * rn * x[2] / xt);
}

// Per-contact natural-map error ||r_a - P_K(r_a - (u_a + mu |u_T| e_n))|| and
// the normalised total ||.|| / (1 + ||q||).
double OwnNaturalMap(const physics::LocalContactProblem& p, const Eigen::VectorXd& r, const Eigen::VectorXd& u,
                     Eigen::VectorXd* per_contact) {
  per_contact->resize(p.contact_count);
  double sum = 0.0;
  for (int a = 0; a < p.contact_count; ++a) {
    const Eigen::Vector3d ra = r.segment<3>(3 * a);
    Eigen::Vector3d ua = u.segment<3>(3 * a);
    ua[0] += p.mu[a] * std::hypot(ua[1], ua[2]);
    const double e = (ra - ConeProjection(ra - ua, p.mu[a])).norm();
    (*per_contact)[a] = e;
    sum += e * e;
  }
  return std::sqrt(sum) / (1.0 + p.q.norm());
}

// ---- The shared problems ----------------------------------------------------

struct FclibCase {
  const char* file;
  ProblemKind kind;
  int contacts;
};

void PrintTo(const FclibCase& c, std::ostream* os) { *os << c.file; }

std::string Scientific(double x) {
  std::ostringstream out;
  out.precision(6);
  out << x;
  return out.str();
}

std::string CaseName(const testing::TestParamInfo<FclibCase>& info) {
  std::string name = info.param.file;
  name = name.substr(0, name.find(".hdf5"));
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return name;
}

void PrintProperties(const FclibProblem& problem) {
  const auto& p = problem.local;
  const Eigen::MatrixXd& w = p.w;
  const double asym = (w - w.transpose()).norm() / w.norm();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (w + w.transpose()), Eigen::EigenvaluesOnly);
  const double lmin = eig.eigenvalues().minCoeff(), lmax = eig.eigenvalues().maxCoeff();
  int closing = 0;
  for (int a = 0; a < p.contact_count; ++a) closing += p.q[3 * a] < 0.0 ? 1 : 0;
  std::ostringstream out;
  out << "[ problem  ] " << (problem.kind == ProblemKind::kLocal ? "local" : "global") << " '" << problem.title
      << "': " << p.contact_count << " contacts, mu in [" << p.mu.minCoeff() << ", " << p.mu.maxCoeff()
      << "], ||q|| " << p.q.norm() << ", q_n < 0 at " << closing << " contacts; W: ||W-W^T||/||W|| " << asym
      << ", eig(sym W) in [" << lmin << ", " << lmax << "]";
  const double eps = 1e-12 * std::max(std::abs(lmax), std::abs(lmin));
  const int singular = static_cast<int>((eig.eigenvalues().array().abs() <= eps).count());
  if (singular > 0) {
    out << " (" << singular << " of " << w.rows() << " eigenvalues ~0: only semi-definite)";
  } else {
    out << ", cond " << lmax / lmin;
  }
  if (problem.kind == ProblemKind::kGlobal) {
    out << "; M " << problem.m.rows() << " dofs, ||M-M^T||/||M|| "
        << (problem.m - problem.m.transpose()).norm() / problem.m.norm();
  }
  if (!problem.notes.empty()) out << "; reader: " << problem.notes;
  std::cout << out.str() << std::endl;
}

class FclibFileTest : public testing::TestWithParam<FclibCase> {};

TEST_P(FclibFileTest, SolvesToNaturalMapToleranceWithSignoriniCoulombAnswer) {
  const std::string dir = COILSIM_FCLIB_DIR;
  if (!fs::is_directory(dir)) GTEST_SKIP() << "shared FCLIB folder absent: " << dir;
  const std::string path = dir + "/" + GetParam().file;
  if (!fs::exists(path)) GTEST_SKIP() << "FCLIB file absent: " << path;

  FclibProblem problem;
  std::string error;
  ASSERT_TRUE(ReadFclibProblem(path, &problem, &error)) << error;
  ASSERT_EQ(problem.kind, GetParam().kind);
  const physics::LocalContactProblem& p = problem.local;
  ASSERT_EQ(p.contact_count, GetParam().contacts);
  ASSERT_EQ(p.w.rows(), 3 * p.contact_count);
  ASSERT_EQ(p.w.cols(), 3 * p.contact_count);
  ASSERT_EQ(p.q.size(), 3 * p.contact_count);
  ASSERT_EQ(p.mu.size(), p.contact_count);
  PrintProperties(problem);

  // Plain sweeps, and sweeps with the coil's focused rounds (ContactParams).
  for (const bool focused : {false, true}) {
    SCOPED_TRACE(focused ? "focused rounds" : "plain sweeps");
    physics::ContactSolverParams params;
    params.tolerance = kTolerance;
    params.max_iterations = kMaxIterations;
    if (focused) params.focus_rounds = physics::ContactParams{}.solver.focus_rounds;
    Eigen::VectorXd r = Eigen::VectorXd::Zero(3 * p.contact_count), u;
    const auto start = std::chrono::steady_clock::now();
    const physics::ContactSolverStats stats = physics::SolveContacts(p, params, &r, &u);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cout << "[ solve    ] " << GetParam().file << (focused ? " (focused)" : " (plain)") << ": " << stats.iterations << " sweeps, residual "
              << stats.residual << ", " << seconds << " s, stick " << stats.sticking << " slide " << stats.sliding
              << " open " << stats.open << std::endl;
    const std::string suffix = focused ? "_focused" : "";
    RecordProperty("iterations" + suffix, stats.iterations);
    RecordProperty("residual" + suffix, Scientific(stats.residual));
    RecordProperty("time_s" + suffix, Scientific(seconds));

    ASSERT_EQ(stats.status, physics::ContactSolverStatus::kConverged)
        << stats.iterations << " sweeps, residual " << stats.residual;
    ASSERT_EQ(r.size(), 3 * p.contact_count);
    ASSERT_TRUE(r.allFinite());

    // u recomputed from r (the solver's u must agree).
    const Eigen::VectorXd u_check = p.w * r + p.q;
    const double scale = 1.0 + p.q.norm();
    ASSERT_EQ(u.size(), u_check.size());
    EXPECT_LE((u - u_check).norm(), 1e-10 * (scale + p.w.norm() * r.norm())) << "solver's u is not W r + q";

    Eigen::VectorXd errors;
    const double residual = OwnNaturalMap(p, r, u_check, &errors);
    EXPECT_LE(residual, kTolerance);
    EXPECT_NEAR(residual, physics::NaturalMapResidual(p, r, u_check), 1e-12);

    double r_scale = 0.0;
    for (int a = 0; a < p.contact_count; ++a) r_scale = std::max(r_scale, r.segment<3>(3 * a).norm());
    const double rounding = 1e-14 * (r_scale + scale);
    int slipping = 0, sliding_checked = 0;
    for (int a = 0; a < p.contact_count; ++a) {
      const double mu = p.mu[a];
      const double rn = r[3 * a], un = u_check[3 * a];
      const Eigen::Vector2d rt = r.segment<2>(3 * a + 1), ut = u_check.segment<2>(3 * a + 1);
      const double rt_norm = rt.norm(), ut_norm = ut.norm();
      EXPECT_GE(rn, -1e-10 * r_scale) << "contact " << a;
      EXPECT_LE(rt_norm, mu * rn * (1.0 + 1e-8) + 1e-14 * r_scale) << "contact " << a << " outside the cone";
      EXPECT_GE(un, -kTolerance * scale) << "contact " << a << " interpenetrates";
      EXPECT_LE(std::abs(rn * un), kTolerance * scale * r_scale) << "contact " << a << " not complementary";
      const double e = errors[a] + rounding;
      // A contact that slips (|u_T| beyond its natural-map error) has r on the
      // cone's boundary (within e) and r_T opposite to u_T: with the error e,
      // sin(angle(r_T, -u_T)) <= e (1/|u_T| + 1/|r_T|).
      if (rn > 1e-8 * r_scale && ut_norm > e) {
        ++slipping;
        EXPECT_LE((mu * rn - rt_norm) / std::sqrt(1.0 + mu * mu), e) << "slipping contact " << a << " inside the cone";
        const double bound = rt_norm > 0.0 ? e * (1.0 / ut_norm + 1.0 / rt_norm) : INFINITY;
        if (bound < 0.5) {
          ++sliding_checked;
          const double cross = rt[0] * ut[1] - rt[1] * ut[0];
          EXPECT_LT(rt.dot(ut), 0.0) << "contact " << a << ": r_T not opposite u_T";
          EXPECT_LE(std::abs(cross) / (rt_norm * ut_norm), bound) << "contact " << a << ": r_T not anti-parallel to u_T";
        }
      }
    }
    std::cout << "[ checks   ] residual (own) " << residual << ", " << slipping << " contacts slip (|u_T| > their error), anti-parallel r_T/u_T checked on " << sliding_checked
              << " (angle bound < 0.5)" << std::endl;

    if (problem.kind == ProblemKind::kGlobal) {
      // The condensation undone: M v = H r + f and u = H^T v + w.
      const Eigen::VectorXd v = problem.GlobalVelocity(r);
      const Eigen::VectorXd rhs = problem.h * r + problem.f;
      EXPECT_LE((problem.m * v - rhs).norm(), 1e-10 * (rhs.norm() + 1.0));
      EXPECT_LE((problem.h.transpose() * v + problem.w - u_check).norm(), 1e-10 * (u_check.norm() + scale));
    }
  }
}

INSTANTIATE_TEST_SUITE_P(SharedData, FclibFileTest,
                         testing::Values(FclibCase{"LMGC_100_PR_PerioBox-i00361-60-03000.hdf5", ProblemKind::kLocal, 60},
                                         FclibCase{"Capsules-i125-1213.hdf5", ProblemKind::kLocal, 286},
                                         FclibCase{"Box_Stacks-i0122-82-5.hdf5", ProblemKind::kGlobal, 82},
                                         FclibCase{"CubeH8.hdf5", ProblemKind::kGlobal, 1}),
                         CaseName);

// ---- Errors -----------------------------------------------------------------

// Under the test's own process id: ctest runs each test in a process of its
// own, two at a time, and two tests writing one path would read each
// other's output.
std::string TempPath(const std::string& name) {
  return (fs::path(testing::TempDir()) / ("coilsim_fclib_test_" + std::to_string(getpid()) + "_" + name)).string();
}

void WriteInt(hid_t file, const char* path, int value) {
  const hsize_t dim = 1;
  const hid_t space = H5Screate_simple(1, &dim, nullptr);
  const hid_t dataset = H5Dcreate2(file, path, H5T_NATIVE_INT, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  H5Dwrite(dataset, H5T_NATIVE_INT, H5S_ALL, H5S_ALL, H5P_DEFAULT, &value);
  H5Dclose(dataset);
  H5Sclose(space);
}

void MakeGroup(hid_t file, const char* path) { H5Gclose(H5Gcreate2(file, path, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT)); }

TEST(FclibReader, MissingFileGivesClearError) {
  FclibProblem problem;
  std::string error;
  EXPECT_FALSE(ReadFclibProblem("/nonexistent/dir/problem.hdf5", &problem, &error));
  EXPECT_NE(error.find("file not found"), std::string::npos) << error;
}

TEST(FclibReader, GarbageFileGivesClearError) {
  const std::string path = TempPath("garbage.hdf5");
  std::ofstream(path) << "this is not an HDF5 file\n" << std::string(1000, 'x');
  FclibProblem problem;
  std::string error;
  EXPECT_FALSE(ReadFclibProblem(path, &problem, &error));
  EXPECT_NE(error.find("not an HDF5 file"), std::string::npos) << error;
  std::remove(path.c_str());
}

TEST(FclibReader, Hdf5WithoutFclibGroupsGivesClearError) {
  const std::string path = TempPath("plain.hdf5");
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  MakeGroup(file, "/something_else");
  H5Fclose(file);
  FclibProblem problem;
  std::string error;
  EXPECT_FALSE(ReadFclibProblem(path, &problem, &error));
  EXPECT_NE(error.find("not an FCLIB file"), std::string::npos) << error;
  std::remove(path.c_str());
}

// libfclib exit()s on a missing dataset: the reader must catch it first.
TEST(FclibReader, IncompleteLocalProblemGivesClearError) {
  const std::string path = TempPath("incomplete.hdf5");
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  MakeGroup(file, "/fclib_local");
  WriteInt(file, "/fclib_local/spacedim", 3);
  H5Fclose(file);
  FclibProblem problem;
  std::string error;
  EXPECT_FALSE(ReadFclibProblem(path, &problem, &error));
  EXPECT_NE(error.find("missing matrix group /fclib_local/W"), std::string::npos) << error;
  std::remove(path.c_str());
}

TEST(FclibReader, UnsupportedMatrixStorageGivesClearError) {
  const std::string path = TempPath("storage.hdf5");
  const hid_t file = H5Fcreate(path.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  ASSERT_GE(file, 0);
  MakeGroup(file, "/fclib_local");
  WriteInt(file, "/fclib_local/spacedim", 3);
  MakeGroup(file, "/fclib_local/W");
  WriteInt(file, "/fclib_local/W/nzmax", 1);
  WriteInt(file, "/fclib_local/W/m", 3);
  WriteInt(file, "/fclib_local/W/n", 3);
  WriteInt(file, "/fclib_local/W/nz", -7);
  WriteInt(file, "/fclib_local/W/p", 0);
  WriteInt(file, "/fclib_local/W/i", 0);
  {
    const hsize_t dim = 1;
    const double one = 1.0;
    const hid_t space = H5Screate_simple(1, &dim, nullptr);
    const hid_t dataset =
        H5Dcreate2(file, "/fclib_local/W/x", H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    H5Dwrite(dataset, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, &one);
    H5Dclose(dataset);
    H5Sclose(space);
  }
  H5Fclose(file);
  FclibProblem problem;
  std::string error;
  EXPECT_FALSE(ReadFclibProblem(path, &problem, &error));
  EXPECT_NE(error.find("unsupported matrix storage (nz = -7"), std::string::npos) << error;
  std::remove(path.c_str());
}

// ---- The command ------------------------------------------------------------

int RunCommand(const std::string& args, std::string* out) {
  const std::string out_path = TempPath("cli_stdout.txt");
  const std::string command = std::string("\"") + COILSIM_FCLIB_CLI + "\" " + args + " > \"" + out_path + "\" 2>&1";
  const int status = std::system(command.c_str());
  std::ifstream in(out_path);
  std::stringstream text;
  text << in.rdbuf();
  *out = text.str();
  std::remove(out_path.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

TEST(FclibCommand, ExitStatusesAndJson) {
  std::string out;
  EXPECT_EQ(RunCommand("", &out), 2) << out;
  EXPECT_EQ(RunCommand("/nonexistent.hdf5", &out), 2) << out;
  EXPECT_NE(out.find("file not found"), std::string::npos) << out;
  EXPECT_EQ(RunCommand("x.hdf5 --tol abc", &out), 2) << out;
  EXPECT_EQ(RunCommand("x.hdf5 --accelerate --focus", &out), 2) << out;
  EXPECT_NE(out.find("exclusive"), std::string::npos) << out;

  const std::string path = std::string(COILSIM_FCLIB_DIR) + "/CubeH8.hdf5";
  if (!fs::exists(path)) GTEST_SKIP() << "FCLIB file absent: " << path;
  const std::string solution = TempPath("cube_solution.json");
  ASSERT_EQ(RunCommand("\"" + path + "\" --tol 1e-8 --max-iter 100000 --solution \"" + solution + "\"", &out), 0)
      << out;
  for (const char* key : {"\"contacts\":1", "\"iterations\":", "\"residual\":", "\"converged\":true", "\"time_s\":"}) {
    EXPECT_NE(out.find(key), std::string::npos) << key << " in " << out;
  }
  std::ifstream in(solution);
  std::stringstream text;
  text << in.rdbuf();
  for (const char* key : {"\"r\":[", "\"u\":[", "\"v\":["}) {
    EXPECT_NE(text.str().find(key), std::string::npos) << key;
  }
  std::remove(solution.c_str());
  // A sweep limit too small to converge: exit 1.
  const std::string many = std::string(COILSIM_FCLIB_DIR) + "/LMGC_100_PR_PerioBox-i00361-60-03000.hdf5";
  if (fs::exists(many)) {
    EXPECT_EQ(RunCommand("\"" + many + "\" --max-iter 1", &out), 1) << out;
    EXPECT_NE(out.find("\"converged\":false"), std::string::npos) << out;
  }
}

// An FCLIB problem from LMGC90 (60 contacts in a periodic box), solved to
// 1e-8 with plain and with accelerated sweeps: both converge, and the
// accelerated ones need fewer sweeps (815 against 354 when written).
TEST(FclibCommand, PlainAndAcceleratedSweepsBothConverge) {
  const std::string path = std::string(COILSIM_FCLIB_DIR) + "/LMGC_100_PR_PerioBox-i00361-60-03000.hdf5";
  if (!fs::exists(path)) GTEST_SKIP() << "FCLIB file absent: " << path;
  auto sweeps = [](const std::string& json) {
    const size_t at = json.find("\"iterations\":");
    return at == std::string::npos ? -1 : std::atoi(json.c_str() + at + 13);
  };
  std::string plain, accelerated;
  ASSERT_EQ(RunCommand("\"" + path + "\" --tol 1e-8 --max-iter 100000", &plain), 0) << plain;
  ASSERT_EQ(RunCommand("\"" + path + "\" --tol 1e-8 --max-iter 100000 --accelerate", &accelerated), 0) << accelerated;
  EXPECT_NE(plain.find("\"converged\":true"), std::string::npos) << plain;
  EXPECT_NE(accelerated.find("\"converged\":true"), std::string::npos) << accelerated;
  ASSERT_GT(sweeps(plain), 0) << plain;
  ASSERT_GT(sweeps(accelerated), 0) << accelerated;
  EXPECT_LT(sweeps(accelerated), 0.75 * sweeps(plain)) << plain << accelerated;
}

}  // namespace
}  // namespace coilsim::fclib
