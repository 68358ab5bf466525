#include "segmentation/image_filter.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace coilsim::segmentation {

Volume GaussianSmooth(const Volume& in, double sigma) {
  Volume out = in;
  if (!(sigma > 0.0) || in.values.empty()) return out;
  const int radius = std::max(1, static_cast<int>(std::ceil(3.0 * sigma)));
  std::vector<double> kernel(2 * radius + 1);
  double sum = 0.0;
  for (int t = -radius; t <= radius; ++t) sum += kernel[t + radius] = std::exp(-0.5 * t * t / (sigma * sigma));
  for (double& w : kernel) w /= sum;
  Volume tmp = in;
  const std::size_t stride[3] = {1, static_cast<std::size_t>(in.size[0]),
                                 static_cast<std::size_t>(in.size[0]) * in.size[1]};
  std::vector<double> line;
  for (int axis = 0; axis < 3; ++axis) {
    const Volume& src = axis % 2 == 0 ? out : tmp;  // ping-pong: out -> tmp -> out -> tmp
    Volume& dst = axis % 2 == 0 ? tmp : out;
    const int n = in.size[axis];
    const int a1 = (axis + 1) % 3, a2 = (axis + 2) % 3;
    line.resize(n);
    for (int u = 0; u < in.size[a2]; ++u) {
      for (int w = 0; w < in.size[a1]; ++w) {
        const std::size_t base = u * stride[a2] + w * stride[a1];
        for (int t = 0; t < n; ++t) line[t] = src.values[base + t * stride[axis]];
        for (int t = 0; t < n; ++t) {
          double acc = 0.0;
          for (int s = -radius; s <= radius; ++s) acc += kernel[s + radius] * line[std::clamp(t + s, 0, n - 1)];
          dst.values[base + t * stride[axis]] = static_cast<float>(acc);
        }
      }
    }
  }
  return tmp;  // after three passes the result is in tmp
}

Volume GradientMagnitude(const Volume& in) {
  Volume out = in;
  if (in.values.empty()) return out;
  const Eigen::Matrix3d jacobian_inverse_t = in.IndexToWorldLinear().inverse().transpose();
  for (int k = 0; k < in.size[2]; ++k) {
    for (int j = 0; j < in.size[1]; ++j) {
      for (int i = 0; i < in.size[0]; ++i) {
        const int c[3] = {i, j, k};
        Eigen::Vector3d g;
        for (int a = 0; a < 3; ++a) {
          int lo[3] = {i, j, k}, hi[3] = {i, j, k};
          lo[a] = std::max(0, c[a] - 1);
          hi[a] = std::min(in.size[a] - 1, c[a] + 1);
          const int span = hi[a] - lo[a];
          g[a] = span == 0 ? 0.0 : (in.At(hi[0], hi[1], hi[2]) - in.At(lo[0], lo[1], lo[2])) / span;
        }
        out.values[in.Linear(i, j, k)] = static_cast<float>((jacobian_inverse_t * g).norm());
      }
    }
  }
  return out;
}

double SampleTrilinear(const Volume& v, const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d ijk = v.WorldToIndex(p_W);
  int i0[3];
  double f[3];
  for (int a = 0; a < 3; ++a) {
    const double x = std::clamp(ijk[a], 0.0, static_cast<double>(v.size[a] - 1));
    i0[a] = std::min(static_cast<int>(x), std::max(0, v.size[a] - 2));
    f[a] = v.size[a] > 1 ? x - i0[a] : 0.0;
  }
  const int i1[3] = {std::min(i0[0] + 1, v.size[0] - 1), std::min(i0[1] + 1, v.size[1] - 1),
                     std::min(i0[2] + 1, v.size[2] - 1)};
  double acc = 0.0;
  for (int corner = 0; corner < 8; ++corner) {
    const int bx = corner & 1, by = (corner >> 1) & 1, bz = (corner >> 2) & 1;
    const double w = (bx ? f[0] : 1 - f[0]) * (by ? f[1] : 1 - f[1]) * (bz ? f[2] : 1 - f[2]);
    if (w == 0.0) continue;
    acc += w * v.At(bx ? i1[0] : i0[0], by ? i1[1] : i0[1], bz ? i1[2] : i0[2]);
  }
  return acc;
}

}  // namespace coilsim::segmentation
