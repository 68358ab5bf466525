#include "segmentation/region.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace coilsim::segmentation {

bool Crop(const Volume& in, const CropBox& box, Volume* out, std::string* error) {
  const Eigen::Vector3i lo = box.lo.cwiseMax(0);
  const Eigen::Vector3i hi = box.hi.cwiseMin(in.size - Eigen::Vector3i::Ones());
  if ((hi - lo).minCoeff() < 0) {
    if (error) *error = "crop box: it does not overlap the volume";
    return false;
  }
  Volume v;
  v.size = hi - lo + Eigen::Vector3i::Ones();
  v.spacing_m = in.spacing_m;
  v.direction = in.direction;
  v.origin_m = in.IndexToWorld(lo.cast<double>());
  v.values.resize(v.VoxelCount());
  for (int k = 0; k < v.size[2]; ++k) {
    for (int j = 0; j < v.size[1]; ++j) {
      const float* src = &in.values[in.Linear(lo[0], lo[1] + j, lo[2] + k)];
      std::copy(src, src + v.size[0], &v.values[v.Linear(0, j, k)]);
    }
  }
  *out = std::move(v);
  return true;
}

double OtsuThreshold(const Volume& volume) {
  if (volume.values.empty()) return 0.0;
  const auto [lo_it, hi_it] = std::minmax_element(volume.values.begin(), volume.values.end());
  const double lo = *lo_it, hi = *hi_it;
  if (!(hi > lo)) return lo;
  constexpr int kBins = 256;
  std::vector<double> hist(kBins, 0.0);
  const double scale = kBins / (hi - lo);
  for (float v : volume.values) hist[std::min(kBins - 1, static_cast<int>((v - lo) * scale))] += 1.0;
  const double total = static_cast<double>(volume.values.size());
  double sum_all = 0.0;
  for (int b = 0; b < kBins; ++b) sum_all += b * hist[b];
  double w0 = 0.0, sum0 = 0.0, best = -1.0;
  int best_split = 1;  // class 0 = bins [0, split), class 1 = [split, kBins)
  for (int split = 1; split < kBins; ++split) {
    w0 += hist[split - 1];
    sum0 += (split - 1) * hist[split - 1];
    const double w1 = total - w0;
    if (w0 <= 0.0 || w1 <= 0.0) continue;
    const double m0 = sum0 / w0, m1 = (sum_all - sum0) / w1;
    const double between = w0 * w1 * (m0 - m1) * (m0 - m1);
    if (between > best) {
      best = between;
      best_split = split;
    }
  }
  return lo + best_split / scale;
}

namespace {

// Flood fill of the 6-connected voxels with above[i] != 0 from `start`,
// labelling them `label` in `labels`; returns the count.
std::int64_t Fill(const Volume& v, const std::vector<std::uint8_t>& above, std::size_t start, int label,
                  std::vector<int>* labels, std::vector<std::size_t>* stack) {
  const std::size_t nx = v.size[0], nxy = nx * v.size[1];
  std::int64_t count = 0;
  stack->clear();
  stack->push_back(start);
  (*labels)[start] = label;
  while (!stack->empty()) {
    const std::size_t at = stack->back();
    stack->pop_back();
    ++count;
    const int i = static_cast<int>(at % nx), j = static_cast<int>((at / nx) % v.size[1]),
              k = static_cast<int>(at / nxy);
    const auto visit = [&](bool inside, std::size_t next) {
      if (inside && above[next] && (*labels)[next] == 0) {
        (*labels)[next] = label;
        stack->push_back(next);
      }
    };
    visit(i > 0, at - 1);
    visit(i + 1 < v.size[0], at + 1);
    visit(j > 0, at - nx);
    visit(j + 1 < v.size[1], at + nx);
    visit(k > 0, at - nxy);
    visit(k + 1 < v.size[2], at + nxy);
  }
  return count;
}

}  // namespace

bool SelectRegion(const Volume& volume, std::optional<double> threshold, const std::optional<Eigen::Vector3d>& seed_m,
                  std::vector<std::uint8_t>* mask, RegionStats* stats, std::string* error) {
  const auto fail = [&](const std::string& why) {
    if (error) *error = "region: " + why;
    mask->clear();
    return false;
  };
  if (volume.values.empty()) return fail("the volume is empty");
  RegionStats s;
  s.threshold_from_otsu = !threshold.has_value();
  s.threshold = threshold ? *threshold : OtsuThreshold(volume);
  if (!std::isfinite(s.threshold)) return fail("the threshold must be finite");
  const std::size_t n = volume.VoxelCount();
  std::vector<std::uint8_t> above(n);
  for (std::size_t i = 0; i < n; ++i) {
    above[i] = volume.values[i] >= s.threshold;
    s.above_count += above[i];
  }
  if (s.above_count == 0) return fail("no voxel reaches the threshold " + std::to_string(s.threshold));
  std::vector<int> labels(n, 0);
  std::vector<std::size_t> stack;
  std::size_t start = n;
  if (seed_m) {
    const Eigen::Vector3d ijk = volume.WorldToIndex(*seed_m);
    const Eigen::Vector3i c = ijk.array().round().cast<int>();
    double best = std::numeric_limits<double>::infinity();
    for (int dk = -2; dk <= 2; ++dk) {
      for (int dj = -2; dj <= 2; ++dj) {
        for (int di = -2; di <= 2; ++di) {
          const Eigen::Vector3i q = c + Eigen::Vector3i(di, dj, dk);
          if ((q.array() < 0).any() || (q.array() >= volume.size.array()).any()) continue;
          const std::size_t at = volume.Linear(q[0], q[1], q[2]);
          const double d2 = (q.cast<double>() - ijk).squaredNorm();
          if (above[at] && d2 <= 4.0 && d2 < best) {
            best = d2;
            start = at;
          }
        }
      }
    }
    if (start == n) {
      return fail("the seed (voxel " + std::to_string(c[0]) + ", " + std::to_string(c[1]) + ", " +
                  std::to_string(c[2]) + ") is not within 2 voxels of a voxel above the threshold " +
                  std::to_string(s.threshold));
    }
    s.region_count = Fill(volume, above, start, 1, &labels, &stack);
  } else {
    int label = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (!above[i] || labels[i] != 0) continue;
      const std::int64_t count = Fill(volume, above, i, ++label, &labels, &stack);
      if (count > s.region_count) {
        s.region_count = count;
        start = i;
      }
    }
    s.component_count = label;
  }
  const int keep = labels[start];
  mask->assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) (*mask)[i] = labels[i] == keep;
  // Fill the cavities: the voxels outside the region that the outside (the
  // 6-connected background reached from the grid's faces) does not reach, so
  // that the region has one boundary surface.
  {
    std::vector<std::uint8_t> background(n);
    for (std::size_t i = 0; i < n; ++i) background[i] = !(*mask)[i];
    std::fill(labels.begin(), labels.end(), 0);  // reused: 1 = background reached from outside
    const Eigen::Vector3i& d = volume.size;
    for (int k = 0; k < d[2]; ++k)
      for (int j = 0; j < d[1]; ++j)
        for (int i = 0; i < d[0]; ++i) {
          const bool face = i == 0 || j == 0 || k == 0 || i == d[0] - 1 || j == d[1] - 1 || k == d[2] - 1;
          const std::size_t at = volume.Linear(i, j, k);
          if (face && background[at] && labels[at] == 0) Fill(volume, background, at, 1, &labels, &stack);
        }
    for (std::size_t i = 0; i < n; ++i) {
      if (background[i] && labels[i] == 0) {
        (*mask)[i] = 1;
        ++s.filled_count;
      }
    }
  }
  s.seed_voxel = Eigen::Vector3i(static_cast<int>(start % volume.size[0]),
                                 static_cast<int>((start / volume.size[0]) % volume.size[1]),
                                 static_cast<int>(start / (static_cast<std::size_t>(volume.size[0]) * volume.size[1])));
  if (stats) *stats = s;
  return true;
}

Volume RegionImage(const Volume& volume, const std::vector<std::uint8_t>& mask, double threshold) {
  Volume out = volume;
  const auto [lo, hi] = std::minmax_element(volume.values.begin(), volume.values.end());
  const double margin = 1e-3 * std::max(1e-12, static_cast<double>(*hi - *lo));
  const float below = static_cast<float>(threshold - margin), above = static_cast<float>(threshold + margin);
  for (std::size_t i = 0; i < out.values.size(); ++i) {
    out.values[i] = mask[i] ? std::max(out.values[i], above) : std::min(out.values[i], below);
  }
  return out;
}

}  // namespace coilsim::segmentation
