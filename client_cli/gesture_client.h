#pragma once
// `coilsim gesture FILE`: plays a gesture file (the timed command list of the
// batch mode) against a live server, timed on the server's simulated time.
#include <string>
#include <vector>

namespace coilsim::cli {

// `args` follow the word "gesture". Returns the exit code: 0 every command
// accepted, 1 one was rejected (or the server stopped us), 3 no server or no
// answer. Throws UsageError (bad options or gesture file) or dds::DdsError.
int RunGesture(const std::vector<std::string>& args);
std::string GestureHelp();

}  // namespace coilsim::cli
