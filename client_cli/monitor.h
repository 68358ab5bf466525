#pragma once
// `coilsim monitor [--json] [--duration S] [--topics state,metrics,event,scene]`:
// prints every sample of the chosen topics as it arrives, one line each.
#include <string>
#include <vector>

namespace coilsim::cli {

// `args` follow the word "monitor". Runs until the duration passes or SIGINT /
// SIGTERM arrives; returns the exit code. Throws UsageError or dds::DdsError.
int RunMonitor(const std::vector<std::string>& args);
std::string MonitorHelp();

}  // namespace coilsim::cli
