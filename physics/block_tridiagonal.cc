#include "physics/block_tridiagonal.h"

#include <algorithm>
#include <cmath>

namespace coilsim::physics {

void BlockTridiagonal::Resize(int block_count) {
  diag_.assign(block_count, Mat6::Zero());
  upper_.assign(block_count > 0 ? block_count - 1 : 0, Mat6::Zero());
  pivot_inverse_.assign(block_count, Mat6::Zero());
  gain_.assign(upper_.size(), Mat6::Zero());
  decoupled_.assign(block_count, 0);
}

void BlockTridiagonal::SetZero() {
  for (Mat6& m : diag_) m.setZero();
  for (Mat6& m : upper_) m.setZero();
}

void BlockTridiagonal::Multiply(const Eigen::VectorXd& x, Eigen::VectorXd* y) const {
  const int n = block_count();
  y->setZero(6 * n);
  for (int i = 0; i < n; ++i) {
    y->segment<6>(6 * i) += diag_[i] * x.segment<6>(6 * i);
    if (i + 1 < n) {
      y->segment<6>(6 * i) += upper_[i] * x.segment<6>(6 * i + 6);
      y->segment<6>(6 * i + 6) += upper_[i].transpose() * x.segment<6>(6 * i);
    }
  }
}

bool BlockTridiagonal::Factorize() {
  const int n = block_count();
  Mat6 schur;
  for (int i = 0; i < n; ++i) {
    // Exact comparisons (a NaN is neither zero nor one); the first entry
    // rules out almost every coupled block.
    decoupled_[i] = diag_[i](0, 0) == 1.0 && diag_[i] == Mat6::Identity() && (i == 0 || upper_[i - 1].isZero(0.0)) &&
                    (i + 1 == n || upper_[i].isZero(0.0));
    if (decoupled_[i]) {  // S_i = I: L = I, S_i^-1 = I, G_i = I 0 = 0
      pivot_inverse_[i].setIdentity();
      if (i + 1 < n) gain_[i].setZero();
      continue;
    }
    schur = diag_[i];
    if (i > 0 && !decoupled_[i - 1]) schur.noalias() -= upper_[i - 1].transpose() * gain_[i - 1];
    // Cholesky S_i = L L^T and L^-1 (fixed-size loops), then S_i^-1 =
    // L^-T L^-1, formed once: every later use is a fixed-size 6x6 product.
    Mat6 l = Mat6::Zero();
    for (int j = 0; j < 6; ++j) {
      double pivot = schur(j, j);
      for (int k = 0; k < j; ++k) pivot -= l(j, k) * l(j, k);
      if (!(pivot > 0.0)) return false;  // not positive definite (or NaN)
      l(j, j) = std::sqrt(pivot);
      for (int r = j + 1; r < 6; ++r) {
        double sum = schur(r, j);
        for (int k = 0; k < j; ++k) sum -= l(r, k) * l(j, k);
        l(r, j) = sum / l(j, j);
      }
    }
    Mat6 l_inverse = Mat6::Zero();  // lower triangular, by forward substitution
    for (int j = 0; j < 6; ++j) {
      l_inverse(j, j) = 1.0 / l(j, j);
      for (int r = j + 1; r < 6; ++r) {
        double sum = 0.0;
        for (int k = j; k < r; ++k) sum += l(r, k) * l_inverse(k, j);
        l_inverse(r, j) = -sum / l(r, r);
      }
    }
    pivot_inverse_[i].noalias() = l_inverse.transpose() * l_inverse;
    if (i + 1 < n) gain_[i].noalias() = pivot_inverse_[i] * upper_[i];
  }
  return true;
}

void BlockTridiagonal::Solve(Eigen::VectorXd* b) const {
  const int n = block_count();
  Eigen::VectorXd& x = *b;
  // Forward: y_i = b_i - G_{i-1}^T y_{i-1}.
  for (int i = 1; i < n; ++i) {
    if (decoupled_[i - 1] || decoupled_[i]) continue;  // G_{i-1} = 0
    x.segment<6>(6 * i).noalias() -= gain_[i - 1].transpose() * x.segment<6>(6 * i - 6);
  }
  // Backward: x_i = S_i^-1 y_i - G_i x_{i+1}.
  for (int i = n - 1; i >= 0; --i) {
    if (decoupled_[i]) continue;  // x_i = y_i
    Vec6 yi = pivot_inverse_[i] * x.segment<6>(6 * i);
    if (i + 1 < n) yi.noalias() -= gain_[i] * x.segment<6>(6 * i + 6);
    x.segment<6>(6 * i) = yi;
  }
}

void BlockTridiagonal::SolveColumns(Eigen::Ref<Eigen::MatrixXd> x) const {
  const int n = block_count();
  for (int i = 1; i < n; ++i) {
    if (decoupled_[i - 1] || decoupled_[i]) continue;
    x.middleRows<6>(6 * i).noalias() -= gain_[i - 1].transpose() * x.middleRows<6>(6 * i - 6);
  }
  for (int i = n - 1; i >= 0; --i) {
    if (decoupled_[i]) continue;
    x.middleRows<6>(6 * i) = (pivot_inverse_[i] * x.middleRows<6>(6 * i)).eval();
    if (i + 1 < n) x.middleRows<6>(6 * i).noalias() -= gain_[i] * x.middleRows<6>(6 * i + 6);
  }
}

void BlockTridiagonal::SolveColumns(Eigen::Matrix<double, Eigen::Dynamic, 3>* b, int first) const {
  const int n = block_count();
  auto& x = *b;
  for (int i = std::max(first, 0) + 1; i < n; ++i) {
    if (decoupled_[i - 1] || decoupled_[i]) continue;
    x.middleRows<6>(6 * i).noalias() -= gain_[i - 1].transpose() * x.middleRows<6>(6 * i - 6);
  }
  for (int i = n - 1; i >= 0; --i) {
    if (decoupled_[i]) continue;
    Eigen::Matrix<double, 6, 3> yi = pivot_inverse_[i] * x.middleRows<6>(6 * i);
    if (i + 1 < n) yi.noalias() -= gain_[i] * x.middleRows<6>(6 * i + 6);
    x.middleRows<6>(6 * i) = yi;
  }
}

void BlockTridiagonal::InverseDiagonal(std::vector<Mat6>* c) const {
  const int n = block_count();
  c->resize(n);
  std::vector<Mat6>& inv = *c;
  Mat6 gc;
  for (int i = n - 1; i >= 0; --i) {
    inv[i] = pivot_inverse_[i];
    if (decoupled_[i]) continue;  // G_i = 0
    if (i + 1 < n) {
      gc.noalias() = gain_[i] * inv[i + 1];
      inv[i].noalias() += gc * gain_[i].transpose();
    }
  }
}

}  // namespace coilsim::physics
