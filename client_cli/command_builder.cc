#include "command_builder.h"

#include <cmath>

namespace coilsim::cli {
namespace {

constexpr double kMetrePerMillimetre = 1e-3;
constexpr double kPi = 3.14159265358979323846;
constexpr double kRadianPerDegree = kPi / 180.0;

}  // namespace

const std::vector<SendKind>& SendKinds() {
  static const std::vector<SendKind> kinds = {
      {"push", msg::COMMAND_PUSH_SPEED, {"speed-mm-per-s"}, "push the coil at a speed (negative: pull)"},
      {"pull", msg::COMMAND_PUSH_SPEED, {"speed-mm-per-s"}, "pull the coil back (sent as a negative speed)"},
      {"stop", msg::COMMAND_PUSH_SPEED, {}, "stop pushing (speed 0)"},
      {"target", msg::COMMAND_TARGET_LENGTH, {"length-mm"}, "push until the deployed length is reached"},
      {"rotate", msg::COMMAND_ROTATION_RATE, {"rate-deg-per-s"}, "rotate about the catheter axis"},
      {"tip", msg::COMMAND_TIP_POSE, {"position-mm", "direction"}, "move the catheter tip"},
      {"pause", msg::COMMAND_PAUSE, {}, "pause the simulation"},
      {"resume", msg::COMMAND_RESUME, {}, "resume the simulation"},
      {"reset", msg::COMMAND_RESET, {}, "reset the case to its start"},
      {"next-coil", msg::COMMAND_NEXT_COIL, {}, "load the next coil of the case"},
      {"detach", msg::COMMAND_DETACH, {}, "detach the deployed coil"},
      {"request-control", msg::COMMAND_REQUEST_CONTROL, {"role"}, "ask for the operator or instructor role"},
      {"release-control", msg::COMMAND_RELEASE_CONTROL, {}, "give the control role back"},
  };
  return kinds;
}

const SendKind* FindSendKind(const std::string& name) {
  for (const auto& kind : SendKinds()) {
    if (name == kind.name) return &kind;
  }
  return nullptr;
}

std::vector<OptionSpec> SendKindOptionSpecs() {
  return {
      {"speed-mm-per-s", "V", "push, pull: speed in mm/s"},
      {"length-mm", "L", "target: deployed length in mm"},
      {"rate-deg-per-s", "R", "rotate: rotation rate in deg/s"},
      {"position-mm", "X,Y,Z", "tip: tip position in the world frame, mm"},
      {"direction", "X,Y,Z", "tip: catheter axis direction in the world frame (any length)"},
      {"role", "ROLE", "request-control: operator or instructor"},
  };
}

msg::Quat QuaternionFromZTo(const std::array<double, 3>& direction) {
  const double norm = std::sqrt(direction[0] * direction[0] + direction[1] * direction[1] +
                                direction[2] * direction[2]);
  if (norm == 0.0) throw UsageError("--direction: the direction must not be zero");
  const double dx = direction[0] / norm;
  const double dy = direction[1] / norm;
  const double dz = direction[2] / norm;
  // Rotation about the axis z x d = (-dy, dx, 0) / s by the angle between z
  // and d, from atan2 rather than from 1 + z.d, which loses all accuracy when d
  // is nearly opposite to z.
  const double s = std::hypot(dx, dy);  // sin of the angle
  const double half_angle = 0.5 * std::atan2(s, dz);
  const double axis_x = s == 0.0 ? 1.0 : -dy / s;  // any axis normal to z when d = +-z
  const double axis_y = s == 0.0 ? 0.0 : dx / s;
  msg::Quat q;
  q.w(std::cos(half_angle));
  q.x(std::sin(half_angle) * axis_x);
  q.y(std::sin(half_angle) * axis_y);
  q.z(0.0);
  return q;
}

msg::Command BuildCommand(const SendKind& kind, const ParsedArgs& args, const std::string& session,
                          const std::string& client_id, uint64_t sequence_number) {
  msg::Command command;
  command.session(session);
  command.client_id(client_id);
  command.sequence_number(sequence_number);
  command.kind(kind.kind);
  command.value(0.0);
  command.tip_pose().orientation().w(1.0);  // identity unless this is a tip command

  const std::string name = kind.name;
  if (name == "push" || name == "pull") {
    const double speed_mm_per_s = ParseNumber(args.Required("speed-mm-per-s"), "--speed-mm-per-s");
    const double sign = name == "pull" ? -1.0 : 1.0;
    command.value(sign * speed_mm_per_s * kMetrePerMillimetre);
  } else if (name == "target") {
    command.value(ParseNumber(args.Required("length-mm"), "--length-mm") * kMetrePerMillimetre);
  } else if (name == "rotate") {
    command.value(ParseNumber(args.Required("rate-deg-per-s"), "--rate-deg-per-s") * kRadianPerDegree);
  } else if (name == "tip") {
    const auto p_mm = ParseTriple(args.Required("position-mm"), "--position-mm");
    const auto direction = ParseTriple(args.Required("direction"), "--direction");
    command.tip_pose().position().x(p_mm[0] * kMetrePerMillimetre);
    command.tip_pose().position().y(p_mm[1] * kMetrePerMillimetre);
    command.tip_pose().position().z(p_mm[2] * kMetrePerMillimetre);
    command.tip_pose().orientation(QuaternionFromZTo(direction));
  } else if (name == "request-control") {
    const std::string& role = args.Required("role");
    if (role == "operator") {
      command.value(static_cast<double>(msg::ROLE_OPERATOR));
    } else if (role == "instructor") {
      command.value(static_cast<double>(msg::ROLE_INSTRUCTOR));
    } else {
      throw UsageError("--role: expected operator or instructor, got '" + role + "'");
    }
  }
  return command;
}

}  // namespace coilsim::cli
