#pragma once
// Batch runs: a case (and optional gesture) simulated as fast as possible,
// without DDS, and summarised as a result JSON (docs/case-format.md).
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "server/case_file.h"
#include "server/gesture.h"
#include "server/metrics_report.h"

namespace coilsim::server {

struct BatchOptions {
  bool has_gesture = false;
  std::vector<TimedCommand> gesture;
  MetricsOptions metrics;  // clinical metrics of the final state (server/metrics_report.h)
  // When not empty, one CSV row per simulated step is written here
  // (docs/case-format.md, "Timeline"); the file is written as the run goes.
  std::string timeline_path;
};

// Writes DIR/coil.vtk (the result's final nodes as a VTK legacy polyline, in
// mm) and DIR/wall.vtp (the wall mesh, in mm) when the case has a wall.
bool ExportFinalState(const Case& c, const nlohmann::json& result, const std::string& dir, std::string* error);

// Runs the case; returns the result document (its "status" says whether the
// run went well). Never throws on simulation trouble.
nlohmann::json RunBatch(const Case& c, const BatchOptions& options);

}  // namespace coilsim::server
