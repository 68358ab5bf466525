#include "segmentation/phantom_volume.h"

#include <algorithm>
#include <cmath>
#include <random>

#include "segmentation/image_filter.h"

namespace coilsim::segmentation {
namespace {

using Eigen::Vector3d;

// Bounding box of the lumen (capped vessel and sac).
void ShapeBox(const PhantomShape& s, Vector3d* lo, Vector3d* hi) {
  const double r = s.vessel_radius_m, half = 0.5 * s.vessel_length_m;
  *lo = Vector3d(-half, -r, -r);
  *hi = Vector3d(half, r, r);
  *lo = lo->cwiseMin(s.sac_center_m - s.sac_semi_axes_m);
  *hi = hi->cwiseMax(s.sac_center_m + s.sac_semi_axes_m);
  if (s.bleb_radius_m > 0.0) {
    *lo = lo->cwiseMin(s.bleb_center_m - Vector3d::Constant(s.bleb_radius_m));
    *hi = hi->cwiseMax(s.bleb_center_m + Vector3d::Constant(s.bleb_radius_m));
  }
}

Volume Grid(const Vector3d& lo, const Vector3d& hi, double h) {
  Volume v;
  v.size = ((hi - lo) / h).array().ceil().cast<int>() + 1;
  v.spacing_m = Vector3d::Constant(h);
  // Centre the grid on the box.
  v.origin_m = 0.5 * (lo + hi) - 0.5 * h * (v.size - Eigen::Vector3i::Ones()).cast<double>();
  v.values.assign(v.VoxelCount(), 0.0f);
  return v;
}

}  // namespace

Volume RenderPhantomVolume(const PhantomShape& shape, const PhantomVolumeParams& p) {
  Vector3d lo, hi;
  ShapeBox(shape, &lo, &hi);
  lo -= Vector3d::Constant(p.margin_m);
  hi += Vector3d::Constant(p.margin_m);
  lo.x() = -0.5 * shape.vessel_length_m + p.vessel_cut_m;
  hi.x() = 0.5 * shape.vessel_length_m - p.vessel_cut_m;
  Volume v = Grid(lo, hi, p.voxel_m);
  const int n = std::max(1, p.supersampling);
  const double h = p.voxel_m, half_diagonal = 0.5 * std::sqrt(3.0) * h;
  for (int k = 0; k < v.size[2]; ++k) {
    for (int j = 0; j < v.size[1]; ++j) {
      for (int i = 0; i < v.size[0]; ++i) {
        const Vector3d c = v.IndexToWorld(Vector3d(i, j, k));
        const double d = shape.Distance(c);
        double fraction;
        if (d > half_diagonal) {
          fraction = 0.0;
        } else if (d < -half_diagonal) {
          fraction = 1.0;
        } else {
          int inside = 0;
          for (int a = 0; a < n; ++a)
            for (int b = 0; b < n; ++b)
              for (int e = 0; e < n; ++e) {
                const Vector3d q = c + h * (Vector3d(a + 0.5, b + 0.5, e + 0.5) / n - Vector3d::Constant(0.5));
                inside += shape.Distance(q) < 0.0;
              }
          fraction = static_cast<double>(inside) / (n * n * n);
        }
        v.values[v.Linear(i, j, k)] = static_cast<float>(p.background + fraction * (p.lumen - p.background));
      }
    }
  }
  v = GaussianSmooth(v, p.blur_sigma_voxels);
  if (p.noise_sigma > 0.0) {
    std::mt19937_64 rng(p.seed);
    std::normal_distribution<double> noise(0.0, p.noise_sigma);
    for (float& x : v.values) x = static_cast<float>(x + noise(rng));
  }
  return v;
}

Volume SamplePhantomDistance(const PhantomShape& shape, double step_m) {
  Vector3d lo, hi;
  ShapeBox(shape, &lo, &hi);
  const Vector3d pad = Vector3d::Constant(3.0 * step_m + shape.blend_width_m);
  Volume v = Grid(lo - pad, hi + pad, step_m);
  for (int k = 0; k < v.size[2]; ++k)
    for (int j = 0; j < v.size[1]; ++j)
      for (int i = 0; i < v.size[0]; ++i)
        v.values[v.Linear(i, j, k)] = static_cast<float>(-shape.Distance(v.IndexToWorld(Vector3d(i, j, k))));
  return v;
}

}  // namespace coilsim::segmentation
