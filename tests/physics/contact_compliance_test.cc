// The contact-space compliance W = H A^-1 H^T from the chain's factors,
// checked against the dense inverse of the same matrix (Eigen's LLT).
#include "physics/contact_compliance.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <utility>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "tests/physics/dense_chain.h"

namespace coilsim::physics {
namespace {

struct Chain {
  BlockTridiagonal a;
  Eigen::MatrixXd dense;
};

using test_chain::DenseOf;

// A random SPD block-tridiagonal matrix; node `held` (if >= 0) decoupled
// with an identity row, as free_motion.cc sets a held node.
Chain RandomChain(int n, int held, std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Chain c;
  c.a.Resize(n);
  for (int i = 0; i < n; ++i) {
    Mat6 g;
    for (int r = 0; r < 6; ++r)
      for (int k = 0; k < 6; ++k) g(r, k) = u(*rng);
    c.a.diag(i) = g * g.transpose() + 8.0 * Mat6::Identity();
    if (i + 1 < n) {
      for (int r = 0; r < 6; ++r)
        for (int k = 0; k < 6; ++k) c.a.upper(i)(r, k) = 1.5 * u(*rng);
    }
  }
  if (held >= 0) {
    c.a.diag(held).setIdentity();
    if (held > 0) c.a.upper(held - 1).setZero();
    if (held + 1 < n) c.a.upper(held).setZero();
  }
  c.dense = DenseOf(c.a);
  return c;
}

Eigen::Matrix3d RandomFrame(std::mt19937* rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k) m(r, k) = u(*rng);
  const Eigen::HouseholderQR<Eigen::Matrix3d> qr(m);
  return Eigen::Matrix3d(qr.householderQ()).transpose();  // orthonormal rows
}

TEST(InverseDiagonal, MatchesTheDenseInverse) {
  std::mt19937 rng(3);
  const Chain c = RandomChain(17, 9, &rng);
  BlockTridiagonal a = c.a;
  ASSERT_TRUE(a.Factorize());
  std::vector<Mat6> diag;
  a.InverseDiagonal(&diag);
  const Eigen::MatrixXd inverse = c.dense.llt().solve(Eigen::MatrixXd::Identity(c.dense.rows(), c.dense.cols()));
  ASSERT_EQ(diag.size(), 17u);
  for (int i = 0; i < 17; ++i) {
    const Mat6 expected = inverse.block<6, 6>(6 * i, 6 * i);
    EXPECT_LT((diag[i] - expected).norm(), 1e-12 * expected.norm()) << "node " << i;
  }
}

// W by parts (k = 3): each diagonal block and each block column against
// the dense H C H^T.
void CheckByParts(const BlockTridiagonal& a, const std::vector<Eigen::Matrix3d>& frames, int m,
                  const Eigen::MatrixXd& expected, ContactSpaceCompliance* compliance) {
  compliance->GroupEntries(m);
  Eigen::MatrixXd column = Eigen::MatrixXd::Constant(3 * m, 3, 5.0);  // overwritten
  for (int c = 0; c < m; ++c) {
    const Eigen::Matrix3d diagonal = compliance->DiagonalBlock(a, frames, c);
    EXPECT_LT((diagonal - expected.block<3, 3>(3 * c, 3 * c)).norm(), 1e-12 * expected.norm()) << "contact " << c;
    compliance->Column(a, frames, m, c, column);
    EXPECT_LT((column - expected.middleCols<3>(3 * c)).norm(), 1e-12 * expected.norm()) << "contact " << c;
  }
}

// Contacts with 2 or 4 nodes (signed weights, as a self-contact), nodes
// shared between contacts, one entry at the held node left out as the
// response leaves it out, contacts listed out of node order.
void CheckAgainstDense(int k, unsigned seed) {
  std::mt19937 rng(seed);
  const int n = 23;
  const int held = 15;
  const Chain c = RandomChain(n, held, &rng);
  BlockTridiagonal a = c.a;
  ASSERT_TRUE(a.Factorize());
  const Eigen::MatrixXd inverse = c.dense.llt().solve(Eigen::MatrixXd::Identity(6 * n, 6 * n));
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::uniform_int_distribution<int> element(0, n - 2);
  const int m = 9;
  std::vector<Eigen::Matrix3d> frames(m);
  ContactSpaceCompliance compliance;
  compliance.Resize(n, m);
  compliance.Update(a);
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(k * m, 6 * n);  // H, rows k per contact
  for (int ci = 0; ci < m; ++ci) {
    frames[ci] = RandomFrame(&rng);
    const int e = ci == 0 ? 3 : element(rng);  // contacts 0 and 1 share node 4
    const double xi = u(rng);
    int nodes[4] = {e, e + 1, -1, -1};
    double weights[4] = {1.0 - xi, xi, 0.0, 0.0};
    int count = 2;
    if (ci == 1) {
      nodes[0] = 4;
      nodes[1] = 5;
    }
    if (ci % 3 == 2) {  // a self-contact: the other segment with negative weights
      const int o = element(rng);
      const double eta = u(rng);
      nodes[2] = o;
      nodes[3] = o + 1;
      weights[2] = -(1.0 - eta);
      weights[3] = -eta;
      count = 4;
    }
    if (ci == 4) {  // a contact at the held node
      nodes[0] = held - 1;
      nodes[1] = held;
    }
    for (int i = 0; i < count; ++i) {
      if (nodes[i] == held) continue;
      compliance.AddEntry(ci, nodes[i], weights[i]);
      h.block(k * ci, 6 * nodes[i], k, 3) += weights[i] * frames[ci].topRows(k);
    }
  }
  const Eigen::MatrixXd expected = h * inverse * h.transpose();
  Eigen::MatrixXd w = Eigen::MatrixXd::Constant(k * m, k * m, 99.0);  // overwritten
  compliance.Compute(a, k, frames, m, w);
  EXPECT_LT((w - expected).norm(), 1e-12 * expected.norm());
  EXPECT_LT((w - w.transpose()).norm(), 1e-12 * expected.norm());
  if (k == 3) CheckByParts(a, frames, m, expected, &compliance);
}

TEST(ContactSpaceCompliance, FrameRowsMatchTheDenseInverse) {
  for (unsigned seed = 1; seed <= 5; ++seed) CheckAgainstDense(3, seed);
}

TEST(ContactSpaceCompliance, NormalsMatchTheDenseInverse) {
  for (unsigned seed = 1; seed <= 5; ++seed) CheckAgainstDense(1, seed);
}

// As the step uses it: one object for the main solve (k = 3) and then the
// passes (k = 1, other contacts), W a corner of storage sized for more
// contacts; the coil's proximal nodes held (a run ending at the last node);
// a contact at node 0, one whose nodes are all held (its row and column
// zero), one with a node twice (a self-contact of segments e and e + 1).
TEST(ContactSpaceCompliance, ReusedObjectHeldEndAndEdgeNodes) {
  std::mt19937 rng(11);
  const int n = 19;
  const int first_held = 15;  // nodes 15 .. 18 held
  Chain c = RandomChain(n, -1, &rng);
  for (int h = first_held; h < n; ++h) {
    c.a.diag(h).setIdentity();
    c.a.upper(h - 1).setZero();
    if (h + 1 < n) c.a.upper(h).setZero();
  }
  c.dense = DenseOf(c.a);
  BlockTridiagonal a = c.a;
  ASSERT_TRUE(a.Factorize());
  const Eigen::MatrixXd inverse = c.dense.llt().solve(Eigen::MatrixXd::Identity(6 * n, 6 * n));
  const int cap = 12;
  ContactSpaceCompliance compliance;
  compliance.Resize(n, cap);
  compliance.Update(a);
  Eigen::MatrixXd storage = Eigen::MatrixXd::Constant(3 * cap, 3 * cap, 7.0);
  struct Node {
    int node;
    double weight;
  };
  auto check = [&](int k, const std::vector<std::vector<Node>>& contacts, unsigned seed) {
    std::mt19937 frame_rng(seed);
    const int m = static_cast<int>(contacts.size());
    std::vector<Eigen::Matrix3d> frames(cap, Eigen::Matrix3d::Identity());
    Eigen::MatrixXd h = Eigen::MatrixXd::Zero(k * m, 6 * n);
    compliance.ClearEntries();
    for (int ci = 0; ci < m; ++ci) {
      frames[ci] = RandomFrame(&frame_rng);
      for (const Node& e : contacts[ci]) {
        if (e.node >= first_held) continue;  // as the response leaves held nodes out
        compliance.AddEntry(ci, e.node, e.weight);
        h.block(k * ci, 6 * e.node, k, 3) += e.weight * frames[ci].topRows(k);
      }
    }
    const Eigen::MatrixXd expected = h * inverse * h.transpose();
    auto w = storage.topLeftCorner(k * m, k * m);
    compliance.Compute(a, k, frames, m, w);
    EXPECT_LT((w - expected).norm(), 1e-12 * expected.norm()) << "k = " << k;
    if (k == 3) CheckByParts(a, frames, m, expected, &compliance);
    return Eigen::MatrixXd(w);
  };
  const std::vector<std::vector<Node>> main = {
      {{0, 0.7}, {1, 0.3}},                          // at node 0
      {{16, 0.5}, {17, 0.5}},                        // all held
      {{6, 0.4}, {7, 0.6}, {7, -0.2}, {8, -0.8}},    // node 7 twice
      {{14, 0.9}, {15, 0.1}},                        // next to the held run
      {{3, 0.5}, {4, 0.5}, {11, -0.25}, {12, -0.75}},
      {{9, 1.0}, {10, 0.0}},
  };
  const Eigen::MatrixXd w3 = check(3, main, 5);
  EXPECT_EQ(w3.block(3, 0, 3, w3.cols()).norm(), 0.0);  // the held contact's rows and columns
  EXPECT_EQ(w3.block(0, 3, w3.rows(), 3).norm(), 0.0);
  const std::vector<std::vector<Node>> pass = {
      {{12, 0.2}, {13, 0.8}},
      {{2, 0.5}, {3, 0.5}},
      {{13, 0.6}, {14, 0.4}, {0, -0.5}, {1, -0.5}},
  };
  check(1, pass, 6);
  check(3, main, 5);  // and back: nothing left over from the passes
}

// A chain like the coil's: each element a stiffness of rank 6 (its rigid
// motions free), a light mass on every node, so that C couples the two
// ends of the chain about as strongly as neighbours (the random chains
// above are diagonally dominant: their C decays along the chain and would
// hide an error at a distance). 180 nodes, 100 contacts packed densely
// at places and sparse at others, a third of them self-contacts with a
// segment far away, a held run in the middle: the rows carried along are
// rebased at many nodes and based rows take new entries. Each block of W
// is checked against the dense inverse relative to its own diagonal
// blocks (sqrt(|W_aa| |W_bb|)), which a far block's error would not hide in.
void CheckLongStiffChain(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int n = 180;
  const int held_begin = 120, held_end = 124;  // nodes 120 .. 123 held
  BlockTridiagonal chain;
  chain.Resize(n);
  chain.SetZero();
  for (int i = 0; i < n; ++i) chain.diag(i) = 1e-3 * Mat6::Identity();
  for (int e = 0; e + 1 < n; ++e) {
    Eigen::Matrix<double, 12, 6> r;
    for (int row = 0; row < 12; ++row)
      for (int col = 0; col < 6; ++col) r(row, col) = u(rng);
    const Eigen::Matrix<double, 12, 12> ke = r * r.transpose();
    chain.diag(e) += ke.topLeftCorner<6, 6>();
    chain.diag(e + 1) += ke.bottomRightCorner<6, 6>();
    chain.upper(e) += ke.topRightCorner<6, 6>();
  }
  for (int h = held_begin; h < held_end; ++h) {
    chain.diag(h).setIdentity();
    chain.upper(h - 1).setZero();
    chain.upper(h).setZero();
  }
  const Eigen::MatrixXd dense = DenseOf(chain);
  ASSERT_TRUE(chain.Factorize());
  const Eigen::MatrixXd inverse = dense.llt().solve(Eigen::MatrixXd::Identity(6 * n, 6 * n));
  ASSERT_LT((dense * inverse - Eigen::MatrixXd::Identity(6 * n, 6 * n)).norm(), 1e-6);
  const int m = 100;
  std::vector<Eigen::Matrix3d> frames(m);
  std::vector<int> first_node(m);
  ContactSpaceCompliance compliance;
  compliance.Resize(n, m);
  compliance.Update(chain);
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(3 * m, 6 * n);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  std::uniform_int_distribution<int> dense_part(10, 40), anywhere(0, n - 2);
  for (int ci = 0; ci < m; ++ci) {
    frames[ci] = RandomFrame(&rng);
    const int e = ci < 50 ? dense_part(rng) : anywhere(rng);  // 50 contacts within 31 elements
    first_node[ci] = e;
    const double xi = unit(rng);
    std::vector<std::pair<int, double>> nodes = {{e, 1.0 - xi}, {e + 1, xi}};
    if (ci % 3 == 1) {
      const int o = anywhere(rng);
      const double eta = unit(rng);
      nodes.push_back({o, -(1.0 - eta)});
      nodes.push_back({o + 1, -eta});
    }
    for (const auto& [node, weight] : nodes) {
      if (node >= held_begin && node < held_end) continue;
      compliance.AddEntry(ci, node, weight);
      h.block(3 * ci, 6 * node, 3, 3) += weight * frames[ci];
    }
  }
  const Eigen::MatrixXd inverse_h = inverse * h.transpose();
  for (const int k : {3, 1}) {
    Eigen::MatrixXd expected(k * m, k * m);
    for (int ci = 0; ci < m; ++ci) {
      for (int cj = 0; cj < m; ++cj) {
        expected.block(k * ci, k * cj, k, k) = h.middleRows(3 * ci, k) * inverse_h.middleCols(3 * cj, k);
      }
    }
    Eigen::MatrixXd w(k * m, k * m);
    compliance.Compute(chain, k, frames, m, w);
    double worst = 0.0, far_coupling = 0.0;
    for (int a = 0; a < m; ++a) {
      for (int b = 0; b < m; ++b) {
        const double scale =
            std::sqrt(expected.block(k * a, k * a, k, k).norm() * expected.block(k * b, k * b, k, k).norm());
        worst = std::max(worst, (w.block(k * a, k * b, k, k) - expected.block(k * a, k * b, k, k)).norm() / scale);
        if (first_node[a] + 80 < first_node[b] && first_node[b] < held_begin - 1) {  // far apart, one side of the held run
          far_coupling = std::max(far_coupling, expected.block(k * a, k * b, k, k).norm() / scale);
        }
      }
    }
    EXPECT_LT(worst, 1e-8) << "k = " << k << ", seed " << seed;
    EXPECT_GT(far_coupling, 0.1) << "k = " << k;  // the test means something: C couples far contacts
  }
}

TEST(ContactSpaceCompliance, LongStiffChainMatchesTheDenseInverse) {
  for (unsigned seed = 1; seed <= 3; ++seed) CheckLongStiffChain(seed);
}

TEST(ContactSpaceCompliance, NoEntriesGiveZero) {
  std::mt19937 rng(1);
  const Chain c = RandomChain(5, -1, &rng);
  BlockTridiagonal a = c.a;
  ASSERT_TRUE(a.Factorize());
  ContactSpaceCompliance compliance;
  compliance.Resize(5, 2);
  compliance.Update(a);
  std::vector<Eigen::Matrix3d> frames(2, Eigen::Matrix3d::Identity());
  Eigen::MatrixXd w = Eigen::MatrixXd::Constant(6, 6, 1.0);
  compliance.Compute(a, 3, frames, 2, w);
  EXPECT_EQ(w.norm(), 0.0);
}

}  // namespace
}  // namespace coilsim::physics
