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
  by_contact_.reserve(4 * static_cast<size_t>(max_contacts));
  partnered_.reserve(4 * static_cast<size_t>(max_contacts));
  contact_start_.reserve(static_cast<size_t>(max_contacts) + 1);
  loads_.setZero(6 * static_cast<Eigen::Index>(node_count), 3);
}

void ContactSpaceCompliance::GroupEntries(int m) {
  contact_start_.assign(static_cast<size_t>(m) + 1, 0);
  for (const Entry& e : entries_) ++contact_start_[e.contact + 1];
  for (int c = 0; c < m; ++c) contact_start_[c + 1] += contact_start_[c];
  by_contact_.resize(entries_.size());
  std::vector<int>& fill = slot_of_contact_;  // as a cursor per contact (Compute sets it afresh)
  for (int c = 0; c < m; ++c) fill[c] = contact_start_[c];
  for (const Entry& e : entries_) by_contact_[fill[e.contact]++] = e;
  for (int c = 0; c < m; ++c) {  // at most 4 entries: insertion sort by node
    for (int i = contact_start_[c] + 1; i < contact_start_[c + 1]; ++i) {
      for (int k = i; k > contact_start_[c] && by_contact_[k - 1].node > by_contact_[k].node; --k) {
        std::swap(by_contact_[k - 1], by_contact_[k]);
      }
    }
  }
}

Eigen::Matrix3d ContactSpaceCompliance::DiagonalBlock(const BlockTridiagonal& system,
                                                      const std::vector<Eigen::Matrix3d>& frames, int contact) const {
  // W_cc = sum_i r_i C_ii r_i^T + T + T^T, T = sum_{i < j} r_i C_{n_i n_j} r_j^T
  // (entries in node order), C_{n_i n_j} = (-G_{n_i}) ... (-G_{n_j - 1}) C_jj.
  Eigen::Matrix<double, 3, 6> z = Eigen::Matrix<double, 3, 6>::Zero();  // earlier entries carried to the node
  Eigen::Matrix3d own = Eigen::Matrix3d::Zero(), cross = Eigen::Matrix3d::Zero();
  const int begin = contact_start_[contact], end = contact_start_[contact + 1];
  if (begin == end) return own;
  int at = by_contact_[begin].node;
  for (int i = begin; i < end; ++i) {
    const Entry& e = by_contact_[i];
    for (; at < e.node; ++at) {
      const Eigen::Matrix<double, 3, 6> row = z;
      z.noalias() = -(row * system.gain(at));
    }
    const Eigen::Matrix3d r = e.weight * frames[contact];
    const Eigen::Matrix<double, 6, 3> y = inverse_diagonal_[e.node].leftCols<3>() * r.transpose();
    cross.noalias() += z * y;
    own.noalias() += r * y.topRows<3>();
    z.leftCols<3>() += r;
  }
  return own + cross + cross.transpose();
}

void ContactSpaceCompliance::Column(const BlockTridiagonal& system, const std::vector<Eigen::Matrix3d>& frames, int m,
                                    int contact, Eigen::Ref<Eigen::MatrixXd> column) {
  assert(column.rows() == 3 * m && column.cols() == 3);
  const int begin = contact_start_[contact], end = contact_start_[contact + 1];
  if (begin == end) {  // only held nodes: no compliance (every other path writes each block below)
    column.setZero();
    return;
  }
  loads_.setZero();
  for (int i = begin; i < end; ++i) {
    const Entry& e = by_contact_[i];
    loads_.middleRows<3>(6 * e.node) += e.weight * frames[contact].transpose();  // H_c^T
  }
  system.SolveColumns(&loads_, by_contact_[begin].node);  // X_c = C H_c^T
  for (int a = 0; a < m; ++a) {
    Eigen::Matrix3d block = Eigen::Matrix3d::Zero();
    for (int i = contact_start_[a]; i < contact_start_[a + 1]; ++i) {
      const Entry& e = by_contact_[i];
      block.noalias() += e.weight * frames[a] * loads_.middleRows<3>(6 * e.node);
    }
    column.middleRows<3>(3 * a) = block;
  }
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
  // Slots [0, based) hold their rows as they were at node `base`, and
  // p = (-G_base) ... (-G_{at-1}) carries them all to node `at` at once (one
  // 6 x 6 product per node instead of one K x 6 product per slot); slots
  // [based, active) are carried one by one and are current at `at`. When
  // what carrying the current slots one by one has cost since the last
  // rebase reaches half of what a rebase costs (one product per based
  // slot), all slots are rebased at `at` (1/8, 1/4, 1/2 and 1 measured in
  // BM_ContactCompliance: 1/4 to 1 within the noise, 1/8 slower). The same
  // products as carrying each row along, grouped differently (equal to
  // round-off).
  int active = 0;  // slots in use: contacts with an entry at a node already passed
  int based = 0;
  int pending = 0;  // slot-nodes carried one by one since the last rebase
  Mat6 p = Mat6::Identity();
  const auto rebase = [&]() {
    for (int slot = 0; slot < based; ++slot) {
      auto z = carried_.template middleRows<K>(K * slot);
      const Eigen::Matrix<double, K, 6> row = z;
      z.noalias() = row * p;
    }
    p.setIdentity();
    based = active;
    pending = 0;
  };
  partnered_.assign(entries_.size(), 0);
  int at = entries_.front().node;
  size_t e = 0;
  while (e < entries_.size()) {
    const int j = entries_[e].node;
    // Carry Z from node `at` to node j: Z <- Z (-G_at).
    for (; at < j; ++at) {
      const Mat6& gain = system.gain(at);
      if (based > 0) {
        const Mat6 carried = p;
        p.noalias() = -(carried * gain);
      }
      for (int slot = based; slot < active; ++slot) {
        auto z = carried_.template middleRows<K>(K * slot);
        const Eigen::Matrix<double, K, 6> row = z;
        z.noalias() = -(row * gain);
      }
      pending += active - based;
      if (2 * pending >= based) rebase();
    }
    size_t end = e;
    while (end < entries_.size() && entries_[end].node == j) ++end;
    size_t next_end = end;  // the entries at node j + 1: [end, next_end)
    while (next_end < entries_.size() && entries_[next_end].node == j + 1) ++next_end;
    const Mat6& c = inverse_diagonal_[j];
    size_t next = end;  // partners at j + 1, walked in contact order with f
    for (size_t f = e; f < end; ++f) {
      const Entry& ef = entries_[f];
      const Rows rf = ef.weight * frames[ef.contact].template topRows<K>();
      const Loads y = c.leftCols<3>() * rf.transpose();  // C_jj r_f^T
      // The same contact's entry at j + 1 (a segment's other node), if
      // any, is taken here with f: the rows carried to j meet
      // C_jj r_f^T + C_{j,j+1} r_g^T in one product, C_{j,j+1} = -G_j C_{j+1,j+1},
      // and so do the entries at j (the pairs (j, j + 1)); at j + 1, g
      // meets only the entries there.
      while (next < next_end && entries_[next].contact < ef.contact) ++next;
      Loads load = y;
      // (An entry taken with its own partner at j - 1 takes none: its
      // load does not meet the carried rows.)
      if (!partnered_[f] && next < next_end && entries_[next].contact == ef.contact) {
        const Entry& partner = entries_[next];
        partnered_[next] = 1;
        ++next;
        const Loads y_next = inverse_diagonal_[j + 1].leftCols<3>() *
                             (partner.weight * frames[ef.contact].template topRows<K>()).transpose();
        const Loads coupled = -(system.gain(j) * y_next);  // C_{j,j+1} r_g^T
        load += coupled;
        auto column = w.middleCols<K>(K * ef.contact);
        for (size_t g = e; g < end; ++g) {  // pairs (entry at j, partner at j + 1)
          const Entry& eg = entries_[g];
          column.template middleRows<K>(K * eg.contact).noalias() +=
              (eg.weight * frames[eg.contact].template topRows<K>()) * coupled.template topRows<3>();
        }
      }
      // Pairs (n_k < j, n_l = j), into the block column of contact ef
      // only (its transposes come with the symmetrisation below: writing
      // them here scattered one block into every block column, which at
      // 500 contacts cost most of the time).
      auto column = w.middleCols<K>(K * ef.contact);
      if (!partnered_[f]) {  // else taken at j - 1 with its partner
        if (based > 0) {
          const Loads v = p * load;  // the based slots' rows times p, applied to the load instead
          for (int slot = 0; slot < based; ++slot) {
            const int a = contact_of_slot_[slot];
            column.template middleRows<K>(K * a).noalias() += carried_.template middleRows<K>(K * slot) * v;
          }
        }
        for (int slot = based; slot < active; ++slot) {
          const int a = contact_of_slot_[slot];
          column.template middleRows<K>(K * a).noalias() += carried_.template middleRows<K>(K * slot) * load;
        }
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
      } else if (slot < based) {
        // A based slot takes a new entry: it becomes current (its row
        // times p) and moves to the end of the based ones, which then
        // count one fewer.
        const int last = --based;
        if (slot != last) {
          const Eigen::Matrix<double, K, 6> moved = carried_.template middleRows<K>(K * slot);
          carried_.template middleRows<K>(K * slot) = carried_.template middleRows<K>(K * last);
          carried_.template middleRows<K>(K * last) = moved;
          const int other = contact_of_slot_[last];
          contact_of_slot_[slot] = other;
          slot_of_contact_[other] = slot;
          contact_of_slot_[last] = eg.contact;
          slot_of_contact_[eg.contact] = last;
          slot = last;
        }
        auto z = carried_.template middleRows<K>(K * slot);
        const Eigen::Matrix<double, K, 6> row = z;
        z.noalias() = row * p;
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
