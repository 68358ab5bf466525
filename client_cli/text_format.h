#pragma once
// One human-readable line per sample (no trailing newline), for `monitor` and `send`.
#include <string>

#include "coilsim/msg/coil_state.h"
#include "coilsim/msg/command.h"
#include "coilsim/msg/event.h"
#include "coilsim/msg/metrics.h"
#include "coilsim/msg/scene.h"

namespace coilsim::cli {

std::string FormatLine(const msg::CoilState& state);
std::string FormatLine(const msg::Scene& scene);
std::string FormatLine(const msg::Metrics& metrics);
std::string FormatLine(const msg::Event& event);
std::string FormatLine(const msg::Command& command);

}  // namespace coilsim::cli
