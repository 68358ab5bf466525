#include "gesture_client.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "exit_codes.h"
#include "gesture_file.h"
#include "json_convert.h"
#include "live_link.h"
#include "text_format.h"

namespace coilsim::cli {
namespace {

using Clock = std::chrono::steady_clock;

constexpr double kDefaultTimeoutS = 10.0;       // s, to find the server and get the control answer
constexpr double kKeepAlivePeriodS = 0.5;       // s, resend period of a motion in force (server deadman: 2 s)
constexpr double kMaxExtrapolationS = 0.05;     // s, how far the sim time is extrapolated past the last state
constexpr double kServerLostS = 3.0;            // s without a state: the server is gone
constexpr double kAnswerGraceS = 3.0;           // s, wait for the last answers after the gesture ends
constexpr auto kLoopPeriod = std::chrono::milliseconds(2);

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }
Clock::duration Duration(double s) {
  return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
}

std::vector<OptionSpec> GestureOptionSpecs() {
  std::vector<OptionSpec> specs = {
      {"wait-settle", "S", "keep running S seconds of gesture time after the last command (default 0)"},
      {"json", "", "print each answer (and a final summary) as one JSON object per line"},
      {"timeout", "S", "seconds to wait for a server and for answers (default 10)"},
  };
  for (auto& spec : CommonOptionSpecs()) specs.push_back(spec);
  return specs;
}

// The server's simulated time now, from its newest state: extrapolated at
// real time (by at most kMaxExtrapolationS) unless the state says paused.
double EstimateSimTime(const StateSummary& state, Clock::time_point now) {
  if (state.paused) return state.sim_time_s;
  return state.sim_time_s + std::clamp(Seconds(now - state.received), 0.0, kMaxExtrapolationS);
}

// Gesture time: the server's simulated time since the start while it runs,
// wall time while a pause of the gesture is in force. (In the batch mode
// simulated time goes on during a pause; on the live server it stands still,
// so a gesture timed on simulated time alone would never reach its resume.)
class GestureClock {
 public:
  void Start(double sim_time_s) { offset_s_ = -sim_time_s; }
  double Now(double sim_estimate_s, Clock::time_point now) {
    const double t = paused_ ? paused_at_s_ + Seconds(now - paused_wall_) : sim_estimate_s + offset_s_;
    last_s_ = std::max(last_s_, t);
    return last_s_;
  }
  // Our pause was applied at server time `sim_time_s`.
  void Paused(double sim_time_s, Clock::time_point now) {
    if (paused_) return;
    paused_at_s_ = std::max(last_s_, sim_time_s + offset_s_);
    paused_wall_ = now;
    paused_ = true;
  }
  // Our resume, sent at gesture time `gesture_s`, was applied at `sim_time_s`.
  void Resumed(double gesture_s, double sim_time_s) {
    if (!paused_) return;
    offset_s_ = gesture_s - sim_time_s;
    paused_ = false;
  }

 private:
  double offset_s_ = 0.0;
  double last_s_ = 0.0;
  bool paused_ = false;
  double paused_at_s_ = 0.0;
  Clock::time_point paused_wall_;
};

// What keeps moving after a command, so that it can be resent before the
// server's silence deadman fires.
struct MotionInForce {
  std::optional<msg::Command> feed;      // push speed or target length
  std::optional<msg::Command> rotation;  // rotation rate
  std::optional<msg::Command> tip;       // tip pose
};

bool SamePosition(const msg::Vec3& a, const msg::Vec3& b) {
  return std::abs(a.x() - b.x()) + std::abs(a.y() - b.y()) + std::abs(a.z() - b.z()) < 1e-7;
}

// The commands of `motion` whose motion goes on in `state`.
std::vector<msg::Command> StillMoving(const MotionInForce& motion, const StateSummary& state) {
  std::vector<msg::Command> out;
  if (motion.feed) {
    const bool moving = motion.feed->kind() == msg::COMMAND_PUSH_SPEED
                            ? motion.feed->value() != 0.0
                            : std::abs(motion.feed->value() - state.deployed_length_m) > 1e-6;
    if (moving) out.push_back(*motion.feed);
  }
  if (motion.rotation && motion.rotation->value() != 0.0) out.push_back(*motion.rotation);
  if (motion.tip && !SamePosition(motion.tip->tip_pose().position(), state.catheter_tip.position())) {
    out.push_back(*motion.tip);
  }
  return out;
}

void Remember(const msg::Command& command, MotionInForce* motion) {
  switch (command.kind()) {
    case msg::COMMAND_PUSH_SPEED:
    case msg::COMMAND_TARGET_LENGTH: motion->feed = command; break;
    case msg::COMMAND_ROTATION_RATE: motion->rotation = command; break;
    case msg::COMMAND_TIP_POSE: motion->tip = command; break;
    case msg::COMMAND_RESET: *motion = MotionInForce{}; break;
    case msg::COMMAND_NEXT_COIL:
    case msg::COMMAND_DETACH: motion->feed.reset(); break;  // the server sets the push to 0
    default: break;
  }
}

struct Pending {
  int index = -1;          // gesture command index; -1 for a keep-alive resend
  double gesture_s = 0.0;  // gesture time at which it was sent
};

class Player {
 public:
  Player(LiveLink* link, const std::vector<GestureCommand>& gesture, bool json, double wait_settle_s, double timeout_s)
      : link_(link), gesture_(gesture), json_(json), wait_settle_s_(wait_settle_s), timeout_s_(timeout_s) {}

  int Run() {
    const Clock::time_point deadline = Clock::now() + Duration(timeout_s_);
    if (!link_->WaitServer(deadline)) {
      std::cerr << "coilsim gesture: no server found on domain " << link_->options().domain << ", session '"
                << link_->options().session << "' within " << timeout_s_ << " s\n";
      return kExitTimeout;
    }
    if (const int code = RequestControl(deadline); code != kExitOk) return code;
    clock_.Start(EstimateSimTime(*link_->LatestState(), Clock::now()));
    const double end_s = (gesture_.empty() ? 0.0 : gesture_.back().time_s) + wait_settle_s_;
    size_t next = 0;
    Clock::time_point last_sent = Clock::now();
    std::optional<Clock::time_point> grace_end;
    while (true) {
      const Clock::time_point now = Clock::now();
      const StateSummary state = *link_->LatestState();
      if (Seconds(now - state.received) > kServerLostS) {
        std::cerr << "coilsim gesture: no state from the server for " << kServerLostS << " s: server lost\n";
        return kExitTimeout;
      }
      const double t = clock_.Now(EstimateSimTime(state, now), now);
      for (; next < gesture_.size() && gesture_[next].time_s <= t; ++next) {
        SendGestureCommand(static_cast<int>(next), t);
        last_sent = now;
      }
      if (Seconds(now - last_sent) >= kKeepAlivePeriodS) {
        for (msg::Command again : StillMoving(motion_, state)) {
          again.sequence_number(link_->Make(again.kind()).sequence_number());
          Send(again, -1, t);
        }
        last_sent = now;
      }
      DrainEvents(now + kLoopPeriod);
      if (next == gesture_.size() && t >= end_s) {
        if (!grace_end) grace_end = Clock::now() + Duration(kAnswerGraceS);
        if (AllAnswered() || Clock::now() >= *grace_end) break;
      }
    }
    const int unanswered = Unanswered();
    Release();
    PrintSummary(unanswered);
    if (rejected_ > 0) return kExitRejected;
    return unanswered > 0 ? kExitTimeout : kExitOk;
  }

 private:
  int RequestControl(Clock::time_point deadline) {
    const msg::Command request = link_->Make(msg::COMMAND_REQUEST_CONTROL, msg::ROLE_OPERATOR);
    link_->Write(request);
    while (const auto event = link_->NextEvent(deadline)) {
      if (!link_->Answers(*event, request.sequence_number())) continue;
      if (event->accepted()) return kExitOk;
      Print("request-control", -1.0, *event);
      return kExitRejected;
    }
    std::cerr << "coilsim gesture: the server did not answer the control request within " << timeout_s_ << " s\n";
    return kExitTimeout;
  }

  void SendGestureCommand(int index, double gesture_s) {
    const GestureCommand& g = gesture_[static_cast<size_t>(index)];
    msg::Command command = link_->Make(g.command_kind, g.value_si);
    if (g.command_kind == msg::COMMAND_TIP_POSE) command.tip_pose(g.tip_pose);
    Remember(command, &motion_);
    Send(command, index, gesture_s);
  }

  void Send(const msg::Command& command, int index, double gesture_s) {
    pending_[command.sequence_number()] = Pending{index, gesture_s};
    if (!link_->Write(command)) std::cerr << "coilsim gesture: DDS refused command " << command.sequence_number() << '\n';
    if (index < 0) ++resends_;
  }

  void DrainEvents(Clock::time_point until) {
    while (const auto event = link_->NextEvent(until)) {
      if (event->client_id() != link_->options().client_id) continue;
      if (event->sequence_number() == 0) {  // a notice to us: deadman, control taken
        ++rejected_;
        Print("notice", -1.0, *event);
        continue;
      }
      const auto it = pending_.find(event->sequence_number());
      if (it == pending_.end()) continue;
      const Pending pending = it->second;
      pending_.erase(it);
      if (pending.index < 0) {
        if (!event->accepted()) {
          ++rejected_;
          Print("keep-alive", -1.0, *event);
        }
        continue;
      }
      const GestureCommand& g = gesture_[static_cast<size_t>(pending.index)];
      if (event->accepted()) {
        ++accepted_;
        if (g.command_kind == msg::COMMAND_PAUSE) clock_.Paused(event->sim_time_s(), Clock::now());
        if (g.command_kind == msg::COMMAND_RESUME) clock_.Resumed(pending.gesture_s, event->sim_time_s());
      } else {
        ++rejected_;
      }
      Print(g.kind, g.time_s, *event);
    }
  }

  bool AllAnswered() const { return Unanswered() == 0; }
  int Unanswered() const {
    return static_cast<int>(std::count_if(pending_.begin(), pending_.end(),
                                          [](const auto& p) { return p.second.index >= 0; }));
  }

  // Gives control back (the server stops any motion still in force).
  void Release() {
    const msg::Command release = link_->Make(msg::COMMAND_RELEASE_CONTROL);
    link_->Write(release);
    const Clock::time_point deadline = Clock::now() + std::chrono::seconds(1);
    while (const auto event = link_->NextEvent(deadline)) {
      if (link_->Answers(*event, release.sequence_number())) return;
    }
  }

  void Print(const std::string& what, double t_s, const msg::Event& event) {
    if (json_) {
      nlohmann::json line = {{"kind", what}, {"answer", ToJson(event)}};
      if (t_s >= 0.0) line["t_s"] = t_s;
      std::cout << line.dump() << std::endl;
    } else {
      std::ostringstream head;
      if (t_s >= 0.0) head << "t=" << std::fixed << std::setprecision(3) << t_s << " s ";
      std::cout << head.str() << what << ": " << FormatLine(event) << std::endl;
    }
  }

  void PrintSummary(int unanswered) {
    if (json_) {
      std::cout << nlohmann::json{{"summary",
                                   {{"commands", gesture_.size()},
                                    {"accepted", accepted_},
                                    {"rejected", rejected_},
                                    {"unanswered", unanswered},
                                    {"keep_alive_resends", resends_}}}}
                       .dump()
                << std::endl;
    } else {
      std::cout << "gesture: " << gesture_.size() << " commands, " << accepted_ << " accepted, " << rejected_
                << " rejected, " << unanswered << " unanswered, " << resends_ << " keep-alive resends" << std::endl;
    }
  }

  LiveLink* link_;
  const std::vector<GestureCommand>& gesture_;
  const bool json_;
  const double wait_settle_s_;
  const double timeout_s_;
  GestureClock clock_;
  MotionInForce motion_;
  std::map<uint64_t, Pending> pending_;
  int accepted_ = 0, rejected_ = 0, resends_ = 0;
};

double SecondsOption(const ParsedArgs& parsed, const std::string& name, double fallback) {
  const auto text = parsed.Value(name);
  if (!text) return fallback;
  const double value = ParseNumber(*text, "--" + name);
  if (!std::isfinite(value) || value < 0.0 || value > 86400.0) {
    throw UsageError("--" + name + ": expected a number of seconds within 0..86400, got '" + *text + "'");
  }
  return value;
}

}  // namespace

std::string GestureHelp() {
  std::ostringstream out;
  out << "Usage: coilsim gesture FILE [OPTIONS]\n\n"
         "Plays a gesture file (the timed command list of the batch mode, docs/case-format.md) against\n"
         "a live server: asks for the operator role, then sends each command when the gesture time\n"
         "reaches its t_s. Gesture time is the server's simulated time since the start (from the state\n"
         "stream, extrapolated by at most 50 ms between states); while a pause of the gesture is in\n"
         "force it runs on the wall clock, as the batch mode's simulated time does. A push, target,\n"
         "roll or tip move in force is resent every 0.5 s (the server stops a controller that is\n"
         "silent for 2 s). Each answer is printed as it arrives. At the end control is released,\n"
         "which stops any motion still in force. Speeds above the server's maximum are rejected\n"
         "(the batch mode clamps them).\n"
         "Exit code: 0 every command accepted, 1 a command was rejected or the server stopped this\n"
         "client (deadman, instructor), 2 usage error or bad gesture file, 3 no server or no answer,\n"
         "4 DDS error.\n\nOptions:\n"
      << FormatOptions(GestureOptionSpecs());
  return out.str();
}

int RunGesture(const std::vector<std::string>& args) {
  const ParsedArgs parsed = ParseArgs(args, GestureOptionSpecs());
  if (parsed.help()) {
    std::cout << GestureHelp();
    return kExitOk;
  }
  const auto& positionals = parsed.positionals();
  if (positionals.empty()) throw UsageError("missing FILE (a gesture JSON file)");
  if (positionals.size() > 1) throw UsageError("unexpected argument '" + positionals[1] + "'");
  const CommonOptions common = ReadCommonOptions(parsed);
  const double wait_settle_s = SecondsOption(parsed, "wait-settle", 0.0);
  const double timeout_s = SecondsOption(parsed, "timeout", kDefaultTimeoutS);
  std::vector<GestureCommand> gesture;
  std::string error;
  if (!LoadGestureFile(positionals[0], &gesture, &error)) throw UsageError(error);
  LiveLink link(common, "coilsim-gesture");
  Player player(&link, gesture, parsed.Has("json"), wait_settle_s, timeout_s);
  return player.Run();
}

}  // namespace coilsim::cli
