#include "test_samples.h"

#include <cmath>
#include <iomanip>
#include <sstream>
#include <vector>

namespace coilsim::test {
namespace {

constexpr double kPi = 3.14159265358979323846;

msg::Vec3 MakeVec3(double x, double y, double z) {
  msg::Vec3 v;
  v.x(x);
  v.y(y);
  v.z(z);
  return v;
}

// Rotation by `angle` about the unit axis (1, 2, 3) / sqrt(14).
msg::Quat MakeQuat(double angle) {
  const double s = std::sin(0.5 * angle) / std::sqrt(14.0);
  msg::Quat q;
  q.w(std::cos(0.5 * angle));
  q.x(1.0 * s);
  q.y(2.0 * s);
  q.z(3.0 * s);
  return q;
}

// Collects differences, field by field, up to a limit.
class Differ {
 public:
  template <typename T>
  void Field(const std::string& name, const T& expected, const T& actual) {
    if (expected == actual) return;
    if (count_++ < kMaxListed) {
      out_ << std::setprecision(17) << name << ": expected " << expected << ", got " << actual << "; ";
    }
  }
  void Vec3(const std::string& name, const msg::Vec3& expected, const msg::Vec3& actual) {
    Field(name + ".x", expected.x(), actual.x());
    Field(name + ".y", expected.y(), actual.y());
    Field(name + ".z", expected.z(), actual.z());
  }
  void Quat(const std::string& name, const msg::Quat& expected, const msg::Quat& actual) {
    Field(name + ".w", expected.w(), actual.w());
    Field(name + ".x", expected.x(), actual.x());
    Field(name + ".y", expected.y(), actual.y());
    Field(name + ".z", expected.z(), actual.z());
  }
  void Pose(const std::string& name, const msg::Pose& expected, const msg::Pose& actual) {
    Vec3(name + ".position", expected.position(), actual.position());
    Quat(name + ".orientation", expected.orientation(), actual.orientation());
  }
  // Compares sizes, then elements with `compare(name, expected_i, actual_i)`.
  template <typename T, typename Compare>
  void Sequence(const std::string& name, const std::vector<T>& expected, const std::vector<T>& actual,
                Compare compare) {
    Field(name + ".size()", expected.size(), actual.size());
    if (expected.size() != actual.size()) return;
    for (size_t i = 0; i < expected.size(); ++i) compare(name + "[" + std::to_string(i) + "]", expected[i], actual[i]);
  }
  std::string Result() const {
    if (count_ > kMaxListed) return out_.str() + "(" + std::to_string(count_ - kMaxListed) + " more)";
    return out_.str();
  }

 private:
  static constexpr int kMaxListed = 8;
  std::ostringstream out_;
  int count_ = 0;
};

}  // namespace

msg::CoilState MakeTestState(const std::string& session, size_t node_count, uint64_t step) {
  msg::CoilState state;
  state.session(session);
  state.step(step);
  const double phase = 1e-3 * static_cast<double>(step % 100000);  // rad
  state.sim_time_s(static_cast<double>(step % 100000) * 1e-4 + 1.0 / 3.0);
  state.coil_index(2);
  constexpr double kLoopRadiusM = 2.5e-3;  // m
  constexpr double kPitchM = 0.3e-3;       // m per turn
  for (size_t i = 0; i < node_count; ++i) {
    const double theta = 0.1 * static_cast<double>(i) + phase;  // rad
    state.node_positions().push_back(MakeVec3(kLoopRadiusM * std::cos(theta), kLoopRadiusM * std::sin(theta),
                                              kPitchM * theta / (2.0 * kPi) - 1e-2));
    state.node_orientations().push_back(MakeQuat(theta));
  }
  state.deployed_length_m(0.0123456789 + 1e-7 * static_cast<double>(step % 100000));
  state.coil_length_m(0.15);
  state.contact_count(static_cast<uint32_t>(step % 17));
  state.solver_iterations(42);
  state.solver_residual(1e-9 / 7.0);
  state.step_wall_time_s(3.3e-4);
  state.paused(step % 2 == 1);
  return state;
}

msg::Scene MakeTestScene(const std::string& session, int around, int rings) {
  msg::Scene scene;
  scene.session(session);
  scene.case_name("test cylinder " + std::to_string(around) + "x" + std::to_string(rings));
  constexpr double kRadiusM = 3e-3;   // m
  constexpr double kSpacingM = 0.5e-3;  // m between rings
  for (int r = 0; r < rings; ++r) {
    for (int a = 0; a < around; ++a) {
      const double phi = 2.0 * kPi * a / around;
      scene.wall_vertices().push_back(MakeVec3(kRadiusM * std::cos(phi), kRadiusM * std::sin(phi), kSpacingM * r));
    }
  }
  const auto index = [around](int r, int a) { return static_cast<uint32_t>(r * around + (a % around)); };
  for (int r = 0; r + 1 < rings; ++r) {
    for (int a = 0; a < around; ++a) {
      msg::Triangle lower;
      lower.a(index(r, a));
      lower.b(index(r + 1, a));
      lower.c(index(r, a + 1));
      msg::Triangle upper;
      upper.a(index(r, a + 1));
      upper.b(index(r + 1, a));
      upper.c(index(r + 1, a + 1));
      scene.wall_triangles().push_back(lower);
      scene.wall_triangles().push_back(upper);
    }
  }
  scene.neck_point(MakeVec3(0.0, 0.0, kSpacingM * (rings - 1)));
  scene.neck_normal(MakeVec3(0.0, 0.0, 1.0));
  scene.catheter_tip().position(MakeVec3(1e-4, -2e-4, -1e-3));
  scene.catheter_tip().orientation(MakeQuat(0.25));
  for (int i = 0; i < 2; ++i) {
    msg::CoilSpec coil;
    coil.shape(i == 0 ? msg::COIL_SHAPE_THREE_D : msg::COIL_SHAPE_HELICAL);
    coil.length_m(0.1 + 0.05 * i);
    coil.primary_diameter_m(0.254e-3);
    coil.loop_diameter_m(4e-3 - 1e-3 * i);
    coil.pitch_m(0.3e-3);
    coil.element_count(200 + 50 * i);
    coil.young_modulus_pa(80e9);
    coil.poisson_ratio(0.39);
    coil.density_kg_per_m3(21450.0);
    scene.coils().push_back(coil);
  }
  scene.time_step_s(1e-4);
  return scene;
}

msg::Command MakeEchoCommand(const msg::CoilState& state, bool state_ok) {
  msg::Command command;
  command.session(state.session());
  command.client_id(state_ok ? kPeerClientIdStateOk : kPeerClientIdStateBad);
  command.sequence_number(state.step());
  command.kind(msg::COMMAND_PUSH_SPEED);
  command.value(state.deployed_length_m());
  if (!state.node_positions().empty() && !state.node_orientations().empty()) {
    command.tip_pose().position(state.node_positions().back());
    command.tip_pose().orientation(state.node_orientations().back());
  }
  return command;
}

std::string DiffStates(const msg::CoilState& expected, const msg::CoilState& actual) {
  Differ d;
  d.Field("session", expected.session(), actual.session());
  d.Field("step", expected.step(), actual.step());
  d.Field("sim_time_s", expected.sim_time_s(), actual.sim_time_s());
  d.Field("coil_index", expected.coil_index(), actual.coil_index());
  d.Sequence("node_positions", expected.node_positions(), actual.node_positions(),
             [&d](const std::string& name, const msg::Vec3& e, const msg::Vec3& a) { d.Vec3(name, e, a); });
  d.Sequence("node_orientations", expected.node_orientations(), actual.node_orientations(),
             [&d](const std::string& name, const msg::Quat& e, const msg::Quat& a) { d.Quat(name, e, a); });
  d.Field("deployed_length_m", expected.deployed_length_m(), actual.deployed_length_m());
  d.Field("coil_length_m", expected.coil_length_m(), actual.coil_length_m());
  d.Field("contact_count", expected.contact_count(), actual.contact_count());
  d.Field("solver_iterations", expected.solver_iterations(), actual.solver_iterations());
  d.Field("solver_residual", expected.solver_residual(), actual.solver_residual());
  d.Field("step_wall_time_s", expected.step_wall_time_s(), actual.step_wall_time_s());
  d.Field("paused", expected.paused(), actual.paused());
  return d.Result();
}

std::string DiffScenes(const msg::Scene& expected, const msg::Scene& actual) {
  Differ d;
  d.Field("session", expected.session(), actual.session());
  d.Field("case_name", expected.case_name(), actual.case_name());
  d.Sequence("wall_vertices", expected.wall_vertices(), actual.wall_vertices(),
             [&d](const std::string& name, const msg::Vec3& e, const msg::Vec3& a) { d.Vec3(name, e, a); });
  d.Sequence("wall_triangles", expected.wall_triangles(), actual.wall_triangles(),
             [&d](const std::string& name, const msg::Triangle& e, const msg::Triangle& a) {
               d.Field(name + ".a", e.a(), a.a());
               d.Field(name + ".b", e.b(), a.b());
               d.Field(name + ".c", e.c(), a.c());
             });
  d.Vec3("neck_point", expected.neck_point(), actual.neck_point());
  d.Vec3("neck_normal", expected.neck_normal(), actual.neck_normal());
  d.Pose("catheter_tip", expected.catheter_tip(), actual.catheter_tip());
  d.Sequence("coils", expected.coils(), actual.coils(),
             [&d](const std::string& name, const msg::CoilSpec& e, const msg::CoilSpec& a) {
               d.Field(name + ".shape", static_cast<uint32_t>(e.shape()), static_cast<uint32_t>(a.shape()));
               d.Field(name + ".length_m", e.length_m(), a.length_m());
               d.Field(name + ".primary_diameter_m", e.primary_diameter_m(), a.primary_diameter_m());
               d.Field(name + ".loop_diameter_m", e.loop_diameter_m(), a.loop_diameter_m());
               d.Field(name + ".pitch_m", e.pitch_m(), a.pitch_m());
               d.Field(name + ".element_count", e.element_count(), a.element_count());
               d.Field(name + ".young_modulus_pa", e.young_modulus_pa(), a.young_modulus_pa());
               d.Field(name + ".poisson_ratio", e.poisson_ratio(), a.poisson_ratio());
               d.Field(name + ".density_kg_per_m3", e.density_kg_per_m3(), a.density_kg_per_m3());
             });
  d.Field("time_step_s", expected.time_step_s(), actual.time_step_s());
  return d.Result();
}

std::string DiffCommands(const msg::Command& expected, const msg::Command& actual) {
  Differ d;
  d.Field("session", expected.session(), actual.session());
  d.Field("client_id", expected.client_id(), actual.client_id());
  d.Field("sequence_number", expected.sequence_number(), actual.sequence_number());
  d.Field("kind", static_cast<uint32_t>(expected.kind()), static_cast<uint32_t>(actual.kind()));
  d.Field("value", expected.value(), actual.value());
  d.Pose("tip_pose", expected.tip_pose(), actual.tip_pose());
  return d.Result();
}

}  // namespace coilsim::test
