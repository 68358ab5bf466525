// coilsim-server: the simulation server. Live mode (the default) runs the
// real-time loop and its DDS topics until SIGINT / SIGTERM; batch mode runs a
// case as fast as possible without DDS and writes a result JSON; replay mode
// re-runs a live session's log in lockstep.
#include <atomic>
#include <climits>
#include <cmath>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "coilsim/version.h"
#include "server/batch.h"
#include "server/live_server.h"
#include "server/session_log.h"

namespace {

std::atomic<bool> g_stop{false};
extern "C" void OnSignal(int) { g_stop.store(true); }

void PrintUsage(FILE* out) {
  std::fprintf(out,
               "coilsim-server %s - coil embolization simulation server\n\n"
               "Usage:\n"
               "  coilsim-server [--case CASE.json] [--domain N] [--session NAME] [live options]\n"
               "  coilsim-server --batch [--case CASE.json] --result RESULT.json [--gesture GESTURE.json]\n"
               "  coilsim-server --replay SESSION.jsonl --result RESULT.json [--case CASE.json]\n"
               "  coilsim-server --help | --version\n\n"
               "Live mode (the default) runs the real-time loop and publishes the coil on DDS until\n"
               "SIGINT or SIGTERM (docs/server.md, docs/topics.md):\n"
               "  --domain N               DDS domain id, 0..232 (default 0)\n"
               "  --session NAME           session name = DDS partition coilsim.NAME (default 'default')\n"
               "  --transport loopback|lan loopback: 127.0.0.1 only (default); lan: every interface\n"
               "  --instructor ID          a client id allowed the instructor role (repeatable; without\n"
               "                           any, every client may take it)\n"
               "  --silence-timeout-s S    stop the coil when the controller sends nothing for S s while\n"
               "                           it moves (default 2; 0 disables)\n"
               "  --state-rate-hz F        minimum state rate (default 60)\n"
               "  --session-log FILE       the session log (default coilsim-session-NAME-UTC.jsonl here)\n"
               "  --no-session-log         do not write one\n"
               "  --duration-s S           stop after S s of wall time (default: run until a signal)\n\n"
               "Batch and replay:\n"
               "  --batch            run the case as fast as possible, without DDS, and write RESULT.json\n"
               "  --replay FILE      re-run a session log in lockstep (commands at their step indices)\n"
               "                     and report whether the final nodes match the live run bit for bit\n"
               "  --case FILE        case file (docs/case-format.md); default in batch mode: the built-in\n"
               "                     free-space case (below); in live mode: the built-in phantom\n"
               "                     (server/cases/phantom-sphere.json: a 40 mm 3D coil, 6 mm sphere)\n"
               "                     (100 mm helical coil, 6 mm loops, 200 beams, free space)\n"
               "  --result FILE      where to write the batch result (JSON)\n"
               "  --gesture FILE     timed commands (push, pull, stop, target, rotate, tip, pause,\n"
               "                     resume, reset, next-coil, detach); default: push the coil at the\n"
               "                     case's push speed until fully deployed, then let it settle\n"
               "  --timeline FILE    also write one CSV row per step (contacts, solver, step time,\n"
               "                     penetrations; docs/case-format.md)\n"
               "  --export-dir DIR   also write DIR/coil.vtk (final coil, VTK polyline) and, with a\n"
               "                     wall, DIR/wall.vtp, for ParaView\n"
               "  --fluoro-png FILE  also write the simulated fluoroscopic view of the final state (docs/metrics.md)\n"
               "  --view-lao-deg A   C-arm angle of that view and of cesr_2d: LAO > 0, RAO < 0 (default 0)\n"
               "  --view-cra-deg B   C-arm angle: CRA > 0, CAU < 0 (default 0)\n"
               "  --coverage-distance-mm D  CESR coverage distance (default 0.25)\n\n"
               "Cases shipped with the sources: server/cases/*.json\n",
               coilsim::kVersion);
}

int Fail(const std::string& message) {
  std::fprintf(stderr, "coilsim-server: %s\n", message.c_str());
  return 2;
}


bool WriteJson(const std::string& path, const nlohmann::json& json, std::string* error) {
  std::ofstream out(path);
  if (out) {
    out << json.dump(1) << "\n";
    out.close();
  }
  if (!out) {
    *error = "cannot write " + path;
    return false;
  }
  return true;
}

bool ParseNumber(const std::string& text, double* out) {
  char* end = nullptr;
  *out = std::strtod(text.c_str(), &end);
  return end != text.c_str() && *end == '\0' && std::isfinite(*out);
}

// Loads a case file (or the built-in case) and keeps its JSON for the session log.
bool LoadCaseWithJson(const std::string& path, bool live, coilsim::server::Case* c, nlohmann::json* json,
                      std::string* base_dir, std::string* error) {
  if (path.empty()) {
    *json = nlohmann::json::parse(live ? coilsim::server::DefaultPhantomCaseJson() : coilsim::server::DefaultCaseJson());
    *base_dir = ".";
    if (!coilsim::server::ParseCase(*json, ".", c, error)) {
      *error = "built-in case: " + *error;
      return false;
    }
    return true;
  }
  return coilsim::server::LoadCase(path, c, error, json, base_dir);
}

int RunReplayMode(const std::string& log_path, const std::string& case_path, const std::string& result_path) {
  coilsim::server::SessionRecord record;
  std::string error;
  if (!coilsim::server::LoadSessionLog(log_path, &record, &error)) return Fail(error);
  coilsim::server::Case c;
  if (case_path.empty()) {
    if (!coilsim::server::CaseFromLog(record, &c, &error)) return Fail(log_path + ": " + error);
  } else {
    nlohmann::json json;
    std::string base_dir;
    if (!LoadCaseWithJson(case_path, false, &c, &json, &base_dir, &error)) return Fail(error);
  }
  std::fprintf(stderr, "coilsim-server: replaying %zu commands of %s in lockstep (case '%s')\n",
               record.commands.size(), log_path.c_str(), c.name.c_str());
  const nlohmann::json result = coilsim::server::RunReplay(c, record);
  if (!WriteJson(result_path, result, &error)) return Fail(error);
  const std::string status = result.value("status", "?");
  std::fprintf(stderr, "coilsim-server: replay %s: %lld steps%s\n", status.c_str(),
               static_cast<long long>(result.value("steps", 0LL)),
               !result.contains("matches_live") ? " (the log has no end line to compare with)"
               : result["matches_live"].get<bool>() ? ", final nodes identical to the live run"
                                                     : ", final nodes DIFFER from the live run");
  if (status != "ok") return 1;
  return result.contains("matches_live") && !result["matches_live"].get<bool>() ? 1 : 0;
}

std::string DefaultLogPath(const std::string& session) {
  const std::time_t now = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&now, &tm);
  char stamp[32];
  std::strftime(stamp, sizeof(stamp), "%Y%m%dT%H%M%SZ", &tm);
  return "coilsim-session-" + session + "-" + stamp + ".jsonl";
}

}  // namespace

int main(int argc, char** argv) {
  bool batch = false, no_log = false;
  coilsim::server::MetricsOptions metrics;  // --fluoro-png, --view-*-deg, --coverage-distance-mm
  std::string case_path, result_path, gesture_path, export_dir, replay_path, log_path, timeline_path;
  coilsim::server::LiveOptions live;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&](std::string* out) {
      if (i + 1 >= argc) return false;
      *out = argv[++i];
      return true;
    };
    std::string text;
    double number = 0.0;
    if (arg == "--help" || arg == "-h") {
      PrintUsage(stdout);
      return 0;
    } else if (arg == "--version") {
      std::printf("coilsim-server %s\n", coilsim::kVersion);
      return 0;
    } else if (arg == "--batch") {
      batch = true;
    } else if (arg == "--case") {
      if (!value(&case_path)) return Fail("--case needs a file");
    } else if (arg == "--result") {
      if (!value(&result_path)) return Fail("--result needs a file");
    } else if (arg == "--gesture") {
      if (!value(&gesture_path)) return Fail("--gesture needs a file");
    } else if (arg == "--fluoro-png" || arg == "--view-lao-deg" || arg == "--view-cra-deg" ||
               arg == "--coverage-distance-mm") {
      std::string v;
      if (!value(&v)) return Fail(arg + " needs a value");
      std::string why;
      if (!coilsim::server::ParseMetricsFlag(arg, v, &metrics, &why)) return Fail(why);
    } else if (arg == "--export-dir") {
      if (!value(&export_dir)) return Fail("--export-dir needs a folder");
    } else if (arg == "--replay") {
      if (!value(&replay_path)) return Fail("--replay needs a session log");
    } else if (arg == "--domain") {
      if (!value(&text) || !ParseNumber(text, &number) || number != std::floor(number) || number < 0 || number > 232) {
        return Fail("--domain needs an integer within 0..232");
      }
      live.domain_id = static_cast<int>(number);
    } else if (arg == "--session") {
      if (!value(&live.session) || live.session.empty()) return Fail("--session needs a non-empty name");
    } else if (arg == "--transport") {
      if (!value(&text) || !coilsim::dds::ParseTransport(text, &live.transport)) {
        return Fail("--transport needs 'loopback' or 'lan'");
      }
    } else if (arg == "--instructor") {
      if (!value(&text) || text.empty()) return Fail("--instructor needs a client id");
      live.instructors.push_back(text);
    } else if (arg == "--silence-timeout-s") {
      if (!value(&text) || !ParseNumber(text, &number) || number < 0.0) {
        return Fail("--silence-timeout-s needs a number of seconds >= 0");
      }
      live.silence_timeout_s = number;
    } else if (arg == "--state-rate-hz") {
      if (!value(&text) || !ParseNumber(text, &number) || number < 1.0 || number > 1000.0) {
        return Fail("--state-rate-hz needs a rate within 1..1000");
      }
      live.state_rate_hz = number;
    } else if (arg == "--duration-s") {
      if (!value(&text) || !ParseNumber(text, &number) || number <= 0.0) {
        return Fail("--duration-s needs a number of seconds > 0");
      }
      live.duration_s = number;
    } else if (arg == "--session-log") {
      if (!value(&log_path) || log_path.empty()) return Fail("--session-log needs a file");
    } else if (arg == "--no-session-log") {
      no_log = true;
    } else if (arg == "--timeline") {
      if (!value(&timeline_path)) return Fail("--timeline needs a file");
    } else {
      return Fail("unknown argument '" + arg + "' (see coilsim-server --help)");
    }
  }
  if (!replay_path.empty()) {
    if (batch) return Fail("--replay and --batch exclude each other");
    if (result_path.empty()) return Fail("--replay needs --result FILE");
    return RunReplayMode(replay_path, case_path, result_path);
  }

  coilsim::server::Case c;
  std::string error, base_dir;
  nlohmann::json case_json;
  if (!LoadCaseWithJson(case_path, !batch, &c, &case_json, &base_dir, &error)) return Fail(error);

  if (!batch) {
    live.case_json = case_json;
    live.case_source = case_path.empty() ? "built-in phantom" : case_path;
    live.case_base_dir = base_dir;
    if (!no_log) live.session_log_path = log_path.empty() ? DefaultLogPath(live.session) : log_path;
    struct sigaction action {};
    action.sa_handler = OnSignal;
    sigemptyset(&action.sa_mask);
    sigaction(SIGINT, &action, nullptr);
    sigaction(SIGTERM, &action, nullptr);
    return coilsim::server::RunLive(c, live, g_stop);
  }
  if (result_path.empty()) return Fail("--batch needs --result FILE");
  coilsim::server::BatchOptions options;
  options.metrics = metrics;
  options.timeline_path = timeline_path;
  if (!gesture_path.empty()) {
    options.has_gesture = true;
    if (!coilsim::server::LoadGesture(gesture_path, &options.gesture, &error)) return Fail(error);
  }
  std::fprintf(stderr, "coilsim-server: batch run of case '%s' (%zu coil(s), h = %g s)\n", c.name.c_str(),
               c.model.coils.size(), c.model.time_step_s);
  const nlohmann::json result = coilsim::server::RunBatch(c, options);
  if (!WriteJson(result_path, result, &error)) return Fail(error);
  const std::string status = result.value("status", "?");
  std::fprintf(stderr,
               "coilsim-server: %s: %lld steps, %.3f s simulated in %.3f s (real-time factor %.1f), "
               "deployed %.1f mm, step median %.3f ms, p99 %.3f ms\n",
               status.c_str(), static_cast<long long>(result.value("steps", 0LL)), result.value("sim_time_s", 0.0),
               result.value("wall_time_s", 0.0), result.value("real_time_factor", 0.0),
               1e3 * result.value("deployed_length_m", 0.0),
               result.contains("step_time_ms") ? result["step_time_ms"].value("median", 0.0) : 0.0,
               result.contains("step_time_ms") ? result["step_time_ms"].value("p99", 0.0) : 0.0);
  std::fprintf(stderr, "coilsim-server: result written to %s\n", result_path.c_str());
  if (!export_dir.empty()) {
    if (!coilsim::server::ExportFinalState(c, result, export_dir, &error)) return Fail(error);
    std::fprintf(stderr, "coilsim-server: VTK files written to %s\n", export_dir.c_str());
  }
  return status == "ok" ? 0 : 1;
}
