#include "control.h"

#include <poll.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <map>
#include <optional>
#include <sstream>

#include "exit_codes.h"
#include "live_link.h"
#include "names.h"
#include "terminal.h"

namespace coilsim::cli {
namespace {

using Clock = std::chrono::steady_clock;

constexpr double kKeepAlivePeriodS = 0.5;  // s, resend period of a push or roll (server deadman: 2 s)
constexpr double kNudgeM = 0.5e-3;         // m, catheter-tip step per key press
constexpr double kPi = 3.14159265358979323846;
constexpr double kRadianPerDegree = kPi / 180.0;
constexpr int kFallbackColumns = 120;
constexpr char kCtrlC = 0x03;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

struct ControlSettings {
  double speed_step_m_per_s = 1e-3;              // m/s per w / s press
  double rotation_step_rad_per_s = 10.0 * kRadianPerDegree;  // rad/s per a / d press
  double status_period_s = 0.1;                  // s between status redraws
};

std::vector<OptionSpec> ControlOptionSpecs() {
  std::vector<OptionSpec> specs = {
      {"speed-step-mm-per-s", "V", "push speed change per w / s (Up / Down) press, mm/s (default 1)"},
      {"rotation-step-deg-per-s", "R", "rotation rate change per a / d (Left / Right) press, deg/s (default 10)"},
      {"status-rate-hz", "F", "status line redraws per second, 5..50 (default 10)"},
  };
  for (auto& spec : CommonOptionSpecs()) specs.push_back(spec);
  return specs;
}

std::string Fixed(double value, int decimals, bool sign = false) {
  if (!std::isfinite(value)) return "n/a";
  char text[64];
  std::snprintf(text, sizeof(text), sign ? "%+.*f" : "%.*f", decimals, value);
  return text;
}

// One interactive session: key presses in, commands out, answers and state
// into the status line. Runs on the main thread only.
class ControlSession {
 public:
  ControlSession(LiveLink* link, const ControlSettings& settings) : link_(link), settings_(settings) {}

  bool quit() const { return quit_; }

  void OnKey(const KeyPress& key) {
    hint_.clear();
    if (key.kind == KeyPress::kUp) return ChangePush(+1);
    if (key.kind == KeyPress::kDown) return ChangePush(-1);
    if (key.kind == KeyPress::kLeft) return ChangeRotation(-1);
    if (key.kind == KeyPress::kRight) return ChangeRotation(+1);
    switch (key.c) {
      case 'w': return ChangePush(+1);
      case 's': return ChangePush(-1);
      case 'a': return ChangeRotation(-1);
      case 'd': return ChangeRotation(+1);
      case ' ': return Stop();
      case 'p': {
        const auto& state = link_->LatestState();
        const bool paused = state ? state->paused : false;
        return Send(paused ? msg::COMMAND_RESUME : msg::COMMAND_PAUSE, 0.0, paused ? "resume" : "pause");
      }
      case 'x': hint_ = "reset: press X (capital)"; return;
      case 'X': return Send(msg::COMMAND_RESET, 0.0, "reset");
      case 'n': return Send(msg::COMMAND_NEXT_COIL, 0.0, "next coil");
      case 'D': return Send(msg::COMMAND_DETACH, 0.0, "detach");
      case 'i': return Nudge(0, +1);
      case 'k': return Nudge(0, -1);
      case 'l': return Nudge(1, +1);
      case 'j': return Nudge(1, -1);
      case 'u': return Nudge(2, +1);
      case 'o': return Nudge(2, -1);
      case 'c': return RequestControl();
      case 'q':
      case kCtrlC: quit_ = true; return;
      default: {
        const unsigned char c = static_cast<unsigned char>(key.c);
        hint_ = (c >= 0x20 && c < 0x7f ? std::string("key '") + key.c + "'" : "that key") +
                ": no action (--help lists the keys)";
      }
    }
  }

  // Called every loop turn: answers, the automatic control request, keep-alive.
  void Tick(Clock::time_point now) {
    while (const auto event = link_->NextEvent(now)) OnEvent(*event);
    if (!requested_once_ && link_->ServerSeen()) {
      requested_once_ = true;
      RequestControl();
    }
    const auto& state = link_->LatestState();
    if (state && !tip_target_ && state->step > tip_valid_after_step_) tip_target_ = state->catheter_tip;
    const bool moving = push_m_per_s_ != 0.0 || rotation_rad_per_s_ != 0.0;
    if (role_ == Role::kOperator && moving && Seconds(now - last_motion_sent_) >= kKeepAlivePeriodS) {
      if (push_m_per_s_ != 0.0) Send(msg::COMMAND_PUSH_SPEED, push_m_per_s_, "push (keep-alive)");
      if (rotation_rad_per_s_ != 0.0) Send(msg::COMMAND_ROTATION_RATE, rotation_rad_per_s_, "roll (keep-alive)");
    }
  }

  // Gives control back before quitting (the server stops the coil) and waits
  // briefly for the answer.
  void Release() {
    if (role_ != Role::kOperator || !link_->ServerSeen()) return;
    const msg::Command release = link_->Make(msg::COMMAND_RELEASE_CONTROL);
    link_->Write(release);
    const auto deadline = Clock::now() + std::chrono::milliseconds(500);
    while (const auto event = link_->NextEvent(deadline)) {
      if (!link_->Answers(*event, release.sequence_number())) continue;
      if (event->accepted()) role_ = Role::kObserver;
      return;
    }
  }

  std::string StatusLine() {
    const auto& state = link_->LatestState();
    const auto& metrics = link_->LatestMetrics();
    std::ostringstream line;
    if (!state) {
      line << "waiting for a server on domain " << link_->options().domain << ", session '"
           << link_->options().session << "' ... (q quits)";
    } else {
      line << "deployed " << Fixed(1e3 * state->deployed_length_m, 2) << "/" << Fixed(1e3 * state->coil_length_m, 1)
           << " mm | push " << Fixed(1e3 * push_m_per_s_, 1, true) << " mm/s | roll "
           << Fixed(rotation_rad_per_s_ / kRadianPerDegree, 0, true) << " deg/s | contacts " << state->contact_count
           << " | RTF " << (metrics ? Fixed(metrics->real_time_factor(), 2) : "n/a") << " | CESR "
           << (metrics ? Fixed(metrics->cesr(), 3) : "n/a") << " | PD "
           << (metrics ? Fixed(metrics->packing_density(), 3) : "n/a") << " | t " << Fixed(state->sim_time_s, 1)
           << " s | " << RoleText() << (state->paused ? " | PAUSED" : "") << (state->detached ? " | detached" : "")
           << (state->coil_index > 0 ? " | coil " + std::to_string(state->coil_index + 1) : "");
    }
    if (!hint_.empty()) line << " | " << hint_;
    line << " | last rejected: " << (last_rejected_.empty() ? "none" : last_rejected_);
    return line.str();
  }

 private:
  enum class Role { kObserver, kRequested, kOperator };

  struct Pending {
    msg::CommandKind kind;
    double value;
    std::string label;
  };

  std::string RoleText() const {
    switch (role_) {
      case Role::kObserver: return "observer (c: request control)";
      case Role::kRequested: return "requesting control";
      case Role::kOperator: return "in control (operator)";
    }
    return "";
  }

  void RequestControl() {
    if (role_ != Role::kOperator) role_ = Role::kRequested;
    Send(msg::COMMAND_REQUEST_CONTROL, msg::ROLE_OPERATOR, "request control");
  }

  void ChangePush(int sign) {
    push_m_per_s_ = std::round((push_m_per_s_ + sign * settings_.speed_step_m_per_s) * 1e9) / 1e9;
    Send(msg::COMMAND_PUSH_SPEED, push_m_per_s_, "push");
  }

  void ChangeRotation(int sign) {
    rotation_rad_per_s_ = std::round((rotation_rad_per_s_ + sign * settings_.rotation_step_rad_per_s) * 1e12) / 1e12;
    Send(msg::COMMAND_ROTATION_RATE, rotation_rad_per_s_, "roll");
  }

  void Stop() {
    push_m_per_s_ = 0.0;
    Send(msg::COMMAND_PUSH_SPEED, 0.0, "stop");
    if (rotation_rad_per_s_ != 0.0 || accepted_rotation_ != 0.0) {
      rotation_rad_per_s_ = 0.0;
      Send(msg::COMMAND_ROTATION_RATE, 0.0, "stop roll");
    }
  }

  // axis 0: y, 1: x, 2: z (world frame W).
  void Nudge(int axis, int sign) {
    if (!tip_target_) {
      hint_ = "no catheter tip known yet";
      return;
    }
    msg::Vec3& p = tip_target_->position();
    const double d = sign * kNudgeM;
    if (axis == 0) p.y(p.y() + d);
    if (axis == 1) p.x(p.x() + d);
    if (axis == 2) p.z(p.z() + d);
    msg::Command command = link_->Make(msg::COMMAND_TIP_POSE);
    command.tip_pose(*tip_target_);
    const char* names[] = {"y", "x", "z"};
    Write(command, std::string("tip ") + (sign > 0 ? "+" : "-") + names[axis]);
  }

  void Send(msg::CommandKind kind, double value, const std::string& label) {
    Write(link_->Make(kind, value), label);
  }

  void Write(const msg::Command& command, const std::string& label) {
    if (!link_->ServerSeen()) {
      hint_ = "no server yet: '" + label + "' not sent";
      return;
    }
    pending_[command.sequence_number()] = Pending{command.kind(), command.value(), label};
    latest_sent_[command.kind()] = command.sequence_number();
    link_->Write(command);
    if (command.kind() == msg::COMMAND_PUSH_SPEED || command.kind() == msg::COMMAND_ROTATION_RATE) {
      last_motion_sent_ = Clock::now();
    }
  }

  std::string Describe(const Pending& p) const {
    switch (p.kind) {
      case msg::COMMAND_PUSH_SPEED: return p.label + " " + Fixed(1e3 * p.value, 1, true) + " mm/s";
      case msg::COMMAND_ROTATION_RATE: return p.label + " " + Fixed(p.value / kRadianPerDegree, 0, true) + " deg/s";
      default: return p.label;
    }
  }

  void OnEvent(const msg::Event& event) {
    if (event.client_id() != link_->options().client_id) return;
    if (event.sequence_number() == 0) {  // a notice to us: deadman or control taken
      push_m_per_s_ = accepted_push_ = 0.0;  // the server stopped the coil
      rotation_rad_per_s_ = accepted_rotation_ = 0.0;
      if (event.reason() == msg::REASON_NOT_IN_CONTROL || event.text().find("released") != std::string::npos) {
        role_ = Role::kObserver;
      }
      last_rejected_ = std::string("server: ") + EventReasonName(event.reason()) + ": " + event.text();
      return;
    }
    const auto it = pending_.find(event.sequence_number());
    if (it == pending_.end()) return;
    const Pending p = it->second;
    pending_.erase(it);
    const bool latest = latest_sent_[p.kind] == event.sequence_number();
    if (!event.accepted()) {
      last_rejected_ = Describe(p) + ": " + EventReasonName(event.reason()) + ": " + event.text();
      if (p.kind == msg::COMMAND_REQUEST_CONTROL && role_ == Role::kRequested) role_ = Role::kObserver;
      if (event.reason() == msg::REASON_NOT_IN_CONTROL) role_ = Role::kObserver;
      if (latest && p.kind == msg::COMMAND_PUSH_SPEED) push_m_per_s_ = accepted_push_;
      if (latest && p.kind == msg::COMMAND_ROTATION_RATE) rotation_rad_per_s_ = accepted_rotation_;
      if (latest && p.kind == msg::COMMAND_TIP_POSE) tip_target_ = accepted_tip_;
      return;
    }
    switch (p.kind) {
      case msg::COMMAND_REQUEST_CONTROL: role_ = Role::kOperator; break;
      case msg::COMMAND_RELEASE_CONTROL: role_ = Role::kObserver; break;
      case msg::COMMAND_PUSH_SPEED: accepted_push_ = p.value; break;
      case msg::COMMAND_ROTATION_RATE: accepted_rotation_ = p.value; break;
      case msg::COMMAND_TIP_POSE: accepted_tip_ = tip_target_; break;
      case msg::COMMAND_RESET:  // the case starts again: nothing moves, the tip goes back
        push_m_per_s_ = accepted_push_ = 0.0;
        rotation_rad_per_s_ = accepted_rotation_ = 0.0;
        tip_target_.reset();
        accepted_tip_.reset();
        tip_valid_after_step_ = event.step();
        break;
      case msg::COMMAND_NEXT_COIL:
      case msg::COMMAND_DETACH: push_m_per_s_ = accepted_push_ = 0.0; break;  // the server stops the feed
      default: break;
    }
  }

  LiveLink* link_;
  const ControlSettings settings_;
  bool quit_ = false;
  bool requested_once_ = false;
  Role role_ = Role::kObserver;
  double push_m_per_s_ = 0.0, accepted_push_ = 0.0;              // m/s: as set by keys / as last accepted
  double rotation_rad_per_s_ = 0.0, accepted_rotation_ = 0.0;    // rad/s
  std::optional<msg::Pose> tip_target_, accepted_tip_;           // m / 1, in W
  uint64_t tip_valid_after_step_ = 0;  // the tip target is read again from a state after this step
  Clock::time_point last_motion_sent_;
  std::map<uint64_t, Pending> pending_;
  std::map<msg::CommandKind, uint64_t> latest_sent_;
  std::string last_rejected_, hint_;
};

void Draw(const std::string& line) {
  const size_t width = static_cast<size_t>(TerminalColumns(STDOUT_FILENO, kFallbackColumns));
  const std::string shown = line.size() + 1 > width ? line.substr(0, width > 1 ? width - 1 : 0) : line;
  std::fputs(("\r" + shown + "\x1b[K").c_str(), stdout);
  std::fflush(stdout);
}

// The interactive loop; `terminal` is in raw mode for its whole duration.
int Interact(LiveLink* link, const ControlSettings& settings) {
  RawTerminal terminal(STDIN_FILENO);
  if (!terminal.ok()) {
    std::cerr << "coilsim control: " << terminal.error() << '\n';
    return kExitUsage;
  }
  std::printf("coilsim control: session '%s' on domain %d as '%s'. w/s push, space stop, a/d roll, p pause, "
              "q quit (--help: all keys)\n",
              link->options().session.c_str(), link->options().domain, link->options().client_id.c_str());
  ControlSession session(link, settings);
  KeyDecoder decoder;
  Clock::time_point next_draw = Clock::now();
  const auto draw_period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(settings.status_period_s));
  while (!session.quit() && StopSignal() == 0) {
    struct pollfd input = {STDIN_FILENO, POLLIN, 0};
    const int ready = poll(&input, 1, 10);
    if (ready > 0) {
      char bytes[64];
      const ssize_t n = read(STDIN_FILENO, bytes, sizeof(bytes));
      if (n <= 0) break;  // end of input or the terminal went away: quit
      for (const KeyPress& key : decoder.Feed(bytes, static_cast<size_t>(n))) {
        session.OnKey(key);
        if (session.quit()) break;
      }
    }
    const Clock::time_point now = Clock::now();
    session.Tick(now);
    if (now >= next_draw) {  // on a fixed schedule, so the rate is the one asked for
      Draw(session.StatusLine());
      next_draw += draw_period;
      if (next_draw < now) next_draw = now + draw_period;
    }
  }
  session.Release();
  Draw(session.StatusLine());
  std::fputs("\n", stdout);
  std::fflush(stdout);
  return kExitOk;
}

double PositiveOption(const ParsedArgs& parsed, const std::string& name, double fallback, double max) {
  const auto text = parsed.Value(name);
  if (!text) return fallback;
  const double value = ParseNumber(*text, "--" + name);
  if (!std::isfinite(value) || value <= 0.0 || value > max) {
    throw UsageError("--" + name + ": expected a number in (0, " + Fixed(max, 0) + "], got '" + *text + "'");
  }
  return value;
}

}  // namespace

std::string ControlHelp() {
  std::ostringstream out;
  out << "Usage: coilsim control [OPTIONS]\n\n"
         "Interactive control of a live server from a terminal. Asks for the operator role at the\n"
         "start, then turns key presses into commands and redraws a status line in place: deployed\n"
         "length, push speed, roll rate, contacts, real-time factor, CESR and packing density (n/a\n"
         "until computed), simulated time, this client's role, and the last rejected command with\n"
         "the server's reason. A push or roll in force is resent every 0.5 s (the server stops a\n"
         "controller that is silent for 2 s, and stops the coil when this process goes away).\n"
         "Needs a terminal on stdin (exit 2 otherwise); the terminal is restored on every exit.\n\n"
         "Keys:\n"
         "  w / Up        push speed + one step (negative speeds pull)\n"
         "  s / Down      push speed - one step\n"
         "  space         stop (push speed 0, roll 0)\n"
         "  a / Left      roll rate - one step (about the catheter axis)\n"
         "  d / Right     roll rate + one step\n"
         "  p             pause / resume\n"
         "  X             reset the case (capital X; a lower-case x only shows this hint)\n"
         "  n             next coil (after detach)\n"
         "  D             detach the coil (capital D; once fully deployed)\n"
         "  i / k         catheter tip +0.5 mm / -0.5 mm along world y\n"
         "  l / j         catheter tip +0.5 mm / -0.5 mm along world x\n"
         "  u / o         catheter tip +0.5 mm / -0.5 mm along world z\n"
         "  c             request control (operator); done once automatically at the start\n"
         "  q / Ctrl-C    quit (control is released first; the server stops the coil)\n\n"
         "Exit code: 0 after q, Ctrl-C, SIGINT, SIGTERM or SIGHUP; 2 usage error or no terminal;\n"
         "4 DDS error.\n\nOptions:\n"
      << FormatOptions(ControlOptionSpecs());
  return out.str();
}

int RunControl(const std::vector<std::string>& args) {
  const ParsedArgs parsed = ParseArgs(args, ControlOptionSpecs());
  if (parsed.help()) {
    std::cout << ControlHelp();
    return kExitOk;
  }
  if (!parsed.positionals().empty()) throw UsageError("unexpected argument '" + parsed.positionals()[0] + "'");
  const CommonOptions common = ReadCommonOptions(parsed);
  ControlSettings settings;
  settings.speed_step_m_per_s = 1e-3 * PositiveOption(parsed, "speed-step-mm-per-s", 1.0, 50.0);
  settings.rotation_step_rad_per_s = kRadianPerDegree * PositiveOption(parsed, "rotation-step-deg-per-s", 10.0, 360.0);
  const double rate_hz = PositiveOption(parsed, "status-rate-hz", 10.0, 50.0);
  if (rate_hz < 5.0) throw UsageError("--status-rate-hz: expected 5..50");
  settings.status_period_s = 1.0 / rate_hz;
  if (!isatty(STDIN_FILENO)) {
    std::cerr << "coilsim control: stdin is not a terminal; the interactive mode reads key presses from a\n"
                 "terminal (for scripts use 'coilsim send' or 'coilsim gesture')\n";
    return kExitUsage;
  }
  LiveLink link(common, "coilsim-control");
  try {
    return Interact(&link, settings);
  } catch (const dds::DdsError&) {
    throw;  // the terminal was restored while the exception left Interact
  } catch (const std::exception& error) {
    std::cerr << "coilsim control: " << error.what() << '\n';
    return kExitRejected;
  }
}

}  // namespace coilsim::cli
