#pragma once
// `coilsim send KIND ...`: the command kinds a person can type, their options,
// and the conversion of what was typed (mm, degrees) into an SI Command.
// Pure functions: no DDS entity, no clock (the caller passes the sequence number).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "args.h"
#include "coilsim/msg/command.h"
#include "coilsim/msg/geometry.h"

namespace coilsim::cli {

struct SendKind {
  const char* name;                  // as typed, e.g. "push"
  msg::CommandKind kind;             // what is sent
  std::vector<std::string> options;  // options of this kind, all required
  const char* help;                  // one line
};

// Every kind `send` knows, in the order of the help text.
const std::vector<SendKind>& SendKinds();

// The kind named `name`, or nullptr.
const SendKind* FindSendKind(const std::string& name);

// The OptionSpecs of every kind-specific option (for parsing and help).
std::vector<OptionSpec> SendKindOptionSpecs();

// Builds the Command for `kind` from the options in `args` (kind-specific ones
// only; others are checked by the caller). Throws UsageError on a missing or
// non-numeric value. Units: mm -> m, mm/s -> m/s, deg/s -> rad/s.
msg::Command BuildCommand(const SendKind& kind, const ParsedArgs& args, const std::string& session,
                          const std::string& client_id, uint64_t sequence_number);

// The unit quaternion (w first) that rotates the local z axis onto `direction`
// (any non-zero length; normalised here). For a direction opposite to z, the
// rotation by pi about x. Throws UsageError for a zero direction.
msg::Quat QuaternionFromZTo(const std::array<double, 3>& direction);

}  // namespace coilsim::cli
