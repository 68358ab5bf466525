// coilsim export: a recorded (or live) state stream to VTK files for
// ParaView: DIR/coil_NNNNNN.vtp per frame (the coil as a polyline, in mm,
// with the arc index and the frame's simulated time), DIR/coil.pvd (the time
// series, timestep = simulated time in s) and DIR/wall.vtp (the scene's wall
// mesh, in mm). VTK XML PolyData, ASCII.
#include <sys/stat.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "coilsim/msg/coil_statePubSubTypes.h"
#include "coilsim/msg/scenePubSubTypes.h"
#include "common_options.h"
#include "exit_codes.h"
#include "mcap.h"
#include "recording.h"
#include "sample_queue.h"
#include "stop_signal.h"

namespace coilsim::cli {
namespace {

using Clock = std::chrono::steady_clock;

std::vector<OptionSpec> ExportOptionSpecs() {
  std::vector<OptionSpec> specs = {
      {"out", "DIR", "folder for the VTK files (created; required)"},
      {"every", "N", "keep every N-th state frame (default 1)"},
      {"live", "", "export the live state stream of the session instead of a file"},
      {"duration", "S", "with --live: stop after S seconds (default: until Ctrl-C)"},
      {"json", "", "print the summary as one JSON object"},
  };
  for (auto& spec : CommonOptionSpecs()) specs.push_back(spec);
  return specs;
}

class VtkExporter {
 public:
  explicit VtkExporter(std::string dir) : dir_(std::move(dir)) {}

  bool Frame(const msg::CoilState& s) {
    char name[32];
    std::snprintf(name, sizeof(name), "coil_%06zu.vtp", frames_.size());
    std::ofstream out(dir_ + "/" + name);
    const auto& p = s.node_positions();
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
           "<PolyData>\n<FieldData><DataArray type=\"Float64\" Name=\"sim_time_s\" NumberOfTuples=\"1\" "
           "format=\"ascii\">"
        << std::setprecision(17) << s.sim_time_s() << "</DataArray></FieldData>\n"
        << "<Piece NumberOfPoints=\"" << p.size() << "\" NumberOfVerts=\"0\" NumberOfLines=\"" << (p.empty() ? 0 : 1)
        << "\" NumberOfStrips=\"0\" NumberOfPolys=\"0\">\n<Points><DataArray type=\"Float64\" "
           "NumberOfComponents=\"3\" format=\"ascii\">\n"
        << std::setprecision(9);
    for (const auto& x : p) out << 1e3 * x.x() << ' ' << 1e3 * x.y() << ' ' << 1e3 * x.z() << '\n';
    out << "</DataArray></Points>\n<PointData Scalars=\"node\"><DataArray type=\"Int32\" Name=\"node\" "
           "format=\"ascii\">\n";
    for (size_t i = 0; i < p.size(); ++i) out << i << (i + 1 == p.size() ? "\n" : " ");
    out << "</DataArray></PointData>\n<Lines><DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n";
    for (size_t i = 0; i < p.size(); ++i) out << i << (i + 1 == p.size() ? "\n" : " ");
    out << "</DataArray><DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">" << p.size()
        << "</DataArray></Lines>\n</Piece>\n</PolyData>\n</VTKFile>\n";
    frames_.emplace_back(s.sim_time_s(), name);
    return static_cast<bool>(out);
  }

  bool Wall(const msg::Scene& scene) {
    if (scene.wall_triangles().empty()) return true;
    std::ofstream out(dir_ + "/wall.vtp");
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"0.1\" byte_order=\"LittleEndian\">\n"
           "<PolyData>\n<Piece NumberOfPoints=\""
        << scene.wall_vertices().size() << "\" NumberOfVerts=\"0\" NumberOfLines=\"0\" NumberOfStrips=\"0\" "
        << "NumberOfPolys=\"" << scene.wall_triangles().size()
        << "\">\n<Points><DataArray type=\"Float64\" NumberOfComponents=\"3\" format=\"ascii\">\n"
        << std::setprecision(9);
    for (const auto& v : scene.wall_vertices()) out << 1e3 * v.x() << ' ' << 1e3 * v.y() << ' ' << 1e3 * v.z() << '\n';
    out << "</DataArray></Points>\n<Polys><DataArray type=\"Int32\" Name=\"connectivity\" format=\"ascii\">\n";
    for (const auto& t : scene.wall_triangles()) out << t.a() << ' ' << t.b() << ' ' << t.c() << '\n';
    out << "</DataArray><DataArray type=\"Int32\" Name=\"offsets\" format=\"ascii\">\n";
    for (size_t i = 0; i < scene.wall_triangles().size(); ++i) out << 3 * (i + 1) << '\n';
    out << "</DataArray></Polys>\n</Piece>\n</PolyData>\n</VTKFile>\n";
    has_wall_ = true;
    return static_cast<bool>(out);
  }

  bool Finish() {
    std::ofstream out(dir_ + "/coil.pvd");
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n"
        << std::setprecision(17);
    for (const auto& [time, name] : frames_) {
      out << "<DataSet timestep=\"" << time << "\" group=\"\" part=\"0\" file=\"" << name << "\"/>\n";
    }
    out << "</Collection>\n</VTKFile>\n";
    return static_cast<bool>(out);
  }

  size_t frames() const { return frames_.size(); }
  bool has_wall() const { return has_wall_; }

 private:
  std::string dir_;
  std::vector<std::pair<double, std::string>> frames_;
  bool has_wall_ = false;
};

}  // namespace

int RunExport(const std::vector<std::string>& args) {
  const ParsedArgs parsed = ParseArgs(args, ExportOptionSpecs());
  if (parsed.help()) {
    std::cout << "Usage: coilsim export FILE.mcap --out DIR [OPTIONS]\n"
                 "       coilsim export --live --out DIR [--duration S] [OPTIONS]\n\n"
                 "Writes the state stream as VTK files for ParaView: DIR/coil_NNNNNN.vtp per frame (the\n"
                 "coil as a polyline, mm), DIR/coil.pvd (the time series; open this one) and DIR/wall.vtp\n"
                 "(the wall mesh, mm) when the scene is known.\n\nOptions:\n"
              << FormatOptions(ExportOptionSpecs());
    return kExitOk;
  }
  const bool live = parsed.Has("live");
  if (live ? !parsed.positionals().empty() : parsed.positionals().size() != 1) {
    throw UsageError(live ? "--live takes no FILE" : "expected one FILE.mcap (or --live)");
  }
  const std::string dir = parsed.Required("out");
  const long long every = parsed.Value("every") ? ParseInteger(*parsed.Value("every"), "--every", 1, 1000000) : 1;
  ::mkdir(dir.c_str(), 0755);
  struct stat st {};
  if (::stat(dir.c_str(), &st) != 0 || !S_ISDIR(st.st_mode)) {
    std::cerr << "coilsim export: cannot create the folder " << dir << '\n';
    return kExitUsage;
  }
  VtkExporter exporter(dir);
  long long seen = 0;
  bool ok = true;
  std::string error;
  if (!live) {
    McapReader reader;
    if (!reader.Open(parsed.positionals()[0], &error) ||
        !reader.ReadMessages(
            [&](const McapMessage& m) {
              const std::string& topic = reader.channels().at(m.channel_id).topic;
              if (topic == dds::kStateTopic) {
                msg::CoilState s;
                if (FromCdr<msg::CoilState, msg::CoilStatePubSubType>(m.data, m.size, &s) && seen++ % every == 0) {
                  ok = exporter.Frame(s) && ok;
                }
              } else if (topic == dds::kSceneTopic) {
                msg::Scene s;
                if (FromCdr<msg::Scene, msg::ScenePubSubType>(m.data, m.size, &s)) ok = exporter.Wall(s) && ok;
              }
            },
            &error)) {
      std::cerr << "coilsim export: " << error << '\n';
      return kExitUsage;
    }
  } else {
    const CommonOptions common = ReadCommonOptions(parsed);
    const std::optional<Clock::time_point> end = ReadDeadline(parsed, "duration");
    const StopOnSignal stop;
    SampleQueue<msg::CoilState> states(4096);
    SampleQueue<msg::Scene> scenes(4);
    const std::unique_ptr<dds::Node> node = OpenNode(common, "coilsim-export");
    dds::Reader<msg::CoilState, msg::CoilStatePubSubType> state_reader(
        node.get(), dds::kStateTopic, dds::TopicKind::kState,
        [&](const msg::CoilState& s, const auto&) { states.Push(s); });
    dds::Reader<msg::Scene, msg::ScenePubSubType> scene_reader(
        node.get(), dds::kSceneTopic, dds::TopicKind::kScene, [&](const msg::Scene& s, const auto&) { scenes.Push(s); });
    while (!stop.requested() && (!end || Clock::now() < *end)) {
      const auto wake = Clock::now() + std::chrono::milliseconds(100);
      while (const auto s = states.PopUntil(end ? std::min(wake, *end) : wake)) {
        if (seen++ % every == 0) ok = exporter.Frame(*s) && ok;
      }
      while (const auto s = scenes.PopUntil(Clock::now())) ok = exporter.Wall(*s) && ok;
    }
  }
  ok = exporter.Finish() && ok;
  nlohmann::json summary = {{"folder", dir}, {"frames", exporter.frames()}, {"series", dir + "/coil.pvd"}};
  if (exporter.has_wall()) summary["wall"] = dir + "/wall.vtp";
  if (parsed.Has("json")) {
    std::cout << summary.dump() << std::endl;
  } else {
    std::cout << "exported " << exporter.frames() << " frames: " << dir << "/coil.pvd"
              << (exporter.has_wall() ? " and " + dir + "/wall.vtp" : std::string()) << std::endl;
  }
  if (!ok) {
    std::cerr << "coilsim export: writing into " << dir << " failed\n";
    return kExitDdsError;
  }
  return kExitOk;
}

}  // namespace coilsim::cli
