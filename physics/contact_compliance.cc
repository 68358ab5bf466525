#include "physics/contact_compliance.h"

#include <algorithm>
#include <cassert>

namespace coilsim::physics {

void ContactSpaceCompliance::Resize(int node_count, int max_contacts) {
  inverse_diagonal_.assign(node_count, Mat6::Zero());
  entries_.clear();
  entries_.reserve(4 * static_cast<size_t>(max_contacts));
  slot_of_contact_.assign(max_contacts, -1);
  contact_of_slot_.clear();
  contact_of_slot_.reserve(max_contacts);
  carried_.setZero(3 * max_contacts, 6);
}

void ContactSpaceCompliance::Update(const BlockTridiagonal& system) { system.InverseDiagonal(&inverse_diagonal_); }

void ContactSpaceCompliance::Compute(const BlockTridiagonal& system, int k, const std::vector<Eigen::Matrix3d>& frames,
                                     int m, Eigen::Ref<Eigen::MatrixXd> w) {
  assert(m >= 0 && m <= static_cast<int>(slot_of_contact_.size()) && m <= static_cast<int>(frames.size()));
  assert(system.block_count() == static_cast<int>(inverse_diagonal_.size()));
  if (k == 1) {
    ComputeK<1>(system, frames, m, w);
  } else {
    ComputeK<3>(system, frames, m, w);
  }
}

template <int K>
void ContactSpaceCompliance::ComputeK(const BlockTridiagonal& system, const std::vector<Eigen::Matrix3d>& frames,
                                      int m, Eigen::Ref<Eigen::MatrixXd> w) {
  using Rows = Eigen::Matrix<double, K, 3>;
  using Loads = Eigen::Matrix<double, 6, K>;
  w.setZero();
  if (entries_.empty()) return;
  std::sort(entries_.begin(), entries_.end(), [](const Entry& a, const Entry& b) {
    return a.node != b.node ? a.node < b.node : a.contact < b.contact;
  });
  for (int a = 0; a < m; ++a) slot_of_contact_[a] = -1;
  contact_of_slot_.clear();
  int active = 0;  // slots in use: contacts with an entry at a node already passed
  int at = entries_.front().node;
  size_t e = 0;
  while (e < entries_.size()) {
    const int j = entries_[e].node;
    // Carry Z from node `at` to node j: Z <- Z (-G_at), slot by slot
    // (fixed-size K x 6 blocks: no general matrix product).
    for (; at < j; ++at) {
      const Mat6 minus_gain = -system.gain(at);
      for (int slot = 0; slot < active; ++slot) {
        auto z = carried_.template middleRows<K>(K * slot);
        const Eigen::Matrix<double, K, 6> row = z;
        z.noalias() = row * minus_gain;
      }
    }
    size_t end = e;
    while (end < entries_.size() && entries_[end].node == j) ++end;
    const Mat6& c = inverse_diagonal_[j];
    for (size_t f = e; f < end; ++f) {
      const Entry& ef = entries_[f];
      const Rows rf = ef.weight * frames[ef.contact].template topRows<K>();
      const Loads y = c.leftCols<3>() * rf.transpose();  // C_jj r_f^T
      // Pairs (n_k < j, n_l = j), into the block column of contact ef
      // only (its transposes come with the symmetrisation below: writing
      // them here scattered one block into every block column, which at
      // 500 contacts cost most of the time).
      auto column = w.middleCols<K>(K * ef.contact);
      for (int slot = 0; slot < active; ++slot) {
        const int a = contact_of_slot_[slot];
        column.template middleRows<K>(K * a).noalias() += carried_.template middleRows<K>(K * slot) * y;
      }
      for (size_t g = e; g < end; ++g) {  // pairs at node j (both orders: half now, half by the symmetrisation)
        const Entry& eg = entries_[g];
        column.template middleRows<K>(K * eg.contact).noalias() +=
            (0.5 * eg.weight * frames[eg.contact].template topRows<K>()) * y.template topRows<3>();
      }
    }
    for (size_t g = e; g < end; ++g) {  // the entries at j join the carried rows
      const Entry& eg = entries_[g];
      int slot = slot_of_contact_[eg.contact];
      if (slot < 0) {
        slot = active++;
        slot_of_contact_[eg.contact] = slot;
        contact_of_slot_.push_back(eg.contact);
        carried_.middleRows<K>(K * slot).setZero();
      }
      carried_.block<K, 3>(K * slot, 0) += eg.weight * frames[eg.contact].template topRows<K>();
    }
    e = end;
  }
  // W = X + X^T, in place, in tiles (both halves of a tile pair stay in cache).
  const int n = K * m;
  constexpr int kTile = 64;
  for (int jb = 0; jb < n; jb += kTile) {
    const int j_end = std::min(jb + kTile, n);
    for (int ib = 0; ib <= jb; ib += kTile) {
      const int i_end = std::min(ib + kTile, n);
      for (int j = jb; j < j_end; ++j) {
        const int i_last = ib == jb ? j : i_end;  // the diagonal tile: i < j
        for (int i = ib; i < i_last; ++i) {
          const double v = w(i, j) + w(j, i);
          w(i, j) = v;
          w(j, i) = v;
        }
      }
    }
  }
  for (int i = 0; i < n; ++i) w(i, i) *= 2.0;
}

}  // namespace coilsim::physics
