// coilsim_segment_bench: end-to-end and per-stage time of the segmentation
// pipeline on the 256^3 aneurism.vti (threshold 80 and 128, the documented
// neck plane), median of --repeats runs (default 3). Not run by ctest.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "segmentation/segmentation.h"
#include "segmentation/volume_io.h"

using namespace coilsim::segmentation;
using Clock = std::chrono::steady_clock;

int main(int argc, char** argv) {
  int repeats = 3;
  for (int i = 1; i + 1 < argc; ++i) {
    if (std::strcmp(argv[i], "--repeats") == 0) repeats = std::max(1, std::atoi(argv[i + 1]));
  }
  const std::string path = std::string(COILSIM_SHARED_DIR) + "/data/volumes/aneurism.vti";
  if (!std::filesystem::exists(path)) {
    std::fprintf(stderr, "segment bench: %s is absent\n", path.c_str());
    return 1;
  }
  for (double threshold : {80.0, 128.0}) {
    std::map<std::string, std::vector<double>> laps;
    std::vector<std::string> order;
    int triangles = 0;
    double sac_mm3 = 0.0;
    for (int r = 0; r < repeats; ++r) {
      const auto start = Clock::now();
      auto last = start;
      const auto lap = [&](const char* stage) {
        const auto now = Clock::now();
        if (r == 0) order.push_back(stage);
        laps[stage].push_back(std::chrono::duration<double>(now - last).count());
        last = now;
      };
      Volume volume;
      std::string error;
      VolumeReadOptions read;
      read.spacing_override_m = 0.3e-3;
      if (!ReadVolume(path, read, &volume, &error)) {
        std::fprintf(stderr, "%s\n", error.c_str());
        return 1;
      }
      lap("read");
      PipelineParams params;
      params.threshold = threshold;
      params.seed_m = 0.3e-3 * Eigen::Vector3d(110, 107, 160);
      NeckPlane plane;
      plane.point_m = 1e-3 * Eigen::Vector3d(33.54, 28.47, 48.00);
      plane.normal = Eigen::Vector3d(-0.105, 0.699, -0.707).normalized();
      params.neck = plane;
      PipelineResult result;
      if (!RunPipeline(volume, params, &result, &error, lap)) {
        std::fprintf(stderr, "%s\n", error.c_str());
        return 1;
      }
      laps["total"].push_back(std::chrono::duration<double>(Clock::now() - start).count());
      triangles = result.wall_report.triangle_count;
      sac_mm3 = 1e9 * result.sac.morphology.sac_volume_m3;
    }
    order.push_back("total");
    std::printf("aneurism.vti 256^3, threshold %.0f: %d wall triangles, sac %.1f mm3 (median of %d runs)\n", threshold,
                triangles, sac_mm3, repeats);
    for (const std::string& stage : order) {
      std::vector<double> t = laps[stage];
      std::sort(t.begin(), t.end());
      std::printf("  %-15s %7.3f s\n", stage.c_str(), t[t.size() / 2]);
    }
  }
  return 0;
}
