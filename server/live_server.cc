#include "server/live_server.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <limits>
#include <map>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <unordered_map>

#include "coilsim/dds_node.h"
#include "coilsim/msg/coil_statePubSubTypes.h"
#include "coilsim/msg/commandPubSubTypes.h"
#include "coilsim/msg/eventPubSubTypes.h"
#include "coilsim/msg/metricsPubSubTypes.h"
#include "coilsim/msg/scenePubSubTypes.h"
#include "coilsim/version.h"
#include "physics/step.h"
#include "server/command_gate.h"
#include "server/live_metrics.h"
#include "server/metrics_report.h"
#include "server/session_log.h"

namespace coilsim::server {
namespace {

namespace fdds = eprosima::fastdds::dds;
using Clock = std::chrono::steady_clock;
using physics::Vec3;

static_assert(static_cast<int>(msg::REASON_DEADMAN) == static_cast<int>(RejectReason::kDeadman));
static_assert(static_cast<int>(msg::REASON_SIMULATION_RECOVERED) ==
              static_cast<int>(RejectReason::kSimulationRecovered));
static_assert(static_cast<int>(msg::COMMAND_RELEASE_CONTROL) == static_cast<int>(WireKind::kReleaseControl));

using StateWriter = dds::Writer<msg::CoilState, msg::CoilStatePubSubType>;
using MetricsWriter = dds::Writer<msg::Metrics, msg::MetricsPubSubType>;
using SceneWriter = dds::Writer<msg::Scene, msg::ScenePubSubType>;
using EventWriter = dds::Writer<msg::Event, msg::EventPubSubType>;
using CommandReader = dds::Reader<msg::Command, msg::CommandPubSubType>;

struct QueuedCommand {
  msg::Command command;
  fdds::InstanceHandle_t writer;
};

struct LivelinessChange {
  fdds::InstanceHandle_t writer;
  int alive_change = 0;
};

// Filled by DDS listener threads, drained by the loop. Bounded: past the
// bound a command is dropped and counted (a reliable writer keeps at most 64
// unacknowledged samples anyway).
class Inbox {
 public:
  static constexpr size_t kMaxCommands = 4096;
  void Push(const msg::Command& command, const fdds::InstanceHandle_t& writer) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (commands_.size() >= kMaxCommands) {
      ++dropped_;
      return;
    }
    commands_.push_back({command, writer});
  }
  void Push(const LivelinessChange& change) {
    std::lock_guard<std::mutex> lock(mutex_);
    changes_.push_back(change);
  }
  // Swaps the queues with the (empty) vectors given, keeping capacities.
  int64_t Drain(std::vector<QueuedCommand>* commands, std::vector<LivelinessChange>* changes) {
    std::lock_guard<std::mutex> lock(mutex_);
    commands->swap(commands_);
    changes->swap(changes_);
    const int64_t dropped = dropped_;
    dropped_ = 0;
    return dropped;
  }

 private:
  std::mutex mutex_;
  std::vector<QueuedCommand> commands_;
  std::vector<LivelinessChange> changes_;
  int64_t dropped_ = 0;
};

msg::Vec3 ToMsg(const Vec3& v) {
  msg::Vec3 out;
  out.x(v.x());
  out.y(v.y());
  out.z(v.z());
  return out;
}

msg::Quat ToMsg(const physics::Quat& q) {
  msg::Quat out;
  out.w(q.w());
  out.x(q.x());
  out.y(q.y());
  out.z(q.z());
  return out;
}

msg::Pose ToMsg(const physics::CatheterPose& pose) {
  msg::Pose out;
  out.position(ToMsg(pose.tip_position_m));
  out.orientation(ToMsg(pose.tip_orientation));
  return out;
}

IncomingCommand FromMsg(const msg::Command& c) {
  IncomingCommand in;
  in.session = c.session();
  in.client_id = c.client_id();
  in.sequence_number = c.sequence_number();
  in.kind = static_cast<int32_t>(c.kind());
  in.value = c.value();
  const msg::Vec3& p = c.tip_pose().position();
  in.tip_position_m = Vec3(p.x(), p.y(), p.z());
  const msg::Quat& q = c.tip_pose().orientation();
  in.tip_orientation_wxyz[0] = q.w();
  in.tip_orientation_wxyz[1] = q.x();
  in.tip_orientation_wxyz[2] = q.y();
  in.tip_orientation_wxyz[3] = q.z();
  return in;
}

msg::CoilShape ShapeToMsg(physics::RestShapeKind kind) {
  switch (kind) {
    case physics::RestShapeKind::kStraight: return msg::COIL_SHAPE_STRAIGHT;
    case physics::RestShapeKind::kHelical: return msg::COIL_SHAPE_HELICAL;
    case physics::RestShapeKind::kThreeD: return msg::COIL_SHAPE_THREE_D;
  }
  return msg::COIL_SHAPE_STRAIGHT;
}

msg::Scene MakeScene(const Case& c, const std::string& session) {
  msg::Scene scene;
  scene.session(session);
  scene.case_name(c.name);
  for (const auto& v : c.wall_mesh.vertices_m) scene.wall_vertices().push_back(ToMsg(v));
  for (const auto& t : c.wall_mesh.triangles) {
    msg::Triangle tri;
    tri.a(static_cast<uint32_t>(t[0]));
    tri.b(static_cast<uint32_t>(t[1]));
    tri.c(static_cast<uint32_t>(t[2]));
    scene.wall_triangles().push_back(tri);
  }
  scene.neck_point(ToMsg(c.neck.point_m));
  scene.neck_normal(ToMsg(c.neck.normal));
  scene.catheter_tip(ToMsg(c.tip));
  for (const auto& coil : c.model.coils) {
    msg::CoilSpec spec;
    spec.shape(ShapeToMsg(coil.spec.shape.kind));
    spec.length_m(coil.length_m);
    spec.primary_diameter_m(coil.spec.primary_diameter_m);
    spec.loop_diameter_m(coil.spec.shape.loop_diameter_m);
    spec.pitch_m(coil.spec.shape.pitch_m);
    spec.element_count(static_cast<uint32_t>(coil.element_count));
    spec.young_modulus_pa(coil.spec.young_modulus_pa);
    spec.poisson_ratio(coil.spec.poisson_ratio);
    spec.density_kg_per_m3(coil.spec.density_kg_per_m3);
    scene.coils().push_back(spec);
  }
  scene.time_step_s(c.model.time_step_s);
  return scene;
}

// The box a commanded tip must stay in: the wall's bounding box (or, in free
// space, the initial tip and the longest coil around it), grown by the margin.
GateLimits MakeGateLimits(const Case& c) {
  GateLimits limits;
  limits.max_push_speed_m_per_s = c.model.max_push_speed_m_per_s;
  limits.max_rotation_rate_rad_per_s = c.model.max_rotation_rate_rad_per_s;
  Vec3 lo = c.tip.tip_position_m, hi = c.tip.tip_position_m;
  double margin_m = c.run.tip_margin_m;
  if (c.wall_mesh.vertices_m.empty()) {
    for (const auto& coil : c.model.coils) margin_m = std::max(margin_m, c.run.tip_margin_m + coil.length_m);
  }
  for (const auto& v : c.wall_mesh.vertices_m) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  limits.tip_box_min_m = lo - Vec3::Constant(margin_m);
  limits.tip_box_max_m = hi + Vec3::Constant(margin_m);
  return limits;
}

std::string UtcNow() {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char text[32];
  std::strftime(text, sizeof(text), "%Y-%m-%dT%H:%M:%SZ", &tm);
  return text;
}

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

class LiveLoop {
 public:
  LiveLoop(const Case& c, const LiveOptions& options, dds::Node* node)
      : c_(c),
        options_(options),
        h_(c.model.time_step_s),
        gate_(options.session, MakeGateLimits(c), options.instructors),
        state_writer_(node, dds::kStateTopic, dds::TopicKind::kState),
        metrics_writer_(node, dds::kMetricsTopic, dds::TopicKind::kMetrics),
        scene_writer_(node, dds::kSceneTopic, dds::TopicKind::kScene),
        event_writer_(node, dds::kEventTopic, dds::TopicKind::kEvent),
        command_reader_(
            node, dds::kCommandTopic, dds::TopicKind::kCommand,
            [this](const msg::Command& command, const fdds::SampleInfo& info) {
              inbox_.Push(command, info.publication_handle);
            },
            [this](const fdds::LivelinessChangedStatus& status) {
              inbox_.Push(LivelinessChange{status.last_publication_handle, status.alive_count_change});
            }),
        metrics_worker_(c) {
    const double k = std::floor(1.0 / (options.state_rate_hz * h_));
    publish_every_ = std::max<int64_t>(1, static_cast<int64_t>(k));
    step_times_s_.reserve(static_cast<size_t>(std::max(16.0, 2.0 / (options.metrics_rate_hz * h_))));
  }

  bool Init(std::string* error) {
    if (!physics::MakeSimData(c_.model, c_.tip, &data_, error)) return false;
    controls_ = InitialControls(c_.tip);
    if (!options_.session_log_path.empty()) {
      nlohmann::json header = {{"type", "header"},
                               {"format", "coilsim-session-log"},
                               {"version", 1},
                               {"server_version", kVersion},
                               {"session", options_.session},
                               {"case", c_.name},
                               {"case_source", options_.case_source},
                               {"case_base_dir", options_.case_base_dir},
                               {"case_json", options_.case_json},
                               {"time_step_s", h_},
                               {"started_utc", UtcNow()}};
      if (!log_.Open(options_.session_log_path, header, error)) return false;
    }
    if (!scene_writer_.Write(MakeScene(c_, options_.session))) {
      *error = "cannot publish the scene";
      return false;
    }
    return true;
  }

  void Run(const std::atomic<bool>& stop) {
    const Clock::time_point start = Clock::now();
    Clock::time_point anchor = start;
    int64_t ticks = 0;  // ticks of h since the anchor
    last_metrics_ = start;
    last_status_ = start;
    last_state_wall_ = start;
    metrics_sim_time_s_ = data_.time_s;
    while (!stop.load()) {
      if (options_.duration_s > 0.0 && Seconds(Clock::now() - start) >= options_.duration_s) break;
      ProcessInbox();
      CheckSilence();
      if (!controls_.paused) StepOnce();
      ++ticks;
      ++ticks_since_state_;
      const Clock::time_point now = Clock::now();
      if (publish_now_ || ticks_since_state_ >= publish_every_ ||
          Seconds(now - last_state_wall_) >= 1.0 / options_.state_rate_hz) {
        PublishState();
        ticks_since_state_ = 0;
        last_state_wall_ = now;
        publish_now_ = false;
      }
      if (Seconds(now - last_metrics_) >= 1.0 / options_.metrics_rate_hz) PublishMetrics(now);
      if (options_.print_status && Seconds(now - last_status_) >= 5.0) PrintStatus(now, start);
      const Clock::time_point target =
          anchor + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(ticks * h_));
      if (now < target) {
        std::this_thread::sleep_until(target);
      } else if (Seconds(now - target) > options_.max_lag_s) {
        anchor = now;
        ticks = 0;
        ++lag_resets_;
        if (Seconds(now - last_lag_notice_) >= 5.0 || lag_resets_ == 1) {
          last_lag_notice_ = now;
          Notice(RejectReason::kNone, "the simulation runs slower than real time (step median " +
                                          std::to_string(1e3 * last_median_s_) + " ms for h = " +
                                          std::to_string(1e3 * h_) + " ms); simulated time stays consistent");
        }
      }
    }
    PublishState();
    if (log_.is_open()) {
      log_.Append(EndLine(data_.step, data_.time_s, data_.active_coil, data_.coils[data_.active_coil].pose.x_m));
      log_.Close();
    }
    std::fprintf(stderr, "coilsim-server: stopped at step %lld (%.3f s simulated), %lld overruns, %lld commands "
                         "applied, %lld rejected\n",
                 static_cast<long long>(data_.step), data_.time_s, static_cast<long long>(overruns_),
                 static_cast<long long>(applied_), static_cast<long long>(rejected_));
  }

 private:
  void StepOnce() {
    AdvanceControls(c_.run.tip_limits, h_, &controls_);
    const int64_t recoveries = data_.counters.recoveries;
    const int64_t jammed = data_.counters.jammed_steps;
    const Clock::time_point t0 = Clock::now();
    physics::Step(c_.model, controls_.input, &data_);
    const double step_s = Seconds(Clock::now() - t0);
    last_step_s_ = step_s;
    if (step_s > h_) ++overruns_;
    if (step_times_s_.size() < step_times_s_.capacity()) step_times_s_.push_back(step_s);
    period_max_s_ = std::max(period_max_s_, step_s);
    if (data_.counters.recoveries > recoveries) {
      Notice(RejectReason::kSimulationRecovered,
             "a step failed (non-finite state or factorisation) and the last good state was restored");
    }
    // A jam lasts while the push goes on: one event when it starts.
    const bool now_jammed = data_.counters.jammed_steps > jammed;
    if (now_jammed && !jammed_) {
      Notice(RejectReason::kSimulationRecovered,
             "the coil is jammed: moving on would cross the wall or another coil, even in sub-steps; the "
             "feed holds, and steps stop short, until the push stops or reverses");
    }
    jammed_ = now_jammed;
  }

  void ProcessInbox() {
    commands_.clear();
    changes_.clear();
    const int64_t dropped = inbox_.Drain(&commands_, &changes_);
    if (dropped > 0) {
      Notice(RejectReason::kOutOfRange, std::to_string(dropped) + " commands dropped: more than " +
                                            std::to_string(Inbox::kMaxCommands) + " queued within one step");
    }
    for (const LivelinessChange& change : changes_) {
      if (change.alive_change >= 0) continue;
      auto it = writer_client_.find(change.writer);
      if (it == writer_client_.end()) continue;  // a writer that never sent a command
      const std::string client = it->second;
      writer_client_.erase(it);
      const bool moving = ControlsMoving(controls_, data_.catheter.deployed_length_m);
      if (gate_.ClientLost(client)) {
        if (moving) Apply(ControlCommand{ControlKind::kStopMotion, 0.0, {}}, "server", client, 0);
        Send(client, 0, false, RejectReason::kDeadman,
             "liveliness of '" + client + "' lost: " + (moving ? "the coil stopped, " : "") + "control released");
        std::fprintf(stderr, "coilsim-server: deadman: liveliness of '%s' lost at step %lld%s\n", client.c_str(),
                     static_cast<long long>(data_.step), moving ? ", motion stopped" : "");
      }
    }
    for (const QueuedCommand& queued : commands_) Handle(queued);
  }

  void Handle(const QueuedCommand& queued) {
    const IncomingCommand in = FromMsg(queued.command);
    GateContext context;
    context.active_coil_length_m = c_.model.coils[data_.active_coil].length_m;
    const Verdict verdict = gate_.Check(in, context);
    if (!verdict.accepted) {
      ++rejected_;
      Send(in.client_id, in.sequence_number, false, verdict.reason, verdict.text);
      return;
    }
    writer_client_[queued.writer] = in.client_id;
    last_heard_[in.client_id] = Clock::now();
    std::string text = verdict.text;
    if (verdict.has_control) {
      std::string why;
      if (!Apply(verdict.control, "client", in.client_id, in.sequence_number, &why)) {
        ++rejected_;
        Send(in.client_id, in.sequence_number, false, RejectReason::kInvalidState, why);
        return;
      }
    }
    if (verdict.stop_motion && ControlsMoving(controls_, data_.catheter.deployed_length_m)) {
      Apply(ControlCommand{ControlKind::kStopMotion, 0.0, {}}, "server", in.client_id, in.sequence_number);
    }
    ++applied_;
    Send(in.client_id, in.sequence_number, true, RejectReason::kNone, text);
    if (!verdict.revoked.empty()) {
      Send(verdict.revoked, 0, false, RejectReason::kNotInControl,
           "control taken by instructor '" + in.client_id + "'");
    }
  }

  // Applies a control change and logs it; false (nothing changed) when it
  // cannot apply now.
  bool Apply(const ControlCommand& command, const std::string& origin, const std::string& client, uint64_t sequence,
             std::string* why = nullptr) {
    std::string reason;
    const int64_t step = data_.step;
    const double time_s = data_.time_s;
    if (!ApplyControl(c_.model, c_.tip, command, &controls_, &data_, &reason)) {
      if (why != nullptr) *why = std::string(ControlKindName(command.kind)) + ": " + reason;
      return false;
    }
    if (log_.is_open() && !log_.Append(CommandLine(step, time_s, origin, client, sequence, command)) &&
        log_.failed_writes() == 1) {
      Notice(RejectReason::kNone, "the session log " + log_.path() +
                                      " could not be written (disk full?): the run goes on, its replay will be incomplete");
      std::fprintf(stderr, "coilsim-server: writing the session log %s failed\n", log_.path().c_str());
    }
    publish_now_ = true;  // the first state after a control change goes out at once (command-to-state latency)
    return true;
  }

  void CheckSilence() {
    if (options_.silence_timeout_s <= 0.0) return;
    const std::string& controller = gate_.controller();
    if (controller.empty() || !ControlsMoving(controls_, data_.catheter.deployed_length_m)) return;
    auto it = last_heard_.find(controller);
    if (it == last_heard_.end()) return;
    const double silent_s = Seconds(Clock::now() - it->second);
    if (silent_s <= options_.silence_timeout_s) return;
    const std::string client = controller;
    Apply(ControlCommand{ControlKind::kStopMotion, 0.0, {}}, "server", client, 0);
    Send(client, 0, false, RejectReason::kDeadman,
         "'" + client + "' sent nothing for " + std::to_string(silent_s) +
             " s while moving the coil (timeout " + std::to_string(options_.silence_timeout_s) +
             " s): the coil stopped; resend the command to go on");
    std::fprintf(stderr, "coilsim-server: deadman: '%s' silent for %.2f s, motion stopped at step %lld\n",
                 client.c_str(), silent_s, static_cast<long long>(data_.step));
  }

  void Send(const std::string& client, uint64_t sequence, bool accepted, RejectReason reason, const std::string& text) {
    event_.session(options_.session);
    event_.client_id(client);
    event_.sequence_number(sequence);
    event_.accepted(accepted);
    event_.reason(static_cast<msg::EventReason>(static_cast<int>(reason)));
    event_.text(text);
    event_.step(static_cast<uint64_t>(data_.step));
    event_.sim_time_s(data_.time_s);
    event_writer_.Write(event_);
  }

  void Notice(RejectReason reason, const std::string& text) { Send("", 0, reason == RejectReason::kNone, reason, text); }

  void PublishState() {
    const physics::CoilData& coil = data_.coils[data_.active_coil];
    const size_t n = coil.pose.x_m.size();
    auto& positions = state_.node_positions();
    auto& orientations = state_.node_orientations();
    positions.resize(n);
    orientations.resize(n);
    for (size_t i = 0; i < n; ++i) {
      positions[i] = ToMsg(coil.pose.x_m[i]);
      orientations[i] = ToMsg(coil.pose.q[i]);
    }
    state_.session(options_.session);
    state_.step(static_cast<uint64_t>(data_.step));
    state_.sim_time_s(data_.time_s);
    state_.coil_index(static_cast<uint32_t>(data_.active_coil));
    state_.deployed_length_m(data_.catheter.deployed_length_m);
    state_.coil_length_m(c_.model.coils[data_.active_coil].length_m);
    state_.contact_count(static_cast<uint32_t>(data_.contact_stats.count));
    state_.solver_iterations(static_cast<uint32_t>(data_.contact_stats.iterations));
    state_.solver_residual(data_.contact_stats.residual);
    state_.step_wall_time_s(last_step_s_);
    state_.paused(controls_.paused);
    state_.catheter_tip(ToMsg(data_.catheter.pose));
    state_.detached(coil.detached);
    state_writer_.Write(state_);
  }

  void PublishMetrics(Clock::time_point now) {
    const double wall_s = Seconds(now - last_metrics_);
    double median_s = 0.0;
    if (!step_times_s_.empty()) {
      auto mid = step_times_s_.begin() + static_cast<std::ptrdiff_t>(step_times_s_.size() / 2);
      std::nth_element(step_times_s_.begin(), mid, step_times_s_.end());
      median_s = *mid;
      last_median_s_ = median_s;
    }
    // Clinical metrics: the latest the worker finished (NaN before the first
    // one, and always without a sac); a new computation starts on the
    // current coils at most every 0.5 s.
    if (metrics_worker_.enabled() && Seconds(now - last_metrics_post_) >= 0.5 && !metrics_worker_.Busy()) {
      metrics_worker_.Post(DeployedCoils(c_.model, data_));
      last_metrics_post_ = now;
    }
    const MetricsWorker::Result clinical = metrics_worker_.Latest();
    metrics_.session(options_.session);
    metrics_.step(static_cast<uint64_t>(data_.step));
    metrics_.sim_time_s(data_.time_s);
    metrics_.cesr(clinical.cesr);
    metrics_.cesr_2d(clinical.cesr_2d);
    metrics_.packing_density(clinical.packing_density);
    metrics_.neck_coverage(clinical.neck_coverage);
    metrics_.real_time_factor(wall_s > 0.0 ? (data_.time_s - metrics_sim_time_s_) / wall_s : 0.0);
    metrics_.step_time_median_s(median_s);
    metrics_.step_time_max_s(period_max_s_);
    metrics_.overruns(static_cast<uint64_t>(overruns_));
    metrics_writer_.Write(metrics_);
    last_rtf_ = metrics_.real_time_factor();
    step_times_s_.clear();
    period_max_s_ = 0.0;
    last_metrics_ = now;
    metrics_sim_time_s_ = data_.time_s;
  }

  void PrintStatus(Clock::time_point now, Clock::time_point start) {
    last_status_ = now;
    std::fprintf(stderr,
                 "coilsim-server: t=%.1f s wall, step %lld, %.3f s simulated, real-time factor %.2f, step median "
                 "%.3f ms, deployed %.1f mm, contacts %d, controller '%s'%s\n",
                 Seconds(now - start), static_cast<long long>(data_.step), data_.time_s, last_rtf_,
                 1e3 * last_median_s_, 1e3 * data_.catheter.deployed_length_m, data_.contact_stats.count,
                 gate_.controller().c_str(), controls_.paused ? ", paused" : "");
  }

  const Case& c_;
  const LiveOptions& options_;
  const double h_;  // s
  CommandGate gate_;
  Inbox inbox_;
  SessionLog log_;
  physics::SimData data_;
  Controls controls_;
  StateWriter state_writer_;
  MetricsWriter metrics_writer_;
  SceneWriter scene_writer_;
  EventWriter event_writer_;
  CommandReader command_reader_;  // its callbacks use the members above
  MetricsWorker metrics_worker_;

  std::vector<QueuedCommand> commands_;
  std::vector<LivelinessChange> changes_;
  std::map<fdds::InstanceHandle_t, std::string> writer_client_;
  std::unordered_map<std::string, Clock::time_point> last_heard_;
  msg::CoilState state_;
  msg::Metrics metrics_;
  msg::Event event_;

  int64_t publish_every_ = 1;     // 1, steps between state samples
  int64_t ticks_since_state_ = 0;
  bool publish_now_ = false;      // a control changed: publish after this tick's step
  std::vector<double> step_times_s_;  // s, this metrics period
  double period_max_s_ = 0.0;         // s
  double last_step_s_ = 0.0;          // s
  double last_median_s_ = 0.0;        // s
  double last_rtf_ = 0.0;             // 1
  double metrics_sim_time_s_ = 0.0;   // s
  int64_t overruns_ = 0, lag_resets_ = 0, applied_ = 0, rejected_ = 0;
  bool jammed_ = false;  // the last step was undone as jammed (one event per jam)
  Clock::time_point last_metrics_, last_status_, last_state_wall_, last_lag_notice_, last_metrics_post_;
};

}  // namespace

int RunLive(const Case& c, const LiveOptions& options, const std::atomic<bool>& stop) {
  try {
    dds::ParticipantOptions participant;
    participant.name = "coilsim-server/" + options.session;
    participant.transport = options.transport;
    dds::Node node(options.domain_id, options.session, participant);
    auto loop = std::make_unique<LiveLoop>(c, options, &node);
    std::string error;
    if (!loop->Init(&error)) {
      std::fprintf(stderr, "coilsim-server: %s\n", error.c_str());
      return 4;
    }
    std::fprintf(stderr,
                 "coilsim-server: live session '%s' on DDS domain %d (%s), case '%s', h = %g ms%s%s\n",
                 options.session.c_str(), options.domain_id, dds::TransportName(options.transport), c.name.c_str(),
                 1e3 * c.model.time_step_s, options.session_log_path.empty() ? "" : ", session log ",
                 options.session_log_path.c_str());
    std::thread thread([&loop, &stop] { loop->Run(stop); });
    thread.join();
    loop.reset();  // endpoints before the participant
  } catch (const dds::DdsError& e) {
    std::fprintf(stderr, "coilsim-server: DDS: %s\n", e.what());
    return 4;
  }
  return 0;
}

}  // namespace coilsim::server
