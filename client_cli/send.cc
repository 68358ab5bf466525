#include "send.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <optional>
#include <sstream>
#include <thread>

#include "command_builder.h"
#include "common_options.h"
#include "exit_codes.h"
#include "json_convert.h"
#include "sample_queue.h"
#include "text_format.h"
#include "coilsim/msg/commandPubSubTypes.h"
#include "coilsim/msg/eventPubSubTypes.h"

namespace coilsim::cli {
namespace {

using Clock = std::chrono::steady_clock;
using CommandWriter = dds::Writer<msg::Command, msg::CommandPubSubType>;
using EventReader = dds::Reader<msg::Event, msg::EventPubSubType>;

constexpr double kDefaultTimeoutS = 3.0;  // s
constexpr size_t kEventQueueCapacity = 256;

std::vector<OptionSpec> SendOptionSpecs() {
  std::vector<OptionSpec> specs = {
      {"timeout", "S", "seconds to wait for a server and its answer (default 3)"},
      {"json", "", "print the answer as one JSON object"},
      {"as", "ROLE", "operator (default), instructor, or none: ask for this role first (not for request-control,\n"
                     "                       release-control)"},
      {"hold", "S", "keep the command in force for S seconds, resending it every 0.5 s, then exit"},
  };
  for (auto& spec : SendKindOptionSpecs()) specs.push_back(spec);
  for (auto& spec : CommonOptionSpecs()) specs.push_back(spec);
  return specs;
}

bool IsKindOption(const std::string& name) {
  const auto specs = SendKindOptionSpecs();
  return std::any_of(specs.begin(), specs.end(), [&](const OptionSpec& s) { return s.name == name; });
}

std::string ValueName(const std::string& option) {
  for (const auto& spec : SendKindOptionSpecs()) {
    if (spec.name == option) return spec.value_name;
  }
  return "VALUE";
}

std::string KindList() {
  std::string list;
  for (const auto& kind : SendKinds()) list += (list.empty() ? "" : ", ") + std::string(kind.name);
  return list;
}

// Microseconds since the epoch: increases between invocations with one client id.
uint64_t SequenceNumberNow() {
  const auto since_epoch = std::chrono::system_clock::now().time_since_epoch();
  return static_cast<uint64_t>(std::chrono::duration_cast<std::chrono::microseconds>(since_epoch).count());
}

bool WaitMatched(const dds::MatchCounter& counter, Clock::time_point deadline) {
  const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
  return counter.WaitFor(1, std::max(left, std::chrono::milliseconds(0)));
}

// Writes `command` and waits for the server's answer to it.
std::optional<msg::Event> SendAndWait(CommandWriter* writer, SampleQueue<msg::Event>* events, const msg::Command& command,
                                      Clock::time_point deadline) {
  if (!writer->Write(command)) return std::nullopt;
  while (const auto event = events->PopUntil(deadline)) {
    if (event->client_id() == command.client_id() && event->sequence_number() == command.sequence_number()) {
      return event;
    }
  }
  return std::nullopt;
}

// `as_role`: 0 sends the command alone; 1 (operator) or 2 (instructor) first
// asks for that role. `hold_s` > 0 keeps the command in force for that long
// by resending it every 0.5 s (the server's silence deadman stops a coil
// whose controller goes quiet; when this process ends, its liveliness does).
int Exchange(const CommonOptions& common, const msg::Command& command, double timeout_s, bool json, int as_role,
             double hold_s) {
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(
                                           std::chrono::duration<double>(timeout_s));
  const std::unique_ptr<dds::Node> node = OpenNode(common, "coilsim-send");
  SampleQueue<msg::Event> events(kEventQueueCapacity);
  // The event reader exists and is matched before the command is written, so
  // that the answer cannot be lost to discovery.
  EventReader reader(node.get(), dds::kEventTopic, dds::TopicKind::kEvent,
                     [&events](const msg::Event& event, const auto&) { events.Push(event); });
  CommandWriter writer(node.get(), dds::kCommandTopic, dds::TopicKind::kCommand);

  if (!WaitMatched(writer.matched(), deadline) || !WaitMatched(reader.matched(), deadline)) {
    std::cerr << "coilsim send: no server found on domain " << common.domain << ", session '" << common.session
              << "' (transport " << dds::TransportName(common.transport) << ") within " << timeout_s << " s\n";
    return kExitTimeout;
  }
  // Other readers of the command topic (a recorder) may be discovered a
  // little after the server: wait until the match count stays put for
  // 300 ms (at most 1 s), so that they receive the command too.
  {
    const auto settle_end = std::min(deadline, Clock::now() + std::chrono::seconds(1));
    int count = writer.matched().count();
    auto stable_since = Clock::now();
    while (Clock::now() < settle_end && Clock::now() - stable_since < std::chrono::milliseconds(300)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
      if (writer.matched().count() != count) {
        count = writer.matched().count();
        stable_since = Clock::now();
      }
    }
  }
  msg::Command current = command;
  if (as_role != 0) {
    msg::Command request = command;
    request.kind(msg::COMMAND_REQUEST_CONTROL);
    request.value(as_role);
    const auto answer = SendAndWait(&writer, &events, request, deadline);
    if (!answer) {
      std::cerr << "coilsim send: the server did not answer the control request within " << timeout_s << " s\n";
      return kExitTimeout;
    }
    if (!answer->accepted()) {
      std::cout << (json ? ToJson(*answer).dump() : FormatLine(*answer)) << std::endl;
      return kExitRejected;
    }
    current.sequence_number(command.sequence_number() + 1);
  }
  const auto answer = SendAndWait(&writer, &events, current, deadline);
  if (!answer) {
    std::cerr << "coilsim send: the server did not answer command " << current.sequence_number() << " within "
              << timeout_s << " s\n";
    return kExitTimeout;
  }
  std::cout << (json ? ToJson(*answer).dump() : FormatLine(*answer)) << std::endl;
  if (!answer->accepted()) return kExitRejected;
  const auto hold_end = Clock::now() + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(hold_s));
  while (Clock::now() < hold_end) {
    std::this_thread::sleep_until(std::min(hold_end, Clock::now() + std::chrono::milliseconds(500)));
    if (Clock::now() >= hold_end) break;
    current.sequence_number(current.sequence_number() + 1);
    const auto again = SendAndWait(&writer, &events, current, Clock::now() + std::chrono::seconds(1));
    if (again && !again->accepted()) {
      std::cout << (json ? ToJson(*again).dump() : FormatLine(*again)) << std::endl;
      return kExitRejected;
    }
  }
  return kExitOk;
}

}  // namespace

std::string SendHelp() {
  std::ostringstream out;
  out << "Usage: coilsim send KIND [OPTIONS]\n\n"
         "Publishes one command on the session and waits for the server's answer. Unless --as none,\n"
         "it first asks for the operator role (the server accepts motion commands only from the\n"
         "client in control). The server stops the coil when this process ends (its liveliness is\n"
         "lost): use --hold S to keep a push going for S seconds.\n"
         "Exit code: 0 accepted, 1 rejected, 2 usage error, 3 no server or no answer in time,\n"
         "4 DDS error.\n\nKinds:\n";
  for (const auto& kind : SendKinds()) {
    std::string head = kind.name;
    for (const auto& option : kind.options) head += " --" + option + " " + ValueName(option);
    out << "  " << head << std::string(head.size() < 44 ? 44 - head.size() : 1, ' ') << kind.help << '\n';
  }
  out << "\nOptions:\n" << FormatOptions(SendOptionSpecs())
      << "\nValues are sent in SI units (m, m/s, rad/s); the server checks their range.\n";
  return out.str();
}

int RunSend(const std::vector<std::string>& args) {
  const ParsedArgs parsed = ParseArgs(args, SendOptionSpecs());
  if (parsed.help()) {
    std::cout << SendHelp();
    return kExitOk;
  }
  const auto& positionals = parsed.positionals();
  if (positionals.empty()) throw UsageError("missing KIND, one of: " + KindList());
  if (positionals.size() > 1) throw UsageError("unexpected argument '" + positionals[1] + "'");
  const SendKind* kind = FindSendKind(positionals[0]);
  if (kind == nullptr) throw UsageError("unknown command kind '" + positionals[0] + "', expected one of: " + KindList());
  for (const auto& name : parsed.GivenOptions()) {
    const bool belongs = std::find(kind->options.begin(), kind->options.end(), name) != kind->options.end();
    if (IsKindOption(name) && !belongs) {
      throw UsageError("option --" + name + " does not apply to 'send " + kind->name + "'");
    }
  }
  const CommonOptions common = ReadCommonOptions(parsed);
  double timeout_s = kDefaultTimeoutS;
  if (const auto text = parsed.Value("timeout")) {
    timeout_s = ParseNumber(*text, "--timeout");
    if (!std::isfinite(timeout_s) || timeout_s < 0.0) {
      throw UsageError("--timeout: expected a finite number of seconds >= 0, got '" + *text + "'");
    }
  }
  int as_role = 1;
  if (const auto text = parsed.Value("as")) {
    if (*text == "operator") {
      as_role = 1;
    } else if (*text == "instructor") {
      as_role = 2;
    } else if (*text == "none") {
      as_role = 0;
    } else {
      throw UsageError("--as: expected operator, instructor or none, got '" + *text + "'");
    }
  }
  double hold_s = 0.0;
  if (const auto text = parsed.Value("hold")) {
    hold_s = ParseNumber(*text, "--hold");
    if (!std::isfinite(hold_s) || hold_s < 0.0 || hold_s > 86400.0) {
      throw UsageError("--hold: expected a number of seconds within 0..86400, got '" + *text + "'");
    }
  }
  const msg::Command command = BuildCommand(*kind, parsed, common.session, common.client_id, SequenceNumberNow());
  if (command.kind() == msg::COMMAND_REQUEST_CONTROL || command.kind() == msg::COMMAND_RELEASE_CONTROL) as_role = 0;
  return Exchange(common, command, timeout_s, parsed.Has("json"), as_role, hold_s);
}

}  // namespace coilsim::cli
