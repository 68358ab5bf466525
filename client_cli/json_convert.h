#pragma once
// The one place where coilsim samples become JSON (`monitor --json`, `send --json`).
// States and scenes are summarised (counts, not the node or mesh arrays); every
// scalar field is kept under its IDL name, units in the name as in the IDL.
// Non-finite numbers become null (JSON has no NaN).
#include <nlohmann/json.hpp>

#include "coilsim/msg/coil_state.h"
#include "coilsim/msg/command.h"
#include "coilsim/msg/event.h"
#include "coilsim/msg/metrics.h"
#include "coilsim/msg/scene.h"

namespace coilsim::cli {

// Each object carries "topic": "state" | "scene" | "metrics" | "event" | "command".
nlohmann::json ToJson(const msg::CoilState& state);
nlohmann::json ToJson(const msg::Scene& scene);
nlohmann::json ToJson(const msg::Metrics& metrics);
nlohmann::json ToJson(const msg::Event& event);
nlohmann::json ToJson(const msg::Command& command);

}  // namespace coilsim::cli
