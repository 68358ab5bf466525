#pragma once
// The coil's compliance in contact space, W = H C H^T (paper eq. 4), from
// the factorised chain matrix A = C^-1 without forming X = C H^T.
//
// With A = L D L^T factorised as in BlockTridiagonal (Schur complements S_i,
// gains G_i = S_i^-1 U_i), the blocks of C = A^-1 are (Takahashi, Fagan and
// Chin 1973; Erisman and Tinney, CACM 1975):
//   C_{n-1,n-1} = S_{n-1}^-1,   C_jj = S_j^-1 + G_j C_{j+1,j+1} G_j^T,
//   C_ij = (-G_i)(-G_{i+1}) ... (-G_{j-1}) C_jj   for i < j,
// which is what back substitution computes for a load at node j. A contact
// alpha's row of H is a sum over its nodes k of w_k D_alpha E_t^T (D_alpha:
// its directions, rows of its frame; E_t: the translational block), so
//   W_ab = sum_{k in a, l in b} w_k w_l D_a (C_{n_k n_l})_tt D_b^T.
// Sweeping the nodes in order, each contact carries the row
// Z_a(j) = sum_{k: n_k < j} r_k (-G_{n_k}) ... (-G_{j-1}) (K x 6), and at
// every node j that a contact touches, Z_a(j) C_jj r_l^T adds the pairs
// (n_k < j, n_l = j) to W_ab and their transposes to W_ba; pairs at one node
// use C_jj directly. The rows are carried in groups: those that reached a
// node `base` stay as they were there while one 6 x 6 product
// P = (-G_base) ... (-G_{j-1}) follows the sweep, and Z_a(j) C_jj r_l^T is
// taken as Z_a(base) (P C_jj r_l^T); they are rebased (Z_a <- Z_a P) only
// from time to time, and a grouped row that takes a new entry is rebased
// alone. A contact's entries at nodes j and j + 1 (a segment's two nodes)
// meet the rows carried to j together, as the one load
// C_jj r_j^T + C_{j,j+1} r_{j+1}^T (C_{j,j+1} = -G_j C_{j+1,j+1}), which
// halves the pair products. The cost is O(m^2 K^2) for W plus, for the rows
// carried, far less than O(N K m) (one (K m_active) x 6 times 6 x 6 product
// per node, the cost before the grouping), against O(N K m) block solves of
// 6 x 6 (four times the work per node) for X = C H^T. On the same states of
// the sphere-3d deployment (Compute alone, median of 200, k = 3), 52 / 95 /
// 109 contacts: carried per node 103 / 340 / 455 us, grouped 54 / 182 /
// 229, grouped with the joint loads 47 / 143 / 178. The correction X f is
// then a single solve of A dq = H^T f.
//
// Held nodes are decoupled rows of A (identity, no neighbours): a contact
// gives them no entry, and their zero gain stops what is carried across them.
#include <cassert>
#include <cstdint>
#include <vector>

#include <Eigen/Core>

#include "physics/block_tridiagonal.h"

namespace coilsim::physics {

class ContactSpaceCompliance {
 public:
  // Sizes the workspace for `node_count` nodes and up to `max_contacts`
  // contacts with 4 nodes each; Update and Compute do not allocate after.
  void Resize(int node_count, int max_contacts);

  // The diagonal blocks of C for the factorised `system` (O(N)); call after
  // each factorisation, before Compute (with the same system).
  void Update(const BlockTridiagonal& system);

  // Entries of H: contact `contact` moves by `weight` times the
  // translation of `node` (1, signed; the other segment of a self-contact
  // enters with negative weights).
  void ClearEntries() { entries_.clear(); }
  void AddEntry(int contact, int node, double weight) {
    assert(contact >= 0 && contact < static_cast<int>(slot_of_contact_.size()));
    assert(node >= 0 && node < static_cast<int>(inverse_diagonal_.size()));
    entries_.push_back({node, contact, weight});
  }

  // W (k m x k m, m/N) for contacts 0 .. m-1 (m <= max_contacts) with
  // k = 3 (frame rows [n t s] of frames[a]) or k = 1 (the normal: row 0
  // alone), from the factors of `system` (the one given to Update). Sorts
  // the entries.
  void Compute(const BlockTridiagonal& system, int k, const std::vector<Eigen::Matrix3d>& frames, int m,
               Eigen::Ref<Eigen::MatrixXd> w);

  // W by parts (k = 3), for a solver that asks for few of its columns
  // (ComplianceColumns): after the entries are added, GroupEntries(m); then
  // any contact's diagonal block, its row carried along the chain between
  // its own nodes (O(nodes spanned)), and any block column, one solve of
  // the chain with the contact's loads (O(N + entries)). Neither allocates.
  void GroupEntries(int m);
  Eigen::Matrix3d DiagonalBlock(const BlockTridiagonal& system, const std::vector<Eigen::Matrix3d>& frames,
                                int contact) const;
  void Column(const BlockTridiagonal& system, const std::vector<Eigen::Matrix3d>& frames, int m, int contact,
              Eigen::Ref<Eigen::MatrixXd> column);

 private:
  struct Entry {
    int node;
    int contact;
    double weight;
  };
  template <int K>
  void ComputeK(const BlockTridiagonal& system, const std::vector<Eigen::Matrix3d>& frames, int m,
                Eigen::Ref<Eigen::MatrixXd> w);

  std::vector<Mat6> inverse_diagonal_;  // C_jj
  std::vector<Entry> entries_;
  std::vector<uint8_t> partnered_;       // per entry (in Compute's order): met the carried rows with its contact's entry at the node before
  std::vector<Entry> by_contact_;        // entries_ grouped by contact (GroupEntries), by node within a contact
  std::vector<int> contact_start_;       // contact c's entries: by_contact_[contact_start_[c] .. contact_start_[c + 1])
  Eigen::Matrix<double, Eigen::Dynamic, 3> loads_;  // 6N x 3, Column's right-hand sides and solution
  std::vector<int> slot_of_contact_;    // row block of a contact in carried_, -1: not yet reached
  std::vector<int> contact_of_slot_;
  // (3 max_contacts) x 6, row-major: the rows Z_a, K per slot, each slot's
  // block contiguous (carried and multiplied one fixed-size block at a time).
  Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor> carried_;
};

}  // namespace coilsim::physics
