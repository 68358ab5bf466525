// coilsim-dds-peer: the other process of the loopback integration test
// (dds_loopback_test.cc). It subscribes to coilsim/state; on the first state it
// checks every field against MakeTestState, answers with a Command that echoes
// the state (MakeEchoCommand) and exits once that command is acknowledged.
//
// Usage: coilsim-dds-peer --domain N --session NAME --nodes N [--timeout-s S]
// Exit: 0 state identical and command acknowledged, 2 usage, 3 timeout,
//       4 DDS error, 5 the state differed (the command is still sent).
#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <cstdlib>
#include <iostream>
#include <mutex>
#include <optional>
#include <string>

#include "coilsim/dds_node.h"
#include "coilsim/msg/coil_statePubSubTypes.h"
#include "coilsim/msg/commandPubSubTypes.h"
#include "test_samples.h"

namespace {

using Clock = std::chrono::steady_clock;
namespace dds = coilsim::dds;
namespace msg = coilsim::msg;
using StateReader = dds::Reader<msg::CoilState, msg::CoilStatePubSubType>;
using CommandWriter = dds::Writer<msg::Command, msg::CommandPubSubType>;

struct PeerOptions {
  int domain = -1;
  std::string session;
  size_t nodes = 0;
  double timeout_s = 10.0;
};

std::optional<PeerOptions> ParseOptions(int argc, char** argv) {
  PeerOptions options;
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string name = argv[i];
    const std::string value = argv[i + 1];
    if (name == "--domain") {
      options.domain = std::atoi(value.c_str());
    } else if (name == "--session") {
      options.session = value;
    } else if (name == "--nodes") {
      options.nodes = static_cast<size_t>(std::atol(value.c_str()));
    } else if (name == "--timeout-s") {
      options.timeout_s = std::atof(value.c_str());
    } else {
      return std::nullopt;
    }
  }
  if (argc % 2 != 1 || options.domain < 0 || options.session.empty() || options.nodes == 0) return std::nullopt;
  return options;
}

long long MillisecondsSince(Clock::time_point start) {
  return std::chrono::duration_cast<std::chrono::milliseconds>(Clock::now() - start).count();
}

std::chrono::milliseconds Remaining(Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
  return std::max(left, std::chrono::milliseconds(0));
}

int Run(const PeerOptions& options) {
  const auto start = Clock::now();
  const auto deadline = start + std::chrono::duration_cast<Clock::duration>(
                                    std::chrono::duration<double>(options.timeout_s));
  dds::ParticipantOptions participant;
  participant.name = "coilsim-dds-peer";
  participant.transport = dds::Transport::kLoopback;
  dds::Node node(options.domain, options.session, participant);

  std::mutex mutex;
  std::condition_variable received;
  std::optional<msg::CoilState> first_state;
  StateReader reader(&node, dds::kStateTopic, dds::TopicKind::kState,
                     [&](const msg::CoilState& state, const auto&) {
                       {
                         std::lock_guard<std::mutex> lock(mutex);
                         if (first_state) return;
                         first_state = state;
                       }
                       received.notify_one();
                     });
  CommandWriter writer(&node, dds::kCommandTopic, dds::TopicKind::kCommand);

  msg::CoilState state;
  {
    std::unique_lock<std::mutex> lock(mutex);
    if (!received.wait_until(lock, deadline, [&] { return first_state.has_value(); })) {
      std::cerr << "coilsim-dds-peer: no state within " << options.timeout_s << " s (state reader matched "
                << reader.matched().count() << ")\n";
      return 3;
    }
    state = *first_state;
  }
  const long long state_ms = MillisecondsSince(start);
  const std::string diff =
      coilsim::test::DiffStates(coilsim::test::MakeTestState(options.session, options.nodes, state.step()), state);
  if (!diff.empty()) std::cerr << "coilsim-dds-peer: the state differs: " << diff << '\n';

  if (!writer.matched().WaitFor(1, Remaining(deadline))) {
    std::cerr << "coilsim-dds-peer: the command writer matched no reader in time\n";
    return 3;
  }
  if (!writer.Write(coilsim::test::MakeEchoCommand(state, diff.empty()))) {
    std::cerr << "coilsim-dds-peer: cannot write the command\n";
    return 4;
  }
  const double left_s = std::chrono::duration<double>(Remaining(deadline)).count();
  if (writer.raw()->wait_for_acknowledgments(eprosima::fastrtps::Duration_t(left_s)) !=
      eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK) {
    std::cerr << "coilsim-dds-peer: the command was not acknowledged in time\n";
    return 3;
  }
  std::cout << "coilsim-dds-peer: first state after " << state_ms << " ms, command acknowledged after "
            << MillisecondsSince(start) << " ms\n";
  return diff.empty() ? 0 : 5;
}

}  // namespace

int main(int argc, char** argv) {
  const auto options = ParseOptions(argc, argv);
  if (!options) {
    std::cerr << "usage: coilsim-dds-peer --domain N --session NAME --nodes N [--timeout-s S]\n";
    return 2;
  }
  try {
    return Run(*options);
  } catch (const coilsim::dds::DdsError& error) {
    std::cerr << "coilsim-dds-peer: " << error.what() << '\n';
    return 4;
  }
}
