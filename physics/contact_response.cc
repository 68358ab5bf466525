#include "physics/contact_response.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "physics/collision.h"
#include "physics/geometry.h"
#include "physics/stopwatch.h"

namespace coilsim::physics {
namespace {

struct NodeWeight {
  int node;
  double weight;
};

// The nodes a contact's relative displacement depends on (up to 4).
int NodesOf(const Contact& c, NodeWeight out[4]) {
  int n = 0;
  out[n++] = {c.element, 1.0 - c.xi};
  out[n++] = {c.element + 1, c.xi};
  if (c.kind == ContactKind::kSelf) {
    out[n++] = {c.other_element, -(1.0 - c.other_xi)};
    out[n++] = {c.other_element + 1, -c.other_xi};
  }
  return n;
}

Mat3 FrameRows(const Contact& c) {
  Mat3 f;
  f.row(0) = c.normal.transpose();
  f.row(1) = c.tangent1.transpose();
  f.row(2) = c.tangent2.transpose();
  return f;
}

Vec3 ContactPoint(const CoilPose& pose, const Contact& c) {
  return (1.0 - c.xi) * pose.x_m[c.element] + c.xi * pose.x_m[c.element + 1];
}

// The wall's compliance kernel g(d) / e (m/N) between two wall contact points (eq. 5).
double WallKernel(const WallCompliance& wall, const Vec3& a, const Vec3& b) {
  const double s = wall.falloff_m;
  return std::exp(-0.5 * (a - b).squaredNorm() / (s * s)) / (M_PI * s * wall.elasticity_pa);
}

// The wall's block of W between wall contacts a and b (eq. 5, in their
// frames), g F_a F_b^T, given their kernel g = g(|p_a - p_b|) / e.
Mat3 WallBlock(const SimData& d, double g, int a, int b) {
  return g * d.contact_frames[a] * d.contact_frames[b].transpose();
}

// Each wall contact's point on the coil, into d.contact_point_m.
void WallContactPoints(const CoilPose& pose, SimData* data) {
  SimData& d = *data;
  for (size_t a = 0; a < d.contacts.size(); ++a) {
    if (d.contacts[a].kind == ContactKind::kWall) d.contact_point_m[a] = ContactPoint(pose, d.contacts[a]);
  }
}

// Adds the wall's part of W (eq. 5) between every two wall contacts of
// d.contacts: g(|p_a - p_b|) / e times F_a F_b^T (k = 3) or n_a . n_b (k = 1).
// The kernel is symmetric: each pair's is evaluated once, for both blocks
// (each formed as before: the same values to the bit).
void AddWallBlocks(const WallCompliance& wall, const CoilPose& pose, SimData* data, int k,
                   Eigen::Ref<Eigen::MatrixXd> w) {
  SimData& d = *data;
  const int m = static_cast<int>(d.contacts.size());
  WallContactPoints(pose, data);
  for (int a = 0; a < m; ++a) {
    const Contact& ca = d.contacts[a];
    if (ca.kind != ContactKind::kWall) continue;
    const Vec3& pa = d.contact_point_m[a];
    for (int b = a; b < m; ++b) {
      const Contact& cb = d.contacts[b];
      if (cb.kind != ContactKind::kWall) continue;
      const double g = WallKernel(wall, pa, d.contact_point_m[b]);
      if (k == 1) {
        const double v = g * ca.normal.dot(cb.normal);
        w(a, b) += v;
        if (b != a) w(b, a) += v;
      } else {
        w.block<3, 3>(3 * a, 3 * b) += WallBlock(d, g, a, b);
        if (b != a) w.block<3, 3>(3 * b, 3 * a) += WallBlock(d, g, b, a);
      }
    }
  }
}

void CountKinds(const std::vector<Contact>& contacts, ContactStepStats* stats) {
  for (const Contact& c : contacts) {
    if (c.kind == ContactKind::kWall) ++stats->wall;
    if (c.kind == ContactKind::kSelf) ++stats->self;
    if (c.kind == ContactKind::kObstacle) ++stats->obstacle;
    if (c.kind == ContactKind::kCatheter) ++stats->catheter;
  }
}

// H's entries and the contact frames for d.contacts (held nodes have none),
// and the diagonal blocks of C for the step's factors.
void CoilEntries(SimData* data) {
  SimData& d = *data;
  const CoilData& coil = d.coils[d.active_coil];
  if (!d.compliance_current) {
    d.compliance.Update(d.system);
    d.compliance_current = true;
  }
  d.compliance.ClearEntries();
  NodeWeight nodes[4];
  const int m = static_cast<int>(d.contacts.size());
  for (int a = 0; a < m; ++a) {
    const Contact& c = d.contacts[a];
    d.contact_frames[a] = FrameRows(c);
    const int count = NodesOf(c, nodes);
    for (int i = 0; i < count; ++i) {
      if (!coil.held[nodes[i].node]) d.compliance.AddEntry(a, nodes[i].node, nodes[i].weight);
    }
  }
}

// The step's compliance in contact space, W_coil = H C H^T (k = 3: frame
// rows [n t s]; k = 1: normals), for d.contacts.
void CoilCompliance(SimData* data, int k, Eigen::Ref<Eigen::MatrixXd> w) {
  SimData& d = *data;
  CoilEntries(data);
  d.compliance.Compute(d.system, k, d.contact_frames, static_cast<int>(d.contacts.size()), w);
}

// The same contact in the last step (same kind and segments; of a line
// contact's two, the one nearest along the segment, the first of them on a
// tie): its index in d.previous_contacts, -1: none. Only the last step's
// contacts on ca's element are walked, in their order (IndexPreviousContacts).
int PreviousMatch(const SimData& d, const Contact& ca) {
  int match = -1;
  if (ca.element < 0 || ca.element >= static_cast<int>(d.previous_first_of_element.size())) return match;
  for (int p = d.previous_first_of_element[ca.element]; p >= 0; p = d.previous_next_of_element[p]) {
    const Contact& cp = d.previous_contacts[p];
    if (cp.kind != ca.kind || cp.element != ca.element || cp.other_element != ca.other_element ||
        cp.other_coil != ca.other_coil) {
      continue;
    }
    if (match < 0 || std::abs(cp.xi - ca.xi) < std::abs(d.previous_contacts[match].xi - ca.xi)) {
      match = p;
    }
  }
  return match;
}

// Chains the last step's contacts by element, each chain in increasing index
// (O(contacts + elements); the match was a scan of every previous contact
// for every contact, O(m^2)).
void IndexPreviousContacts(SimData* data) {
  SimData& d = *data;
  std::fill(d.previous_first_of_element.begin(), d.previous_first_of_element.end(), -1);
  d.previous_next_of_element.resize(d.previous_contacts.size());  // within capacity: no allocation
  for (int p = static_cast<int>(d.previous_contacts.size()) - 1; p >= 0; --p) {
    const int e = d.previous_contacts[p].element;
    d.previous_next_of_element[p] = -1;
    if (e < 0 || e >= static_cast<int>(d.previous_first_of_element.size())) continue;
    d.previous_next_of_element[p] = d.previous_first_of_element[e];
    d.previous_first_of_element[e] = p;
  }
}

// Whether the main solve forms W by parts (every diagonal block, and a
// block column only where the solver asks for it: a contact whose force is
// not zero) rather than whole. Measured on the sphere-3d deployment with
// either form throughout (docs/BENCHMARKS.md): W whole costs about 60 ns per
// contact pair (m^2), a column about 45 us on the 201-node chain (one solve
// of it: 0.22 us a node); the columns asked for are about those of the
// contacts that carried a force in the last step (`warm`), taken here twice
// over, plus a few new ones. Most contacts within the alarm distance carry
// none (5 % of 400 in the five-coil embolization's last coil, 30 % in the
// sphere-3d deployment), so the columns pay where m is large. The constants
// were fitted before the block solve kept its pivots' inverses; since, W
// whole costs about 40 ns a pair and a column's chain solve 10 us, both
// lower in about the same ratio, and at 146 contacts in the sphere-3d coil
// the two forms were measured to cost the same (docs/BENCHMARKS.md).
bool FormByParts(int m, int warm, int nodes) {
  constexpr double kWholePerPairS = 60e-9;  // s
  constexpr double kColumnPerNodeS = 0.22e-6;  // s
  const double columns = 2.0 * warm + 8.0;
  return columns * kColumnPerNodeS * nodes < kWholePerPairS * m * m;
}

// W = H C H^T + W_wall by parts, scaled by 1 / scale, the columns kept in
// the storage of the dense W (d.contact_w) in the order they are asked for.
class ColumnsOnDemand : public ComplianceColumns {
 public:
  ColumnsOnDemand(const SimModel& model, SimData* data, int m) : d_(*data), m_(m) {
    const CoilData& coil = d_.coils[d_.active_coil];
    d_.compliance.GroupEntries(m);
    wall_ = model.wall ? &model.wall->compliance() : nullptr;
    if (wall_ != nullptr) WallContactPoints(coil.pose, data);  // once, for the diagonal and the columns
    double trace = 0.0;
    for (int a = 0; a < m; ++a) {
      Mat3 block = d_.compliance.DiagonalBlock(d_.system, d_.contact_frames, a);
      const Contact& ca = d_.contacts[a];
      if (wall_ != nullptr && ca.kind == ContactKind::kWall) {
        const Vec3& pa = d_.contact_point_m[a];
        block += WallKernel(*wall_, pa, pa) * Mat3::Identity();  // F F^T = I
      }
      d_.contact_diagonal[a] = block;
      d_.contact_column_slot[a] = -1;
      trace += block.trace();
    }
    scale_ = trace / (3.0 * m);
    for (int a = 0; a < m; ++a) d_.contact_diagonal[a] /= scale_;
  }
  double scale() const { return scale_; }
  int columns_formed() const { return slots_; }

  Mat3 Diagonal(int c) override { return d_.contact_diagonal[c]; }
  const double* Column(int c, Eigen::Index* stride) override {
    auto& storage = d_.contact_w;
    *stride = storage.outerStride();
    int& slot = d_.contact_column_slot[c];
    if (slot < 0) {
      slot = slots_++;
      auto column = storage.block(0, 3 * slot, 3 * m_, 3);
      d_.compliance.Column(d_.system, d_.contact_frames, m_, c, column);
      if (wall_ != nullptr && d_.contacts[c].kind == ContactKind::kWall) {
        const Vec3& pc = d_.contact_point_m[c];
        for (int b = 0; b < m_; ++b) {
          if (d_.contacts[b].kind != ContactKind::kWall) continue;
          column.block<3, 3>(3 * b, 0) += WallBlock(d_, WallKernel(*wall_, d_.contact_point_m[b], pc), b, c);
        }
      }
      column /= scale_;
    }
    return storage.data() + 3 * slot * storage.outerStride();
  }

 private:
  SimData& d_;
  const WallCompliance* wall_ = nullptr;
  int m_ = 0;
  int slots_ = 0;
  double scale_ = 1.0;
};

// Applies the correction dq = C H^T f (one solve with the step's factorised
// matrix; f(a) = `force_of(a)`, N, the force contact a's element receives, in
// world axes) to the active coil's pose and velocities, scaled down, when
// needed, so that no node moves by more than `max_displacement_m`; then
// records the wall contacts' forces (times the same scale) as loads on the
// wall and the wall's indentation where they act. Returns the largest node
// displacement applied (m).
template <typename ForceOf>
double ApplyCorrection(const SimModel& model, SimData* data, ForceOf force_of,
                       double max_displacement_m = std::numeric_limits<double>::infinity()) {
  SimData& d = *data;
  const CoilModel& cm = model.coils[d.active_coil];
  CoilData& coil = d.coils[d.active_coil];
  const double h = d.substep_s;
  d.correction.setZero();
  NodeWeight nodes[4];
  for (size_t a = 0; a < d.contacts.size(); ++a) {
    const Vec3 force = force_of(static_cast<int>(a));
    const int count = NodesOf(d.contacts[a], nodes);
    for (int i = 0; i < count; ++i) {
      if (!coil.held[nodes[i].node]) d.correction.segment<3>(6 * nodes[i].node) += nodes[i].weight * force;
    }
  }
  d.system.Solve(&d.correction);
  auto correction = d.correction.head(6 * cm.node_count);
  double moved = 0.0;
  for (int i = 0; i < cm.node_count; ++i) moved = std::max(moved, correction.segment<3>(6 * i).norm());
  double scale = 1.0;
  if (moved > max_displacement_m) {
    scale = max_displacement_m / moved;
    correction *= scale;
    moved = max_displacement_m;
  }
  ApplyIncrement(d.correction, 1.0, &coil.pose);
  for (int i = 0; i < cm.node_count; ++i) {
    coil.v_m_per_s[i] += correction.segment<3>(6 * i) / h;
    coil.w_rad_per_s[i] += correction.segment<3>(6 * i + 3) / h;
  }
  if (!model.wall) return moved;
  const size_t first = d.wall_load_point_m.size();
  for (size_t a = 0; a < d.contacts.size(); ++a) {
    const Contact& ca = d.contacts[a];
    if (ca.kind != ContactKind::kWall) continue;
    const Vec3 force = scale * force_of(static_cast<int>(a));
    if (force.squaredNorm() == 0.0) continue;
    d.wall_load_point_m.push_back(ContactPoint(coil.pose, ca));
    d.wall_load_force_n.push_back(force);
  }
  // The indentation at each new load, along the contact normal there.
  size_t b = first;
  for (size_t a = 0; a < d.contacts.size() && b < d.wall_load_point_m.size(); ++a) {
    const Contact& ca = d.contacts[a];
    if (ca.kind != ContactKind::kWall || force_of(static_cast<int>(a)).squaredNorm() == 0.0) continue;
    d.wall_indentation_max_m =
        std::max(d.wall_indentation_max_m, WallIndentation(model, d, d.wall_load_point_m[b++], ca.normal));
  }
  d.contact_stats.max_wall_indentation_m = d.wall_indentation_max_m;
  return moved;
}

// The frictionless problem of a projection pass: only the normal direction
// of each contact takes part, so W is m x m; projected Gauss-Seidel on it (0 <= u _|_ r >= 0), from r = 0 (a
// pass adds to what the main solve applied), in the scaled units of the main
// solve, to the same natural-map tolerance.
double NormalResponse(const SimModel& model, SimData* data, double max_displacement_m) {
  SimData& d = *data;
  ContactStepStats& stats = d.contact_stats;
  const int m = static_cast<int>(d.contacts.size());
  const CoilModel& cm = model.coils[d.active_coil];
  CoilData& coil = d.coils[d.active_coil];
  auto w = d.contact_w.topLeftCorner(m, m);
  auto q = d.contact_q.head(m);
  CoilCompliance(data, 1, w);
  if (model.wall) AddWallBlocks(model.wall->compliance(), coil.pose, data, 1, w);
  for (int a = 0; a < m; ++a) q[a] = d.contacts[a].gap_m;
  const double length_scale = cm.spec.primary_diameter_m;
  const double compliance_scale = w.diagonal().mean();
  if (!(compliance_scale > 0.0 && std::isfinite(compliance_scale))) return 0.0;  // nothing can move (held_point, collision.cc)
  const double force_scale = length_scale / compliance_scale;
  auto r = d.contact_r.head(m);
  auto u = d.contact_u.head(m);
  r.setZero();
  u = q / length_scale;  // scaled: W / compliance_scale, q / length_scale
  const double q_norm = u.norm();
  auto residual = [&] {
    double sum = 0.0;
    for (int a = 0; a < m; ++a) {
      const double e = r[a] - std::max(0.0, r[a] - u[a]);
      sum += e * e;
    }
    return std::sqrt(sum) / (1.0 + q_norm);
  };
  const ContactSolverParams& params = model.contact.solver;
  ContactSolverParams pass_focus = params;  // the main solve's focus settings, the passes' number of rounds
  pass_focus.focus_rounds = model.contact.pass_focus_rounds;
  // Each contact's squared change at its last relaxation, and the contacts
  // a sweep changed (the focused rounds' choice, when the passes have them),
  // in the solver's scratch.
  double* last_change = d.solver.last_change.data();
  auto relax = [&](int a) {
    const double waa = w(a, a) / compliance_scale;
    double delta = 0.0;
    if (waa > 0.0) {
      const double next = std::max(0.0, r[a] - u[a] / waa);
      delta = next - r[a];
      if (delta != 0.0) {
        r[a] = next;
        detail::AddDoubleColumnTimes(w.col(a).data(), m, delta / compliance_scale, u.data());
      }
    }
    last_change[a] = delta * delta;
    return delta != 0.0;
  };
  int* moved = d.solver.moved.data();
  int* focus = d.solver.focus.data();
  double res = residual();
  int sweeps = 0;
  while (res > params.tolerance && sweeps < params.max_iterations) {
    int moved_count = 0;
    for (int a = 0; a < m; ++a) {
      if (relax(a)) moved[moved_count++] = a;
    }
    FocusedRounds(pass_focus, last_change, moved, moved_count, focus, relax);
    ++sweeps;
    res = residual();
  }
  stats.iterations = sweeps;
  stats.residual = res;
  stats.solver_status = res <= params.tolerance ? ContactSolverStatus::kConverged : ContactSolverStatus::kMaxIterations;
  r *= force_scale;
  return ApplyCorrection(model, data, [&](int a) -> Vec3 { return r[a] * d.contacts[a].normal; },
                         max_displacement_m);
}

}  // namespace

void ContactResponse(const SimModel& model, SimData* data) {
  SimData& d = *data;
  ContactStepStats& stats = d.contact_stats;
  stats = ContactStepStats{};
  const int m = static_cast<int>(d.contacts.size());
  stats.count = m;
  if (m == 0) {
    d.previous_contacts.clear();
    d.previous_forces_n.clear();
    return;
  }
  const CoilModel& cm = model.coils[d.active_coil];
  CoilData& coil = d.coils[d.active_coil];
  Stopwatch clock;
  CountKinds(d.contacts, &stats);

  // W = H C H^T (+ wall), q, mu.
  auto w = d.contact_w.topLeftCorner(3 * m, 3 * m);
  auto q = d.contact_q.head(3 * m);
  auto mu = d.contact_mu.head(m);
  // The warm start (below): the force of the same contact in the last step.
  int warm = 0;  // contacts with one
  IndexPreviousContacts(data);
  for (int a = 0; a < m; ++a) {
    d.contact_match[a] = PreviousMatch(d, d.contacts[a]);
    warm += d.contact_match[a] >= 0 && d.previous_forces_n[d.contact_match[a]].squaredNorm() > 0.0;
  }
  const ComplianceForm form = model.contact.compliance_form;
  const bool by_parts = form == ComplianceForm::kByParts || (form == ComplianceForm::kAuto && FormByParts(m, warm, cm.node_count));
  for (int a = 0; a < m; ++a) {
    const Contact& ca = d.contacts[a];
    q.segment<3>(3 * a) = Vec3(ca.gap_m, ca.tangent1.dot(ca.slip_m), ca.tangent2.dot(ca.slip_m));
    mu[a] = ca.kind == ContactKind::kWall       ? model.contact.wall_friction
            : ca.kind == ContactKind::kCatheter ? model.contact.catheter_friction
                                                : model.contact.self_friction;
  }
  std::optional<ColumnsOnDemand> columns;
  double compliance_scale = 0.0;
  if (by_parts) {
    CoilEntries(data);
    columns.emplace(model, data, m);
    compliance_scale = columns->scale();
  } else {
    CoilCompliance(data, 3, w);
    const WallCompliance* wall = model.wall ? &model.wall->compliance() : nullptr;
    if (wall != nullptr) AddWallBlocks(*wall, coil.pose, data, 3, w);
    compliance_scale = w.diagonal().mean();
  }

  // Scaled units: lengths by d, forces by d / mean(diag W).
  const double length_scale = cm.spec.primary_diameter_m;
  if (!(compliance_scale > 0.0 && std::isfinite(compliance_scale))) return;  // nothing can move (held_point, collision.cc)
  const double force_scale = length_scale / compliance_scale;
  // The sweeps on W in single precision (ContactParams::single_precision_w),
  // packed 3m x 3m, scaled as it is converted (one pass over W).
  const bool single = !by_parts && model.contact.single_precision_w;
  Eigen::Map<Eigen::MatrixXf> w_single(d.contact_w_single.data(), single ? 3 * m : 0, single ? 3 * m : 0);
  if (single) {
    w_single = (w / compliance_scale).cast<float>();
  } else if (!by_parts) {
    w /= compliance_scale;
  }
  q /= length_scale;
  auto r = d.contact_r.head(3 * m);
  auto u = d.contact_u.head(3 * m);
  // Warm start, projected on this step's frame.
  r.setZero();
  for (int a = 0; a < m; ++a) {
    const Contact& ca = d.contacts[a];
    const int match = d.contact_match[a];
    if (match < 0) continue;
    r.segment<3>(3 * a) = FrameRows(ca) * d.previous_forces_n[match] / force_scale;
    r[3 * a] = std::max(r[3 * a], 0.0);
    r.segment<3>(3 * a) = ProjectOntoCone(r.segment<3>(3 * a), mu[a]);
  }
  const double compliance_s = clock.Lap();
  const ContactSolverStats solve = by_parts ? SolveContacts(*columns, q, mu, model.contact.solver, r, u, &d.solver)
                                   : single ? SolveContacts(w_single, q, mu, model.contact.solver, r, u, &d.solver)
                                            : SolveContacts(w, q, mu, model.contact.solver, r, u, &d.solver);
  stats.w_columns = by_parts ? columns->columns_formed() : m;
  const double solve_s = clock.Lap();
  stats.iterations = solve.iterations;
  stats.residual = solve.residual;
  stats.solver_status = solve.status;
  stats.sticking = solve.sticking;
  stats.sliding = solve.sliding;
  r *= force_scale;
  q *= length_scale;
  {  // the main solve's forces warm-start the next step
    d.previous_contacts.assign(d.contacts.begin(), d.contacts.end());  // within capacity: no allocation
    d.previous_forces_n.resize(m);
    for (int a = 0; a < m; ++a) d.previous_forces_n[a] = FrameRows(d.contacts[a]).transpose() * r.segment<3>(3 * a);
  }

  // Correction dq_c = C H^T f, and the loads on the wall.
  ApplyCorrection(model, data,
                  [&](int a) -> Vec3 { return FrameRows(d.contacts[a]).transpose() * r.segment<3>(3 * a); });
  {
    d.timings.compliance_s += compliance_s;
    d.timings.solve_s += solve_s;
    d.timings.correction_s += clock.Lap();
  }
}

double ProjectionPass(const SimModel& model, SimData* data, double max_displacement_m) {
  SimData& d = *data;
  ContactStepStats& stats = d.contact_stats;
  stats = ContactStepStats{};
  stats.count = static_cast<int>(d.contacts.size());
  if (d.contacts.empty()) return 0.0;
  CountKinds(d.contacts, &stats);
  return NormalResponse(model, data, max_displacement_m);
}

double WallIndentation(const SimModel& model, const SimData& data, const Vec3& point, const Vec3& normal) {
  if (!model.wall) return 0.0;
  const WallCompliance& wall = model.wall->compliance();
  double indentation = 0.0;
  for (size_t b = 0; b < data.wall_load_point_m.size(); ++b) {
    indentation += WallKernel(wall, point, data.wall_load_point_m[b]) * normal.dot(data.wall_load_force_n[b]);
  }
  return std::max(indentation, 0.0);  // the coil only pushes the wall away
}

double WallIndentationBound(const SimModel& model, const SimData& data, const Vec3& p, const Vec3& q) {
  if (!model.wall) return 0.0;
  const WallCompliance& wall = model.wall->compliance();
  const Vec3 axis = q - p;
  const double length2 = axis.squaredNorm();
  auto bound = [&](const std::vector<Vec3>& points, const std::vector<Vec3>& forces) {
    double sum = 0.0;
    for (size_t b = 0; b < points.size(); ++b) {
      const double s = length2 > 0.0 ? std::clamp((points[b] - p).dot(axis) / length2, 0.0, 1.0) : 0.0;
      sum += WallKernel(wall, points[b], p + s * axis) * forces[b].norm();
    }
    return sum;
  };
  return std::max(bound(data.wall_load_point_m, data.wall_load_force_n),
                  bound(data.previous_wall_load_point_m, data.previous_wall_load_force_n));
}

void MeasurePenetration(const SimModel& model, SimData* data) {
  SimData& d = *data;
  ContactStepStats& stats = d.contact_stats;
  const CoilModel& cm = model.coils[d.active_coil];
  const CoilPose& pose = d.coils[d.active_coil].pose;
  const double radius = 0.5 * cm.spec.primary_diameter_m;
  for (size_t a = 0; a < d.contacts.size(); ++a) {
    const Contact& c = d.contacts[a];
    if (c.kind == ContactKind::kWall) {
      const double gap = WallGap(model, data, c.element, 0, 0.0, /*with_indentation=*/true);
      if (-gap > stats.max_wall_penetration_m) {
        stats.max_wall_penetration_m = -gap;
        stats.worst_wall_element = c.element;
      }
    } else if (c.kind == ContactKind::kCatheter) {
      const ShaftProximity near = CatheterShaftGap(model.catheter_shaft, d.catheter.pose, pose.x_m[c.element],
                                                   pose.x_m[c.element + 1], radius, 0.0, CatheterMouthDepth(model, radius));
      if (near.found) stats.max_catheter_penetration_m = std::max(stats.max_catheter_penetration_m, -near.gap_m);
    } else {
      const CoilPose& other = c.kind == ContactKind::kSelf ? pose : d.coils[c.other_coil].pose;
      const SegmentSegmentClosest ss = ClosestSegmentSegment(pose.x_m[c.element], pose.x_m[c.element + 1],
                                                             other.x_m[c.other_element], other.x_m[c.other_element + 1]);
      stats.max_self_penetration_m = std::max(stats.max_self_penetration_m, 2.0 * radius - ss.distance);
    }
  }
  stats.max_wall_penetration_m = std::max(stats.max_wall_penetration_m, 0.0);
  stats.max_self_penetration_m = std::max(stats.max_self_penetration_m, 0.0);
  stats.max_catheter_penetration_m = std::max(stats.max_catheter_penetration_m, 0.0);
}

}  // namespace coilsim::physics
