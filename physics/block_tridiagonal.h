#pragma once
// A symmetric block-tridiagonal matrix with 6x6 blocks: the tangent matrix of
// a chain of beams (each node couples only with its two neighbours).
// Factorisation and solves are O(n) block operations (block LDL^T, "Thomas"
// algorithm; each 6x6 pivot is Cholesky-factored and its inverse kept, so
// that every later use is a fixed-size product); no dense matrix is ever formed.
// All storage is sized once (Resize) and reused: Factorize and Solve do not
// allocate.
#include <cstdint>
#include <vector>

#include <Eigen/Core>

namespace coilsim::physics {

using Vec6 = Eigen::Matrix<double, 6, 1>;
using Mat6 = Eigen::Matrix<double, 6, 6>;

class BlockTridiagonal {
 public:
  void Resize(int block_count);
  int block_count() const { return static_cast<int>(diag_.size()); }
  void SetZero();

  Mat6& diag(int i) { return diag_[i]; }
  const Mat6& diag(int i) const { return diag_[i]; }
  // The block at (i, i + 1); block (i + 1, i) is its transpose.
  Mat6& upper(int i) { return upper_[i]; }
  const Mat6& upper(int i) const { return upper_[i]; }

  // y = A x (x and y of size 6 * block_count).
  void Multiply(const Eigen::VectorXd& x, Eigen::VectorXd* y) const;

  // Factorises A; returns false when a pivot block is not positive definite.
  bool Factorize();
  // Solves A x = b in place (b becomes x); needs a successful Factorize().
  void Solve(Eigen::VectorXd* b) const;
  // The same for several right-hand sides at once (6 * block_count rows).
  void SolveColumns(Eigen::Ref<Eigen::MatrixXd> b) const;
  // Three right-hand sides whose blocks before `first` are zero (fixed-size
  // block products).
  void SolveColumns(Eigen::Matrix<double, Eigen::Dynamic, 3>* b, int first = 0) const;

  // After Factorize(): the diagonal blocks of A^-1 (`c` resized to
  // block_count), O(n): C_{n-1} = S_{n-1}^-1, C_i = S_i^-1 + G_i C_{i+1} G_i^T.
  void InverseDiagonal(std::vector<Mat6>* c) const;
  // After Factorize(): G_i = S_i^-1 U_i (i < block_count - 1); the blocks of
  // A^-1 above the diagonal are C_ij = (-G_i) ... (-G_{j-1}) C_jj.
  const Mat6& gain(int i) const { return gain_[i]; }

 private:
  std::vector<Mat6> diag_;
  std::vector<Mat6> upper_;
  std::vector<Mat6> pivot_inverse_;  // S_i^-1 of the Schur complements S_i (from their Cholesky factors)
  std::vector<Mat6> gain_;           // G_i = S_i^-1 U_i
  // 1 where block i is decoupled: its pivot S_i is exactly the identity and
  // its couplings U_{i-1}, U_i are exactly zero (a held node's row), so that
  // S_i^-1 = I and G_i = 0: the factorisation, the solves and the inverse's
  // diagonal take such a block as it is (the same values, without the 6 x 6
  // products: most of the chain while the coil is in the catheter).
  std::vector<uint8_t> decoupled_;
};

}  // namespace coilsim::physics
