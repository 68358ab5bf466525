#pragma once
// The dense matrix of a block-tridiagonal one, for the tests that check the
// chain's factors against Eigen's dense factorisations and inverses.
#include <Eigen/Core>

#include "physics/block_tridiagonal.h"

namespace coilsim::physics::test_chain {

inline Eigen::MatrixXd DenseOf(const BlockTridiagonal& a) {
  const int n = a.block_count();
  Eigen::MatrixXd dense = Eigen::MatrixXd::Zero(6 * n, 6 * n);
  for (int i = 0; i < n; ++i) {
    dense.block<6, 6>(6 * i, 6 * i) = a.diag(i);
    if (i + 1 < n) {
      dense.block<6, 6>(6 * i, 6 * i + 6) = a.upper(i);
      dense.block<6, 6>(6 * i + 6, 6 * i) = a.upper(i).transpose();
    }
  }
  return dense;
}

}  // namespace coilsim::physics::test_chain
