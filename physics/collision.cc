#include "physics/collision.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

#include "physics/contact_response.h"
#include "physics/geometry.h"
#include "physics/sim.h"

namespace coilsim::physics {

namespace {

void CompleteFrame(Contact* c) {
  const Vec3& n = c->normal;
  const Vec3 seed = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  c->tangent1 = (seed - seed.dot(n) * n).normalized();
  c->tangent2 = n.cross(c->tangent1);
}

Vec3 PointOn(const CoilPose& pose, int element, double xi) {
  return (1.0 - xi) * pose.x_m[element] + xi * pose.x_m[element + 1];
}

// A contact of segment k at xi with normal n (closest points taken on the
// reference pose, `start`): its gap there advanced by the free displacement
// of the point along n (linearised), that displacement its slip.
Contact SegmentContact(ContactKind kind, int k, double xi, const Vec3& normal, double gap_at_start_m,
                       const CoilPose& start, const CoilPose& pose) {
  Contact c;
  c.kind = kind;
  c.element = k;
  c.xi = xi;
  c.normal = normal;
  c.slip_m = PointOn(pose, k, xi) - PointOn(start, k, xi);
  c.gap_m = gap_at_start_m + normal.dot(c.slip_m);
  return c;
}

WallCandidates Candidates(const int* triangles, const double* bounds_m, int count, double slack_m) {
  WallCandidates c;
  c.triangle = triangles;
  c.bound_m = bounds_m;
  c.count = count;
  c.slack_m = slack_m;
  return c;
}

// Coil-coil pairs whose axes are within about 15 degrees of parallel and
// overlap over at least 60 % of the segment get a contact at each end of the
// overlap (a line contact) instead of one at an arbitrary closest point, and
// at their closest point too when the axes are skew and come nearer there.
constexpr double kParallelCosine = 0.966;
constexpr double kLineContactOverlap = 0.6;
constexpr double kLineContactTieM = 1e-9;  // m: a closest point this much nearer than both ends is kept as well
// Two contacts of neighbouring segment pairs at one spot are merged; against
// a detached coil only when their normals are within about 25 degrees (a
// knee of the fixed coil keeps both arms). Within the active coil they are
// always merged: both sides move, and keeping both arms made the sidewall
// deployments jam near their end (measured), where merged they do not.
constexpr double kObstacleMergeNormalCosine = 0.906;
// Segments of one coil less than this many wire diameters apart along it are
// no contact (DetectCollisions): 2 % above one diameter, since on a bend of
// radius rho the chord of an arc d(1 + e) still falls short of d unless
// e > d^2 / (24 rho^2), 0.3 % at rho = 1 mm. (The shipped cases' elements,
// 0.3 mm and longer for a 0.254 mm wire, are never near it.)
constexpr double kSameWireArc = 1.02;
// A contact whose point's weight on the free nodes (linear shape functions,
// both segments of a self-contact) is below this is left out (held_point).
constexpr double kMinFreeWeight = 0.05;

// The main detection gathers a segment's wall candidates this much farther
// than it needs, and takes them again in later steps while the segment has
// moved less (a Verlet list; the gathering was the largest part of the
// detection).
constexpr double kCandidateSkinM = 100e-6;  // m

}  // namespace

double CatheterMouthDepth(const SimModel& model, double radius_m) {
  return std::max(2.0 * radius_m, model.max_push_speed_m_per_s * model.time_step_s);
}

double WallGap(const SimModel& model, SimData* data, int element, int max_triangles, double reach_m,
               bool with_indentation) {
  const CoilModel& cm = model.coils[data->active_coil];
  const CoilPose& pose = data->coils[data->active_coil].pose;
  const double radius = 0.5 * cm.spec.primary_diameter_m;
  const WallModel& wall = *model.wall;
  std::vector<int>& candidates = data->candidate_triangles;
  std::vector<double>& bounds = data->candidate_bounds_m;
  candidates.clear();
  bounds.clear();
  const Vec3& p = pose.x_m[element];
  const Vec3& q = pose.x_m[element + 1];
  const double reach = reach_m > 0.0 ? reach_m : radius + model.contact.alarm_distance_m;
  data->wall_query.CandidateTriangles(wall, p, q, reach,
                                      max_triangles > 0 ? max_triangles : model.contact.max_triangles_per_segment,
                                      &candidates, &bounds);
  const WallProximity near = NearestWall(wall, FreshCandidates(candidates, bounds), p, q, radius, reach);
  if (!near.found) return std::numeric_limits<double>::infinity();
  if (!with_indentation) return near.gap_m;
  return near.gap_m + WallIndentation(model, *data, (1.0 - near.xi) * p + near.xi * q, near.normal);
}

void DetectCollisions(const SimModel& model, const CoilPose& reference, double max_gap_m, SimData* data,
                      CandidateMode mode) {
  SimData& d = *data;
  d.contacts.clear();
  d.contact_overflow = 0;
  if (!model.contact.enabled) return;
  const CoilModel& cm = model.coils[d.active_coil];
  const CoilData& coil = d.coils[d.active_coil];
  const CoilPose& pose = coil.pose;             // free-motion configuration
  const CoilPose& start = reference;            // normals and closest points taken here
  const double radius = 0.5 * cm.spec.primary_diameter_m;
  const double alarm = model.contact.alarm_distance_m;
  const int capacity = model.contact.max_contacts;
  auto push = [&](const Contact& c) {
    if (static_cast<int>(d.contacts.size()) < capacity) {
      d.contacts.push_back(c);
      return;
    }
    // Full: keep the deepest.
    ++d.contact_overflow;
    auto worst = std::max_element(d.contacts.begin(), d.contacts.end(),
                                  [](const Contact& a, const Contact& b) { return a.gap_m < b.gap_m; });
    if (c.gap_m < worst->gap_m) *worst = c;
  };
  auto segment_free = [&](int k) { return !(coil.held[k] && coil.held[k + 1]); };
  // A contact point at a held node (within kMinFreeWeight of the segment)
  // is the catheter's: the coil cannot move there (its compliance is zero or
  // nearly so, which would ask for an unbounded force), so it is left out.
  auto held_point = [&](const Contact& c) {
    double free_weight = (coil.held[c.element] ? 0.0 : 1.0 - c.xi) + (coil.held[c.element + 1] ? 0.0 : c.xi);
    if (c.kind == ContactKind::kSelf) {
      free_weight += (coil.held[c.other_element] ? 0.0 : 1.0 - c.other_xi) +
                     (coil.held[c.other_element + 1] ? 0.0 : c.other_xi);
    }
    return free_weight < kMinFreeWeight;
  };

  // How far each segment's nodes moved from the reference (the free
  // displacement in the main detection, 0 in a pass): the wall test, the
  // broad phase's capsules and the coil-coil rejection all take it.
  for (int k = 0; k < cm.element_count; ++k) {
    d.segment_moved_m[k] = std::max((pose.x_m[k] - start.x_m[k]).norm(), (pose.x_m[k + 1] - start.x_m[k + 1]).norm());
  }

  // Wall contacts: one per segment, at its closest approach. The closest
  // points and the normal are taken at the start of the step, where the coil
  // is inside the lumen (so the side is known even when the free motion
  // crossed the wall), and the free-motion gap is that gap advanced by the
  // free displacement of the contact point along the normal (linearised).
  // The start of the step (the last good pose, inside the lumen), when the
  // step recorded it: a segment cannot be deeper behind the wall than it has
  // travelled since, and a pass after a large correction must reach that far.
  const CoilPose* step_start = d.last_good.pose.x_m.size() == pose.x_m.size() ? &d.last_good.pose : nullptr;
  if (model.wall) {
    const WallModel& wall = *model.wall;
    int last_element = -2;
    double last_xi = 0.0;
    for (int k = 0; k < cm.element_count; ++k) {
      if (!segment_free(k)) continue;
      const Vec3& p0 = start.x_m[k];
      const Vec3& q0 = start.x_m[k + 1];
      const double moved = d.segment_moved_m[k];
      // Clear of the wall by more than it moved since last measured: no contact.
      const double since = std::max((p0 - d.wall_clearance_x_m[2 * k]).norm(), (q0 - d.wall_clearance_x_m[2 * k + 1]).norm());
      if (d.wall_clearance_m[k] - since - moved > max_gap_m) continue;
      const int slots = model.contact.max_triangles_per_segment;
      int* recorded = d.wall_candidates.data() + static_cast<size_t>(k) * slots;
      double* recorded_bounds = d.wall_candidate_bound_m.data() + static_cast<size_t>(k) * slots;
      WallProximity near;
      const double shift = std::max((p0 - d.wall_candidate_x_m[2 * k]).norm(), (q0 - d.wall_candidate_x_m[2 * k + 1]).norm());
      const double kept_reach = d.wall_candidate_reach_m[k] - shift;
      // A segment pressed into the compliant wall has its axis up to the
      // wall's indentation beyond the undeformed wall: the candidates must
      // reach that deep for its deepest point to be measured.
      double sunk = -1.0;  // m, not yet computed
      bool reuse = false;
      if (d.wall_candidate_reach_m[k] > 0.0 && d.wall_candidate_count[k] < slots && kept_reach > radius) {
        // Their bounds were taken where they were gathered: less the shift.
        WallCandidates kept = Candidates(recorded, recorded_bounds, d.wall_candidate_count[k], shift);
        kept.seed = d.wall_nearest_triangle[k];
        near = NearestWall(wall, kept, p0, q0, radius, kept_reach);
        if (near.found && near.gap_m <= -radius && near.untrusted_samples > 0) {
          // The axis reaches the undeformed wall (pressed into the compliant
          // wall, or thrown through it) deeper than what the list still
          // reaches, where its samples are not trusted: it is measured afresh,
          // as deep as it can be (below). A pass that took the shallower
          // samples left such a segment out at 7 um of overlap in the
          // five-coil embolization (DetectCollisions.APassMeasuresASegmentDeepInTheIndentedWall).
          reuse = false;
        } else if (near.found && near.gap_m + radius <= kept_reach) {
          // The nearest triangle (every sample's, where the axis reaches the
          // wall) lies within what the list still holds whole: it is the
          // nearest of the whole wall, the one a fresh list finds, however
          // far the segment moved in its free motion.
          reuse = true;
        } else if (mode == CandidateMode::kReuse) {
          reuse = kept_reach >= radius + std::max(max_gap_m, 0.0);
        } else {
          // Nothing within the list's reach: the main detection needs every
          // triangle that a contact within the alarm distance after the free
          // motion could be with.
          sunk = WallIndentationBound(model, d, p0, q0);
          reuse = kept_reach >= radius + alarm + moved + sunk;
        }
      }
      if (reuse) {
        d.wall_clearance_m[k] = near.found ? std::min(near.gap_m, kept_reach - radius) : kept_reach - radius;
      } else {
        if (sunk < 0.0) sunk = WallIndentationBound(model, d, p0, q0);
        // In a pass (the reference is the current pose, nothing moved since),
        // as far as the segment travelled since the step began, from a pose
        // inside the lumen: it cannot be deeper behind the wall than that (a
        // large correction threw a segment 0.76 mm through the wall in the
        // five-coil embolization). Such a query is not capped (a capped list
        // misses triangles).
        double travel = moved;
        if (step_start != nullptr) {
          travel = std::max({travel, (pose.x_m[k] - step_start->x_m[k]).norm(),
                             (pose.x_m[k + 1] - step_start->x_m[k + 1]).norm()});
        }
        const bool deep = travel > moved;
        // The list reaches kCandidateSkinM farther, so that the next passes
        // and steps can take it while the segment moved less than that; it is
        // kept when it is whole (not capped), in a pass too.
        const double reach = radius + alarm + travel + sunk + kCandidateSkinM;
        d.candidate_triangles.clear();
        d.candidate_bounds_m.clear();
        d.wall_query.CandidateTriangles(wall, p0, q0, reach, deep ? std::numeric_limits<int>::max() : slots,
                                        &d.candidate_triangles, &d.candidate_bounds_m);
        near = NearestWall(wall, FreshCandidates(d.candidate_triangles, d.candidate_bounds_m), p0, q0, radius, reach);
        const bool whole = static_cast<int>(d.candidate_triangles.size()) < slots;
        // A capped candidate list may miss nearer triangles: no bound then.
        d.wall_clearance_m[k] = !deep && !whole ? -std::numeric_limits<double>::infinity()
                                                : (near.found ? std::min(near.gap_m, reach - radius) : reach - radius);
        if (whole) {
          d.wall_candidate_count[k] = static_cast<int>(d.candidate_triangles.size());
          std::copy(d.candidate_triangles.begin(), d.candidate_triangles.end(), recorded);
          std::copy(d.candidate_bounds_m.begin(), d.candidate_bounds_m.end(), recorded_bounds);
          d.wall_candidate_reach_m[k] = reach;
          d.wall_candidate_x_m[2 * k] = p0;
          d.wall_candidate_x_m[2 * k + 1] = q0;
        }
      }
      d.wall_clearance_x_m[2 * k] = p0;
      d.wall_clearance_x_m[2 * k + 1] = q0;
      d.wall_nearest_triangle[k] = near.triangle;
      if (!near.found) continue;
      Contact best = SegmentContact(ContactKind::kWall, k, near.xi, near.normal, near.gap_m, start, pose);
      best.triangle = near.triangle;
      if (best.gap_m > max_gap_m) continue;  // the indentation below only widens the gap
      // The wall where earlier passes of this step pushed it.
      best.gap_m += WallIndentation(model, d, PointOn(start, k, best.xi), best.normal);
      if (best.gap_m > max_gap_m) continue;
      CompleteFrame(&best);
      if (held_point(best)) continue;
      // Two adjacent segments touching the wall near their shared node would
      // give two nearly identical constraints (W close to singular, slow
      // Gauss-Seidel): keep the deeper one.
      if (last_element == k - 1 && last_xi > 0.75 && best.xi < 0.25 && !d.contacts.empty() &&
          d.contacts.back().kind == ContactKind::kWall && d.contacts.back().element == k - 1) {
        if (best.gap_m < d.contacts.back().gap_m) d.contacts.back() = best;
        last_element = k;
        last_xi = best.xi;
        continue;
      }
      push(best);
      last_element = k;
      last_xi = best.xi;
    }
  }

  // Coil-coil contacts: the active coil's free segments against each other
  // (not adjacent) and against detached coils, found on the start-of-step
  // configuration with capsules grown by the segment's free displacement.
  // Two capsules grown by half the largest gap kept overlap wherever the
  // pair's gap is within it: the main detection's alarm distance, a pass's
  // tolerance (its boxes about 25 um smaller a side; the pairs left out are
  // those the gap test below would reject). The detached coils' boxes are
  // grown by half the alarm distance (sim.cc), so against them the active
  // coil's make up the rest where a gap kept exceeds the alarm distance.
  const int n_active = cm.element_count;
  const double grow_m = radius + std::max({0.5 * max_gap_m, max_gap_m - 0.5 * alarm, 0.0});
  // A pass takes the main detection's pairs again when each segment's box
  // lies within its box there (its nodes within D of where they were, grown
  // by no more than that box's growth less D; a hidden segment hidden
  // still): every pair whose boxes overlap now overlapped then. The detached
  // coils' boxes do not move.
  bool pairs_kept = mode == CandidateMode::kReuse && d.main_pairs_valid;
  for (int k = 0; pairs_kept && k < n_active; ++k) {
    const bool shown = segment_free(k);
    if (!shown || d.main_pair_grow_m[k] < 0.0) {
      pairs_kept = !shown && d.main_pair_grow_m[k] < 0.0;
      continue;
    }
    const double shift = std::max((start.x_m[k] - d.main_pair_x_m[2 * k]).norm(),
                                  (start.x_m[k + 1] - d.main_pair_x_m[2 * k + 1]).norm());
    pairs_kept = shift + grow_m + d.segment_moved_m[k] <= d.main_pair_grow_m[k];  // false for a NaN
  }
  if (pairs_kept) {
    d.pairs.assign(d.main_pairs.begin(), d.main_pairs.end());  // within capacity: no allocation
  } else {
    for (int k = 0; k < n_active; ++k) {
      d.broadphase.Set(k, start.x_m[k], start.x_m[k + 1], grow_m + d.segment_moved_m[k], segment_free(k));
    }
    d.pairs.clear();
    d.broadphase.OverlappingPairs(&d.pairs);
  }
  if (mode == CandidateMode::kRecord) {
    d.main_pairs.assign(d.pairs.begin(), d.pairs.end());
    for (int k = 0; k < n_active; ++k) {
      const bool shown = segment_free(k) && start.x_m[k].allFinite() && start.x_m[k + 1].allFinite();
      d.main_pair_x_m[2 * k] = start.x_m[k];
      d.main_pair_x_m[2 * k + 1] = start.x_m[k + 1];
      d.main_pair_grow_m[k] = shown ? grow_m + d.segment_moved_m[k] : -1.0;
    }
    d.main_pairs_valid = true;
  }
  for (const auto& [i, j] : d.pairs) {
    // i < j: i is the active coil's, j not its neighbour (SegmentBroadphase
    // forms no pair of two detached segments or of neighbours).
    Contact c;
    const int k = i, other = j;
    Vec3 op, oq, op0, oq0;
    int other_coil = -1, other_element = other;
    if (other < n_active) {
      op = pose.x_m[other];
      oq = pose.x_m[other + 1];
      op0 = start.x_m[other];
      oq0 = start.x_m[other + 1];
      c.kind = ContactKind::kSelf;
    } else {
      const auto& ref = d.obstacle_segments[other - n_active];
      other_coil = ref.first;
      other_element = ref.second;
      const CoilPose& obstacle = d.coils[other_coil].pose;
      op = op0 = obstacle.x_m[other_element];
      oq = oq0 = obstacle.x_m[other_element + 1];
      c.kind = ContactKind::kObstacle;
    }
    // Two segments of the active coil less than a wire diameter apart along
    // it touch by construction where elements are shorter than the wire is
    // thick (a straight wire's next-but-one is an element length away), and
    // a wire cannot bend back onto itself within a diameter: no contact.
    // (Elements of d or longer never meet this.)
    if (other < n_active && cm.arc_position_m[other] - cm.arc_position_m[k + 1] < kSameWireArc * 2.0 * radius) continue;
    const Vec3& p0 = start.x_m[k];
    const Vec3& q0 = start.x_m[k + 1];
    // The boxes overlap; the bounding spheres rule out most such pairs (the
    // chain's next-but-one segments, turns crossing at an angle) before the
    // exact test: no point of the pair came nearer than the spheres' gap less
    // how far each segment's ends moved (the gap below only widens by more).
    {
      const double moved = d.segment_moved_m[k] + (other < n_active ? d.segment_moved_m[other] : 0.0);
      const double reach = 0.5 * ((q0 - p0).norm() + (oq0 - op0).norm()) + 2.0 * radius + moved + max_gap_m;
      if ((0.5 * (p0 + q0 - op0 - oq0)).squaredNorm() > reach * reach) continue;
    }
    const SegmentSegmentClosest ss = ClosestSegmentSegment(p0, q0, op0, oq0);
    // Where the two axes are nearly parallel (neighbouring turns of a coil
    // lying side by side), the closest points are not unique: one contact at
    // one of them lets the segment turn about it into the other. The pair
    // then gets a contact at each end of their overlap, if it is long.
    struct Spot {
      double s, t;
    };
    Spot spots[3] = {{ss.s, ss.t}, {0.0, 0.0}, {0.0, 0.0}};
    int spot_count = 1;
    const Vec3 e1 = q0 - p0, e2 = oq0 - op0;
    const double l1 = e1.squaredNorm(), l2 = e2.squaredNorm();
    if (l1 > 0.0 && l2 > 0.0 && std::abs(e1.dot(e2)) > kParallelCosine * std::sqrt(l1 * l2)) {
      const double sa = std::clamp((op0 - p0).dot(e1) / l1, 0.0, 1.0);
      const double sb = std::clamp((oq0 - p0).dot(e1) / l1, 0.0, 1.0);
      const double lo = std::min(sa, sb), hi = std::max(sa, sb);
      if (hi - lo >= kLineContactOverlap) {
        auto t_of = [&](double s_param) { return std::clamp((p0 + s_param * e1 - op0).dot(e2) / l2, 0.0, 1.0); };
        auto distance_at = [&](const Spot& x) {
          return (p0 + x.s * e1 - ((1.0 - x.t) * op0 + x.t * oq0)).norm();
        };
        const Spot ends[2] = {{lo, t_of(lo)}, {hi, t_of(hi)}};
        // Skew axes come closest between the ends: that point stays a contact too.
        spot_count = 0;
        if (ss.distance < std::min(distance_at(ends[0]), distance_at(ends[1])) - kLineContactTieM) {
          spots[spot_count++] = {ss.s, ss.t};
        }
        spots[spot_count++] = ends[0];
        spots[spot_count++] = ends[1];
      }
    }
    const size_t pair_first = d.contacts.size();
    for (int spot = 0; spot < spot_count; ++spot) {
      const double s_param = spots[spot].s, t_param = spots[spot].t;
      const Vec3 here = PointOn(start, k, s_param);
      const Vec3 there = (1.0 - t_param) * op0 + t_param * oq0;
      const double distance = (here - there).norm();
      Contact c_spot = c;
      if (distance > 1e-12) {
        c_spot.normal = (here - there) / distance;
      } else {
        const Vec3 cross = e1.cross(e2);
        c_spot.normal = cross.norm() > 0.0 ? cross.normalized() : Vec3::UnitZ();
      }
      const Vec3 other_now = (1.0 - t_param) * op + t_param * oq;
      const Vec3 relative = (PointOn(pose, k, s_param) - here) - (other_now - there);
      const double gap = distance - 2.0 * radius + c_spot.normal.dot(relative);  // one primary diameter per sequence
      if (gap > max_gap_m) continue;
      c_spot.element = k;
      c_spot.xi = s_param;
      c_spot.other_element = other_element;
      c_spot.other_xi = t_param;
      c_spot.other_coil = other_coil;
      c_spot.gap_m = gap;
      c_spot.slip_m = relative;
      CompleteFrame(&c_spot);
      if (held_point(c_spot)) continue;
      // Neighbouring segment pairs touching at one spot (near shared nodes)
      // are one contact: keep the deeper (the two spots of this pair stay).
      // Where a detached coil bends at that node (a knee), the two normals
      // differ and both constraints stay: one alone let every correction
      // push the segment into the other arm.
      bool merged = false;
      const double near = 0.5 * cm.rest_length_m[k];
      for (size_t e_index = 0; e_index < pair_first && e_index < d.contacts.size(); ++e_index) {
        Contact& e = d.contacts[e_index];
        if (e.kind != c_spot.kind || e.other_coil != c_spot.other_coil || std::abs(e.element - c_spot.element) > 1 ||
            std::abs(e.other_element - c_spot.other_element) > 1) {
          continue;
        }
        const bool same_normal =
            c_spot.kind != ContactKind::kObstacle || e.normal.dot(c_spot.normal) > kObstacleMergeNormalCosine;
        if ((PointOn(start, e.element, e.xi) - here).norm() < near && same_normal) {
          if (c_spot.gap_m < e.gap_m) e = c_spot;
          merged = true;
          break;
        }
      }
      if (!merged) push(c_spot);
    }
  }

  // The catheter's shaft (SimModel::catheter_shaft), where the tip pose puts
  // it at the end of the step: one contact per segment at its closest
  // approach to the shaft, normal and point taken on the reference pose as
  // for the wall. A segment with a held node comes out of the lumen: it is
  // not against the shaft's outside.
  if (model.catheter_shaft.obstacle) {
    for (int k = 0; k < cm.element_count; ++k) {
      if (coil.held[k] || coil.held[k + 1]) continue;
      const ShaftProximity near =
          CatheterShaftGap(model.catheter_shaft, d.catheter.pose, start.x_m[k], start.x_m[k + 1], radius,
                           max_gap_m + d.segment_moved_m[k], CatheterMouthDepth(model, radius));
      if (!near.found) continue;
      Contact c = SegmentContact(ContactKind::kCatheter, k, near.s, near.normal, near.gap_m, start, pose);
      c.other_xi = near.t;
      if (c.gap_m > max_gap_m) continue;
      CompleteFrame(&c);
      if (!held_point(c)) push(c);
    }
  }
}

namespace {
constexpr int kSurveyTriangles = 1 << 16;  // every triangle near the segment
constexpr double kSurveyReach = 1e-3;      // m, beyond the surface: deep overlaps are measured too
}  // namespace

PenetrationSurvey SurveyPenetration(const SimModel& model, SimData* data) {
  PenetrationSurvey out;
  SimData& d = *data;
  if (!model.contact.enabled) return out;
  const CoilModel& cm = model.coils[d.active_coil];
  const CoilData& coil = d.coils[d.active_coil];
  const CoilPose& pose = coil.pose;
  const double radius = 0.5 * cm.spec.primary_diameter_m;
  const int n = cm.element_count;
  auto free_segment = [&](int k) { return !(coil.held[k] && coil.held[k + 1]); };
  if (model.wall) {
    // Every triangle near the segment, not the step's capped candidate list;
    // where the axis reaches the undeformed wall (gap <= -d/2), every
    // triangle within 1 mm, so that a deep point is measured too. (The
    // choice is made on the undeformed wall: the indentation can bring a
    // segment whose axis lies behind it back to a gap above -d/2.)
    const double near_reach = radius + model.contact.alarm_distance_m;
    std::vector<double> near_gap(n, std::numeric_limits<double>::infinity());  // the survey may allocate
    std::vector<char> deep(n, 0);
    for (int k = 0; k < n; ++k) {
      if (!free_segment(k)) continue;
      near_gap[k] = WallGap(model, data, k, kSurveyTriangles, near_reach);
      deep[k] = near_gap[k] <= -radius;
    }
    // A segment near no triangle lies wholly on one side of the wall, the
    // side of its nodes, and so does a run of such segments along the coil.
    // The run can lie behind the wall only if a segment bounding it reaches
    // behind it (its axis crosses the wall there, and a sample of it lies
    // behind within the reach): the run is then measured deep too. Without
    // this, a segment thrown wholly behind the wall by more than the reach
    // (and a triangle's size) went unreported. Held segments (in the
    // catheter, in the lumen) bound a run as inside.
    for (int k = 0; k < n;) {
      if (!free_segment(k) || std::isfinite(near_gap[k])) {
        ++k;
        continue;
      }
      int end = k;
      while (end < n && free_segment(end) && !std::isfinite(near_gap[end])) ++end;
      const bool behind = (k > 0 && deep[k - 1]) || (end < n && deep[end]);
      for (int j = k; j < end; ++j) deep[j] = behind;
      k = end;
    }
    for (int k = 0; k < n; ++k) {
      if (!free_segment(k)) continue;
      const double reach = deep[k] ? radius + kSurveyReach : near_reach;
      const double gap = WallGap(model, data, k, kSurveyTriangles, reach, /*with_indentation=*/true);
      if (-gap > out.max_wall_penetration_m) {
        out.max_wall_penetration_m = -gap;
        out.worst_wall_element = k;
      }
    }
  }
  auto overlap = [&](const Vec3& p1, const Vec3& q1, const Vec3& p2, const Vec3& q2) {
    // Cheap rejection by the bounding spheres of the two segments.
    const Vec3 c1 = 0.5 * (p1 + q1), c2 = 0.5 * (p2 + q2);
    const double reach = 0.5 * (q1 - p1).norm() + 0.5 * (q2 - p2).norm() + 2.0 * radius;
    if ((c1 - c2).squaredNorm() > reach * reach) return;
    const double pen = 2.0 * radius - ClosestSegmentSegment(p1, q1, p2, q2).distance;
    out.max_self_penetration_m = std::max(out.max_self_penetration_m, pen);
  };
  for (int i = 0; i < n; ++i) {
    if (!free_segment(i)) continue;
    for (int j = i + 2; j < n; ++j) {
      if (cm.arc_position_m[j] - cm.arc_position_m[i + 1] < kSameWireArc * 2.0 * radius) continue;  // as the detection
      if (free_segment(j)) overlap(pose.x_m[i], pose.x_m[i + 1], pose.x_m[j], pose.x_m[j + 1]);
    }
    for (const auto& [other_coil, e] : d.obstacle_segments) {
      const CoilPose& o = d.coils[other_coil].pose;
      overlap(pose.x_m[i], pose.x_m[i + 1], o.x_m[e], o.x_m[e + 1]);
    }
  }
  if (model.catheter_shaft.obstacle) {
    for (int k = 0; k < n; ++k) {
      if (coil.held[k] || coil.held[k + 1]) continue;  // as the detection: out of the lumen
      const ShaftProximity near = CatheterShaftGap(model.catheter_shaft, d.catheter.pose, pose.x_m[k],
                                                   pose.x_m[k + 1], radius, 0.0, CatheterMouthDepth(model, radius));
      if (near.found) out.max_catheter_penetration_m = std::max(out.max_catheter_penetration_m, -near.gap_m);
    }
  }
  return out;
}

}  // namespace coilsim::physics
