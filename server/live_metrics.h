#pragma once
// Clinical metrics of the live server, off the loop thread: the loop posts a
// copy of the deployed coils (at most one waiting); a worker thread computes
// CESR (3D and the front view), packing density and neck coverage with
// physics/metrics.h and keeps the latest result for the metrics topic. One
// computation takes tens of ms, so it must not run between two steps of 1 ms.
#include <condition_variable>
#include <limits>
#include <mutex>
#include <thread>
#include <vector>

#include "physics/fluoro_view.h"
#include "physics/metrics.h"
#include "server/case_file.h"

namespace coilsim::server {

class MetricsWorker {
 public:
  struct Result {
    double cesr = std::numeric_limits<double>::quiet_NaN();             // 1
    double cesr_2d = std::numeric_limits<double>::quiet_NaN();          // 1, front view (LAO 0, CRA 0)
    double packing_density = std::numeric_limits<double>::quiet_NaN();  // 1
    double neck_coverage = std::numeric_limits<double>::quiet_NaN();    // 1, NaN for a closed sac
  };

  // Without a wall or a sac beyond the neck plane the worker stays off and
  // every result is NaN.
  explicit MetricsWorker(const Case& c);
  ~MetricsWorker();
  MetricsWorker(const MetricsWorker&) = delete;
  MetricsWorker& operator=(const MetricsWorker&) = delete;

  bool enabled() const { return thread_.joinable(); }
  // Hands the coils over unless a computation is waiting or running.
  void Post(std::vector<physics::CoilCurve> coils);
  bool Busy();
  Result Latest();

 private:
  void Run();

  physics::SacGeometry sac_;
  physics::MetricsParams params_;
  physics::ViewFrame view_;
  physics::ImageGrid grid_;
  std::mutex mutex_;
  std::condition_variable wake_;
  bool stop_ = false, has_job_ = false, running_ = false;
  std::vector<physics::CoilCurve> job_;
  Result latest_;
  std::thread thread_;  // last: starts once the members above exist
};

}  // namespace coilsim::server
