#pragma once
// The boundary between the network and the simulation: every command a client
// sends is checked here, once, before it can reach the controls. The gate
// knows nothing of DDS (the live server copies each DDS sample into an
// IncomingCommand), so that it is tested on its own.
//
// Checks, in order (the first that fails names the reason):
//   1. session: the command names this server's session;
//   2. client id: not empty;
//   3. sequence: strictly greater than the last one seen from that client
//      (a duplicate or a stale replay is rejected; a rejected command still
//      consumes its number);
//   4. kind: one this server knows;
//   5. finite: every number of the command (value and tip pose) is finite,
//      whatever the kind;
//   6. role: the client may send this kind (see Roles below);
//   7. range: |push speed| <= max, 0 <= target <= active coil length,
//      |rotation rate| <= max, tip position inside the scene box, tip
//      quaternion of unit norm (within 1e-3), role value 0, 1 or 2.
//
// Roles. Every client starts as an observer; observers may only ask for a role.
//   - REQUEST_CONTROL value 1 (operator): granted when nobody is in control or
//     the client already is; otherwise rejected (NOT_IN_CONTROL, naming the
//     holder).
//   - REQUEST_CONTROL value 2 (instructor): granted to any client when the
//     server has no instructor list, else only to the listed ids; the
//     instructor takes control from whoever held it (who is told by an event).
//   - RELEASE_CONTROL: gives control back (an instructor stays instructor);
//     REQUEST_CONTROL value 0: back to observer, instructor role included.
//     Either way, the motion the client was driving stops.
//   - The controller may send every kind; an instructor who is not in control
//     may still pause, resume and reset (to lead a rehearsal).
//   - A client whose liveliness is lost loses its role (ClientLost).
#include <cstdint>
#include <set>
#include <string>
#include <unordered_map>
#include <vector>

#include "physics/rotation.h"
#include "server/gesture.h"

namespace coilsim::server {

// Mirrors coilsim::msg::EventReason (idl/event.idl); the live server maps
// one onto the other.
enum class RejectReason {
  kNone,
  kNonFinite,
  kOutOfRange,
  kStaleSequence,
  kUnknownKind,
  kNotInControl,
  kWrongSession,
  kInvalidState,
  kDeadman,
  kSimulationRecovered,
};

// Mirrors coilsim::msg::CommandKind (idl/command.idl), same order.
enum class WireKind : int32_t {
  kPushSpeed = 0,
  kTargetLength,
  kRotationRate,
  kTipPose,
  kPause,
  kResume,
  kReset,
  kNextCoil,
  kDetach,
  kRequestControl,
  kReleaseControl,
};
inline constexpr int32_t kWireKindCount = 11;

enum class Role { kObserver = 0, kOperator = 1, kInstructor = 2 };

// A command as it arrived, in SI units, before any check.
struct IncomingCommand {
  std::string session;
  std::string client_id;
  uint64_t sequence_number = 0;  // 1
  int32_t kind = 0;              // a WireKind value, maybe not a valid one
  double value = 0.0;            // SI unit given by the kind
  physics::Vec3 tip_position_m = physics::Vec3::Zero();  // m, in W
  double tip_orientation_wxyz[4] = {1.0, 0.0, 0.0, 0.0};  // 1, maybe not unit, maybe not finite
};

struct GateLimits {
  double max_push_speed_m_per_s = 0.05;                // m/s
  double max_rotation_rate_rad_per_s = 6.283185307179586;  // rad/s
  physics::Vec3 tip_box_min_m = physics::Vec3::Constant(-0.05);  // m, commanded tip positions allowed in this box
  physics::Vec3 tip_box_max_m = physics::Vec3::Constant(0.05);   // m
  double quaternion_norm_tolerance = 1e-3;             // 1
};

// What the simulation looks like when the command is checked.
struct GateContext {
  double active_coil_length_m = 0.0;  // m
};

struct Verdict {
  bool accepted = false;
  RejectReason reason = RejectReason::kNone;
  std::string text;          // for the event: why, or what was done
  bool has_control = false;  // the command carries a control change for the simulation
  ControlCommand control;
  bool stop_motion = false;  // the role change leaves the coil without a driver: stop it
  std::string revoked;       // a client that lost control to this one (empty if none)
};

class CommandGate {
 public:
  // `instructors`: ids allowed to take the instructor role; empty allows any.
  CommandGate(std::string session, GateLimits limits, std::vector<std::string> instructors);

  Verdict Check(const IncomingCommand& command, const GateContext& context);

  // The client's writer lost its liveliness: it loses its role. Returns true
  // when it was the controller (the caller stops the motion it drove).
  bool ClientLost(const std::string& client_id);

  const std::string& controller() const { return controller_; }
  Role RoleOf(const std::string& client_id) const;
  const GateLimits& limits() const { return limits_; }

 private:
  Verdict Reject(RejectReason reason, std::string text) const;
  Verdict CheckRole(const IncomingCommand& command);

  std::string session_;
  GateLimits limits_;
  std::set<std::string> allowed_instructors_;
  std::string controller_;               // empty: nobody in control
  std::set<std::string> instructors_;    // clients holding the instructor role
  std::unordered_map<std::string, uint64_t> last_sequence_;
};

const char* WireKindName(int32_t kind);  // "push_speed", ..., "unknown"
const char* RejectReasonName(RejectReason reason);

}  // namespace coilsim::server
