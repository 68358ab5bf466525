#include "text_format.h"

#include <sstream>

#include "names.h"

namespace coilsim::cli {

std::string FormatLine(const msg::CoilState& state) {
  std::ostringstream out;
  out << "state step=" << state.step() << " sim_time_s=" << state.sim_time_s()
      << " deployed_length_m=" << state.deployed_length_m() << " nodes=" << state.node_positions().size()
      << " contacts=" << state.contact_count() << " coil=" << state.coil_index();
  if (state.paused()) out << " paused";
  return out.str();
}

std::string FormatLine(const msg::Scene& scene) {
  std::ostringstream out;
  out << "scene case=\"" << scene.case_name() << "\" vertices=" << scene.wall_vertices().size()
      << " triangles=" << scene.wall_triangles().size() << " coils=" << scene.coils().size()
      << " time_step_s=" << scene.time_step_s();
  return out.str();
}

std::string FormatLine(const msg::Metrics& metrics) {
  std::ostringstream out;
  out << "metrics step=" << metrics.step() << " sim_time_s=" << metrics.sim_time_s()
      << " cesr=" << metrics.cesr() << " packing_density=" << metrics.packing_density()
      << " neck_coverage=" << metrics.neck_coverage() << " real_time_factor=" << metrics.real_time_factor()
      << " overruns=" << metrics.overruns();
  return out.str();
}

std::string FormatLine(const msg::Event& event) {
  std::ostringstream out;
  out << "event " << (event.accepted() ? "accepted" : "rejected");
  if (event.reason() != msg::REASON_NONE) out << " " << EventReasonName(event.reason());
  if (!event.client_id().empty()) out << " client=" << event.client_id() << " seq=" << event.sequence_number();
  out << " step=" << event.step() << " sim_time_s=" << event.sim_time_s();
  if (!event.text().empty()) out << ": " << event.text();
  return out.str();
}

std::string FormatLine(const msg::Command& command) {
  std::ostringstream out;
  out << "command " << CommandKindName(command.kind()) << " value=" << command.value()
      << " client=" << command.client_id() << " seq=" << command.sequence_number();
  if (command.kind() == msg::COMMAND_TIP_POSE) {
    const auto& p = command.tip_pose().position();
    const auto& q = command.tip_pose().orientation();
    out << " position_m=(" << p.x() << "," << p.y() << "," << p.z() << ") orientation_wxyz=(" << q.w() << ","
        << q.x() << "," << q.y() << "," << q.z() << ")";
  }
  return out.str();
}

}  // namespace coilsim::cli
