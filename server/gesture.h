#pragma once
// Operator commands as the simulation sees them (SI), the controls they set,
// and gesture files: timed command lists (JSON, docs/case-format.md) that a
// batch run or a client plays. The live server converts DDS commands into
// ControlCommand at its boundary; physics never sees either.
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "physics/sim.h"

namespace coilsim::server {

enum class ControlKind {
  kPushSpeed,     // value_si: m/s (> 0 push, < 0 pull, 0 stop)
  kTargetLength,  // value_si: m
  kRotationRate,  // value_si: rad/s
  kTipPose,       // tip
  kPause,
  kResume,
  kReset,
  kNextCoil,
  kDetach,
  kStopMotion,  // the server's own stop (deadman, control released): no feed, no roll, the tip stays where it is
};

const char* ControlKindName(ControlKind kind);  // "push_speed", ..., "stop_motion"
bool ParseControlKind(const std::string& name, ControlKind* out);

struct ControlCommand {
  ControlKind kind = ControlKind::kPause;
  double value_si = 0.0;
  physics::CatheterPose tip;
};

// How fast the catheter tip may follow a commanded pose: a tracker or a
// client may jump, the simulated catheter does not (a jump of the held nodes
// in one step would be an impulse no real catheter gives).
struct TipLimits {
  double max_speed_m_per_s = 0.02;   // m/s, tip translation
  double max_rate_rad_per_s = 1.0;   // rad/s, tip rotation
};

// What the operator has set; turned into a StepInput before each step.
struct Controls {
  physics::StepInput input;
  physics::CatheterPose tip_target;  // commanded tip pose; input.tip_pose follows it (AdvanceControls)
  bool paused = false;
};

// Controls at the start of a run: nothing moves, the tip at `tip`.
Controls InitialControls(const physics::CatheterPose& tip);

// Moves input.tip_pose towards tip_target by at most one step's worth of the
// limits. Called once before every physics step (batch, live and replay alike).
void AdvanceControls(const TipLimits& limits, double time_step_s, Controls* controls);

// True while the controls move the coil or the catheter: a push or pull, a
// feed towards a target length not yet reached, a roll, or a tip on its way.
bool ControlsMoving(const Controls& controls, double deployed_length_m);

// Applies `command` to the controls and the simulation (reset, next coil and
// detach act on the data at once). Returns false with a reason when the
// command cannot apply now (e.g. no coil left).
bool ApplyControl(const physics::SimModel& model, const physics::CatheterPose& initial_tip,
                  const ControlCommand& command, Controls* controls, physics::SimData* data, std::string* why);

struct TimedCommand {
  double time_s = 0.0;  // s, simulated time at which it applies
  ControlCommand command;
};

bool ParseGesture(const nlohmann::json& json, std::vector<TimedCommand>* out, std::string* error);
bool LoadGesture(const std::string& path, std::vector<TimedCommand>* out, std::string* error);

}  // namespace coilsim::server
