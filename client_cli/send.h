#pragma once
// `coilsim send KIND [OPTIONS]`: publish one Command and wait for the Event
// that answers it (same client id and sequence number).
#include <string>
#include <vector>

namespace coilsim::cli {

// `args` follow the word "send". Returns the exit code (exit_codes.h); throws
// UsageError for bad arguments and dds::DdsError when DDS set-up fails.
int RunSend(const std::vector<std::string>& args);
std::string SendHelp();

}  // namespace coilsim::cli
