#include "cli.h"

#include <functional>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "args.h"
#include "coilsim/dds_node.h"
#include "coilsim/version.h"
#include "common_options.h"
#include "control.h"
#include "exit_codes.h"
#include "gesture_client.h"
#include "monitor.h"
#include "recording.h"
#include "send.h"

namespace coilsim::cli {
namespace {

struct Subcommand {
  const char* name;
  const char* summary;
  std::function<int(const std::vector<std::string>&)> run;
};

const std::vector<Subcommand>& Subcommands() {
  static const std::vector<Subcommand> subcommands = {
      {"send", "publish one command (push, pull, tip, pause, ...) and wait for the answer", RunSend},
      {"monitor", "print the state, scene, metrics and events of a session", RunMonitor},
      {"record", "record the session's topics into an MCAP file", RunRecord},
      {"replay", "replay a recording: its commands to a server, or its state to viewers", RunReplay},
      {"export", "a recorded or live state stream to VTK files (.vtp per frame, .pvd series)", RunExport},
      {"control", "interactive control from a terminal: keys push, roll, pause, nudge the tip; live status", RunControl},
      {"gesture", "play a gesture file (timed commands) against a live server", RunGesture},
  };
  return subcommands;
}

std::string MainHelp() {
  std::ostringstream out;
  out << "coilsim " << kVersion << ": command-line client of the coilsim server (Fast DDS)\n\n"
      << "Usage: coilsim --help | --version\n"
      << "       coilsim SUBCOMMAND [OPTIONS]    (coilsim SUBCOMMAND --help for its options)\n\n"
      << "Subcommands:\n";
  for (const auto& subcommand : Subcommands()) {
    const std::string name = subcommand.name;
    out << "  " << name << std::string(10 - name.size(), ' ') << subcommand.summary << '\n';
  }
  out << "\nCommon options:\n"
      << FormatOptions(CommonOptionSpecs())
      << "\nExit codes: 0 ok (send, gesture: accepted), 1 rejected, 2 usage error (control: no terminal),\n"
         "3 no server or no answer, 4 DDS error.\n";
  return out.str();
}

}  // namespace

int RunCli(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  std::string help_hint = "coilsim --help";
  try {
    if (args.empty()) throw UsageError("missing SUBCOMMAND");
    const std::string& first = args[0];
    if (first == "--help" || first == "-h") {
      std::cout << MainHelp();
      return kExitOk;
    }
    if (first == "--version") {
      std::cout << "coilsim " << kVersion << '\n';
      return kExitOk;
    }
    for (const auto& subcommand : Subcommands()) {
      if (first != subcommand.name) continue;
      help_hint = "coilsim " + first + " --help";
      try {
        return subcommand.run({args.begin() + 1, args.end()});
      } catch (const UsageError& error) {
        throw UsageError(first + ": " + error.what());
      }
    }
    throw UsageError(first.rfind('-', 0) == 0 ? "unknown option " + first : "unknown subcommand '" + first + "'");
  } catch (const UsageError& error) {
    std::cerr << "coilsim: " << error.what() << "\n(see '" << help_hint << "')\n";
    return kExitUsage;
  } catch (const dds::DdsError& error) {
    std::cerr << "coilsim: DDS set-up failed: " << error.what() << '\n';
    return kExitDdsError;
  }
}

}  // namespace coilsim::cli
