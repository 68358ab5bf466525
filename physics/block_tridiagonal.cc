#include "physics/block_tridiagonal.h"

#include <algorithm>

namespace coilsim::physics {

void BlockTridiagonal::Resize(int block_count) {
  diag_.assign(block_count, Mat6::Zero());
  upper_.assign(block_count > 0 ? block_count - 1 : 0, Mat6::Zero());
  pivot_.assign(block_count, Eigen::LLT<Mat6>());
  gain_.assign(upper_.size(), Mat6::Zero());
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
    schur = diag_[i];
    if (i > 0) schur.noalias() -= upper_[i - 1].transpose() * gain_[i - 1];
    pivot_[i].compute(schur);
    if (pivot_[i].info() != Eigen::Success) return false;
    if (i + 1 < n) gain_[i] = pivot_[i].solve(upper_[i]);
  }
  return true;
}

void BlockTridiagonal::Solve(Eigen::VectorXd* b) const {
  const int n = block_count();
  Eigen::VectorXd& x = *b;
  // Forward: y_i = b_i - G_{i-1}^T y_{i-1}.
  for (int i = 1; i < n; ++i) {
    x.segment<6>(6 * i).noalias() -= gain_[i - 1].transpose() * x.segment<6>(6 * i - 6);
  }
  // Backward: x_i = S_i^-1 y_i - G_i x_{i+1}.
  for (int i = n - 1; i >= 0; --i) {
    Vec6 yi = pivot_[i].solve(Vec6(x.segment<6>(6 * i)));
    if (i + 1 < n) yi.noalias() -= gain_[i] * x.segment<6>(6 * i + 6);
    x.segment<6>(6 * i) = yi;
  }
}

void BlockTridiagonal::SolveColumns(Eigen::Ref<Eigen::MatrixXd> x) const {
  const int n = block_count();
  for (int i = 1; i < n; ++i) {
    x.middleRows<6>(6 * i).noalias() -= gain_[i - 1].transpose() * x.middleRows<6>(6 * i - 6);
  }
  for (int i = n - 1; i >= 0; --i) {
    pivot_[i].solveInPlace(x.middleRows<6>(6 * i));
    if (i + 1 < n) x.middleRows<6>(6 * i).noalias() -= gain_[i] * x.middleRows<6>(6 * i + 6);
  }
}

void BlockTridiagonal::SolveColumns(Eigen::Matrix<double, Eigen::Dynamic, 3>* b, int first) const {
  const int n = block_count();
  auto& x = *b;
  for (int i = std::max(first, 0) + 1; i < n; ++i) {
    x.middleRows<6>(6 * i).noalias() -= gain_[i - 1].transpose() * x.middleRows<6>(6 * i - 6);
  }
  for (int i = n - 1; i >= 0; --i) {
    Eigen::Matrix<double, 6, 3> yi = pivot_[i].solve(Eigen::Matrix<double, 6, 3>(x.middleRows<6>(6 * i)));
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
    inv[i] = pivot_[i].solve(Mat6::Identity());
    if (i + 1 < n) {
      gc.noalias() = gain_[i] * inv[i + 1];
      inv[i].noalias() += gc * gain_[i].transpose();
    }
  }
}

}  // namespace coilsim::physics
