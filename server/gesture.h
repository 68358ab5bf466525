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
};

struct ControlCommand {
  ControlKind kind = ControlKind::kPause;
  double value_si = 0.0;
  physics::CatheterPose tip;
};

// What the operator has set; turned into a StepInput before each step.
struct Controls {
  physics::StepInput input;
  bool paused = false;
};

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
