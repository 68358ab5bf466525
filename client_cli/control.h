#pragma once
// `coilsim control`: interactive control of a live server from a terminal
// (raw key presses, a live status line). The keys are listed in ControlHelp().
#include <string>
#include <vector>

namespace coilsim::cli {

// `args` follow the word "control". Returns the exit code: 0 after q, Ctrl-C
// or a stop signal; 2 (usage) when stdin is not a terminal. Throws UsageError
// or dds::DdsError (the terminal is restored first).
int RunControl(const std::vector<std::string>& args);
std::string ControlHelp();

}  // namespace coilsim::cli
