// coilsim-server: the simulation server. Batch mode runs a case as fast as
// possible without DDS and writes a result JSON.
#include <cstdio>
#include <cstring>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "coilsim/version.h"
#include "server/batch.h"

namespace {

void PrintUsage(FILE* out) {
  std::fprintf(out,
               "coilsim-server %s - coil embolization simulation server\n\n"
               "Usage:\n"
               "  coilsim-server --batch [--case CASE.json] --result RESULT.json [--gesture GESTURE.json]\n"
               "  coilsim-server --help | --version\n\n"
               "Options:\n"
               "  --batch            run the case as fast as possible, without DDS, and write RESULT.json\n"
               "  --case FILE        case file (docs/case-format.md); default: the built-in case\n"
               "                     (100 mm helical coil, 6 mm loops, 200 beams, free space)\n"
               "  --result FILE      where to write the batch result (JSON)\n"
               "  --gesture FILE     timed commands (push, pull, stop, target, rotate, tip, pause,\n"
               "                     resume, reset, next-coil, detach); default: push the coil at the\n"
               "                     case's push speed until fully deployed, then let it settle\n"
               "  --export-dir DIR   also write DIR/coil.vtk (final coil, VTK polyline) and, with a\n"
               "                     wall, DIR/wall.vtp, for ParaView\n\n"
               "Cases shipped with the sources: server/cases/*.json\n"
               "Live mode (the real-time DDS loop) is not built yet in this version.\n",
               coilsim::kVersion);
}

int Fail(const std::string& message) {
  std::fprintf(stderr, "coilsim-server: %s\n", message.c_str());
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  bool batch = false;
  std::string case_path, result_path, gesture_path, export_dir, timeline_path;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&](std::string* out) {
      if (i + 1 >= argc) return false;
      *out = argv[++i];
      return true;
    };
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
    } else if (arg == "--export-dir") {
      if (!value(&export_dir)) return Fail("--export-dir needs a folder");
    } else if (arg == "--timeline") {
      if (!value(&timeline_path)) return Fail("--timeline needs a file");
    } else {
      return Fail("unknown argument '" + arg + "' (see coilsim-server --help)");
    }
  }
  if (!batch) {
    return Fail("live mode is not available in this version; use --batch (see coilsim-server --help)");
  }
  if (result_path.empty()) return Fail("--batch needs --result FILE");

  coilsim::server::Case c;
  std::string error;
  if (case_path.empty()) {
    const auto json = nlohmann::json::parse(coilsim::server::DefaultCaseJson());
    if (!coilsim::server::ParseCase(json, ".", &c, &error)) return Fail("built-in case: " + error);
  } else if (!coilsim::server::LoadCase(case_path, &c, &error)) {
    return Fail(error);
  }
  coilsim::server::BatchOptions options;
  options.timeline_path = timeline_path;
  if (!gesture_path.empty()) {
    options.has_gesture = true;
    if (!coilsim::server::LoadGesture(gesture_path, &options.gesture, &error)) return Fail(error);
  }
  std::fprintf(stderr, "coilsim-server: batch run of case '%s' (%zu coil(s), h = %g s)\n", c.name.c_str(),
               c.model.coils.size(), c.model.time_step_s);
  const nlohmann::json result = coilsim::server::RunBatch(c, options);
  std::ofstream out(result_path);
  if (!out) return Fail("cannot write " + result_path);
  out << result.dump(1) << "\n";
  out.close();
  if (!out) return Fail("writing " + result_path + " failed");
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
