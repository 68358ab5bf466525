#pragma once
// Exit codes of the coilsim executable (also listed in `coilsim --help`).
namespace coilsim::cli {

inline constexpr int kExitOk = 0;         // done; for `send`: the command was accepted
inline constexpr int kExitRejected = 1;   // `send`: the server rejected the command
inline constexpr int kExitUsage = 2;      // bad subcommand, option or value
inline constexpr int kExitTimeout = 3;    // `send`: no server matched, or no answer in time
inline constexpr int kExitDdsError = 4;   // a DDS entity could not be created

}  // namespace coilsim::cli
