#include "server/command_gate.h"

#include <cmath>
#include <sstream>
#include <utility>

namespace coilsim::server {
namespace {

std::string Mm(double m) {
  std::ostringstream out;
  out << 1e3 * m << " mm";
  return out.str();
}

bool IsControlKind(WireKind kind) {
  return kind != WireKind::kRequestControl && kind != WireKind::kReleaseControl;
}

// Kinds an instructor may send without being in control.
bool InstructorKind(WireKind kind) {
  return kind == WireKind::kPause || kind == WireKind::kResume || kind == WireKind::kReset;
}

}  // namespace

const char* WireKindName(int32_t kind) {
  switch (kind) {
    case 0: return "push_speed";
    case 1: return "target_length";
    case 2: return "rotation_rate";
    case 3: return "tip_pose";
    case 4: return "pause";
    case 5: return "resume";
    case 6: return "reset";
    case 7: return "next_coil";
    case 8: return "detach";
    case 9: return "request_control";
    case 10: return "release_control";
    default: return "unknown";
  }
}

const char* RejectReasonName(RejectReason reason) {
  switch (reason) {
    case RejectReason::kNone: return "none";
    case RejectReason::kNonFinite: return "non_finite";
    case RejectReason::kOutOfRange: return "out_of_range";
    case RejectReason::kStaleSequence: return "stale_sequence";
    case RejectReason::kUnknownKind: return "unknown_kind";
    case RejectReason::kNotInControl: return "not_in_control";
    case RejectReason::kWrongSession: return "wrong_session";
    case RejectReason::kInvalidState: return "invalid_state";
    case RejectReason::kDeadman: return "deadman";
    case RejectReason::kSimulationRecovered: return "simulation_recovered";
  }
  return "unknown";
}

CommandGate::CommandGate(std::string session, GateLimits limits, std::vector<std::string> instructors)
    : session_(std::move(session)), limits_(limits), allowed_instructors_(instructors.begin(), instructors.end()) {}

Verdict CommandGate::Reject(RejectReason reason, std::string text) const {
  Verdict v;
  v.accepted = false;
  v.reason = reason;
  v.text = std::move(text);
  return v;
}

Role CommandGate::RoleOf(const std::string& client_id) const {
  if (instructors_.count(client_id) > 0) return Role::kInstructor;
  if (!controller_.empty() && controller_ == client_id) return Role::kOperator;
  return Role::kObserver;
}

bool CommandGate::ClientLost(const std::string& client_id) {
  instructors_.erase(client_id);
  if (!controller_.empty() && controller_ == client_id) {
    controller_.clear();
    return true;
  }
  return false;
}

Verdict CommandGate::Check(const IncomingCommand& c, const GateContext& context) {
  if (c.session != session_) {
    return Reject(RejectReason::kWrongSession, "the command is for session '" + c.session + "', this is '" + session_ + "'");
  }
  if (c.client_id.empty()) return Reject(RejectReason::kOutOfRange, "the command has no client id");
  auto last = last_sequence_.find(c.client_id);
  if (last != last_sequence_.end() && c.sequence_number <= last->second) {
    return Reject(RejectReason::kStaleSequence, "sequence number " + std::to_string(c.sequence_number) +
                                                    " is not greater than the last one seen from this client (" +
                                                    std::to_string(last->second) + ")");
  }
  last_sequence_[c.client_id] = c.sequence_number;
  if (c.kind < 0 || c.kind >= kWireKindCount) {
    return Reject(RejectReason::kUnknownKind, "command kind " + std::to_string(c.kind) + " is unknown to this server");
  }
  const WireKind kind = static_cast<WireKind>(c.kind);
  bool finite = std::isfinite(c.value) && c.tip_position_m.allFinite();
  for (double q : c.tip_orientation_wxyz) finite = finite && std::isfinite(q);
  if (!finite) return Reject(RejectReason::kNonFinite, std::string(WireKindName(c.kind)) + ": a value is NaN or infinite");
  if (!IsControlKind(kind)) return CheckRole(c);

  const bool in_control = !controller_.empty() && controller_ == c.client_id;
  if (!in_control && !(InstructorKind(kind) && instructors_.count(c.client_id) > 0)) {
    const std::string holder = controller_.empty() ? "nobody is in control; send request_control first"
                                                   : "control is held by '" + controller_ + "'";
    return Reject(RejectReason::kNotInControl,
                  std::string(WireKindName(c.kind)) + " needs the control role (" + holder + ")");
  }

  Verdict v;
  v.accepted = true;
  v.has_control = true;
  ControlCommand& cmd = v.control;
  switch (kind) {
    case WireKind::kPushSpeed:
      if (std::abs(c.value) > limits_.max_push_speed_m_per_s) {
        return Reject(RejectReason::kOutOfRange, "push speed " + Mm(c.value) + "/s exceeds the limit of " +
                                                     Mm(limits_.max_push_speed_m_per_s) + "/s");
      }
      cmd.kind = ControlKind::kPushSpeed;
      cmd.value_si = c.value;
      break;
    case WireKind::kTargetLength:
      if (c.value < 0.0 || c.value > context.active_coil_length_m) {
        return Reject(RejectReason::kOutOfRange, "target length " + Mm(c.value) + " is outside [0, " +
                                                     Mm(context.active_coil_length_m) + "] (the active coil)");
      }
      cmd.kind = ControlKind::kTargetLength;
      cmd.value_si = c.value;
      break;
    case WireKind::kRotationRate:
      if (std::abs(c.value) > limits_.max_rotation_rate_rad_per_s) {
        return Reject(RejectReason::kOutOfRange, "rotation rate " + std::to_string(c.value) +
                                                     " rad/s exceeds the limit of " +
                                                     std::to_string(limits_.max_rotation_rate_rad_per_s) + " rad/s");
      }
      cmd.kind = ControlKind::kRotationRate;
      cmd.value_si = c.value;
      break;
    case WireKind::kTipPose: {
      const physics::Vec3& p = c.tip_position_m;
      if ((p.array() < limits_.tip_box_min_m.array()).any() || (p.array() > limits_.tip_box_max_m.array()).any()) {
        std::ostringstream out;
        out << "tip position (" << 1e3 * p.x() << ", " << 1e3 * p.y() << ", " << 1e3 * p.z()
            << ") mm is outside the scene box [" << (1e3 * limits_.tip_box_min_m).transpose() << "] - ["
            << (1e3 * limits_.tip_box_max_m).transpose() << "] mm";
        return Reject(RejectReason::kOutOfRange, out.str());
      }
      const physics::Quat q(c.tip_orientation_wxyz[0], c.tip_orientation_wxyz[1], c.tip_orientation_wxyz[2],
                            c.tip_orientation_wxyz[3]);
      if (std::abs(q.norm() - 1.0) > limits_.quaternion_norm_tolerance) {
        return Reject(RejectReason::kOutOfRange,
                      "tip orientation is not a unit quaternion (norm " + std::to_string(q.norm()) + ")");
      }
      cmd.kind = ControlKind::kTipPose;
      cmd.tip.tip_position_m = p;
      cmd.tip.tip_orientation = q.normalized();
      break;
    }
    case WireKind::kPause: cmd.kind = ControlKind::kPause; break;
    case WireKind::kResume: cmd.kind = ControlKind::kResume; break;
    case WireKind::kReset: cmd.kind = ControlKind::kReset; break;
    case WireKind::kNextCoil: cmd.kind = ControlKind::kNextCoil; break;
    case WireKind::kDetach: cmd.kind = ControlKind::kDetach; break;
    case WireKind::kRequestControl:
    case WireKind::kReleaseControl:
      break;  // handled by CheckRole
  }
  v.text = std::string(WireKindName(c.kind)) + " accepted";
  return v;
}

Verdict CommandGate::CheckRole(const IncomingCommand& c) {
  const WireKind kind = static_cast<WireKind>(c.kind);
  int role = 0;
  if (kind == WireKind::kRequestControl) {
    if (c.value != 0.0 && c.value != 1.0 && c.value != 2.0) {
      return Reject(RejectReason::kOutOfRange, "request_control: the role must be 0 (observer), 1 (operator) or "
                                               "2 (instructor), got " + std::to_string(c.value));
    }
    role = static_cast<int>(c.value);
  }
  Verdict v;
  v.accepted = true;
  if (role == 0) {  // release control; request_control 0 also gives up the instructor role
    const bool was_controller = !controller_.empty() && controller_ == c.client_id;
    if (kind == WireKind::kRequestControl) instructors_.erase(c.client_id);
    if (was_controller) {
      controller_.clear();
      v.stop_motion = true;
      v.text = "control released; the coil stops";
    } else {
      v.text = "not in control";
    }
    if (instructors_.count(c.client_id) > 0) v.text += " (still instructor: may pause, resume, reset, take control)";
    return v;
  }
  if (role == 1) {
    if (!controller_.empty() && controller_ != c.client_id) {
      return Reject(RejectReason::kNotInControl, "control is held by '" + controller_ +
                                                     "'; it must release it (or an instructor can take it)");
    }
    controller_ = c.client_id;
    v.text = "operator: in control";
    return v;
  }
  if (!allowed_instructors_.empty() && allowed_instructors_.count(c.client_id) == 0) {
    return Reject(RejectReason::kNotInControl,
                  "'" + c.client_id + "' is not on this server's instructor list (coilsim-server --instructor)");
  }
  if (!controller_.empty() && controller_ != c.client_id) {
    v.revoked = controller_;
    v.stop_motion = true;  // the new controller starts from a coil at rest
  }
  instructors_.insert(c.client_id);
  controller_ = c.client_id;
  v.text = v.revoked.empty() ? "instructor: in control" : "instructor: took control from '" + v.revoked + "'";
  return v;
}

}  // namespace coilsim::server
