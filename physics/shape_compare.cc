#include "physics/shape_compare.h"

#include <cmath>

#include <Eigen/SVD>

namespace coilsim::physics {

double RigidAlignedRms(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  const size_t n = a.size();
  if (n == 0 || b.size() != n) return std::nan("");
  Vec3 ca = Vec3::Zero(), cb = Vec3::Zero();
  for (size_t i = 0; i < n; ++i) {
    ca += a[i];
    cb += b[i];
  }
  ca /= static_cast<double>(n);
  cb /= static_cast<double>(n);
  Mat3 h = Mat3::Zero();
  for (size_t i = 0; i < n; ++i) h += (b[i] - cb) * (a[i] - ca).transpose();
  Eigen::JacobiSVD<Mat3> svd(h, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Mat3 fix = Mat3::Identity();
  if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0) fix(2, 2) = -1.0;
  const Mat3 r = svd.matrixV() * fix * svd.matrixU().transpose();  // maps b onto a
  double sum = 0.0;
  for (size_t i = 0; i < n; ++i) sum += (r * (b[i] - cb) + ca - a[i]).squaredNorm();
  return std::sqrt(sum / static_cast<double>(n));
}

}  // namespace coilsim::physics
