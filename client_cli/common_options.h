#pragma once
// Options shared by every subcommand: where to find the server (domain,
// session, transport) and who we are (client id).
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "args.h"
#include "coilsim/dds_node.h"
#include "coilsim/dds_profile.h"

namespace coilsim::cli {

struct CommonOptions {
  int domain = 0;                                   // DDS domain id, 0..232
  std::string session = "default";                  // session name (DDS partition "coilsim.<session>")
  dds::Transport transport = dds::Transport::kLoopback;
  std::string client_id;                            // "cli-<hostname>-<pid>" unless given
};

// The OptionSpecs of the common options, to append to a subcommand's own.
std::vector<OptionSpec> CommonOptionSpecs();

// Reads the common options from `args` (defaults for the ones not given).
CommonOptions ReadCommonOptions(const ParsedArgs& args);

// The end time given by a "--NAME S" option (seconds from now, finite, >= 0),
// or nullopt when the option was not given; a bad value is a UsageError.
std::optional<std::chrono::steady_clock::time_point> ReadDeadline(const ParsedArgs& args, const std::string& name);

// "cli-<hostname>-<pid>".
std::string DefaultClientId();

// The participant for these options, named `role` (e.g. "coilsim-send").
// Throws dds::DdsError when the participant cannot be created.
std::unique_ptr<dds::Node> OpenNode(const CommonOptions& options, const std::string& role);

}  // namespace coilsim::cli
