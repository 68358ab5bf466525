// The detection's candidate lists and broad-phase pairs taken again
// (physics/collision.h) against detections that gather everything afresh,
// along a deployment and after random moves; projection passes that must
// measure segments thrown far behind the wall or pressed deep into the
// compliant wall, checked against the sphere's geometry and the independent
// penetration survey.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "physics/collision.h"
#include "physics/contact_response.h"
#include "physics/sim.h"
#include "physics/step.h"
#include "tests/physics/walls.h"

namespace coilsim::physics {
namespace {

using test_walls::BumpySphere;
using test_walls::CoilInWall;

// Two detections' contacts, one by one (a contact at a node may be that of
// either segment meeting there).
void ExpectSameContacts(const SimData& kept, const SimData& fresh, int step, int* compared) {
  ASSERT_EQ(kept.contacts.size(), fresh.contacts.size()) << "step " << step;
  for (size_t i = 0; i < kept.contacts.size(); ++i) {
    const Contact& a = kept.contacts[i];
    const Contact& b = fresh.contacts[i];
    ASSERT_EQ(a.kind, b.kind) << "step " << step;
    EXPECT_NEAR(a.gap_m, b.gap_m, 1e-12) << "step " << step << " element " << a.element;
    // A contact at a node is that of either segment meeting there (the
    // detection keeps the deeper, and the two are equally deep to
    // round-off): the same point either way.
    if (a.element != b.element) {
      ASSERT_EQ(std::abs(a.element - b.element), 1) << "step " << step;
      const int node = std::max(a.element, b.element);
      EXPECT_NEAR(a.element < node ? a.xi : 1.0 - a.xi, 1.0, 1e-9) << "step " << step << " node " << node;
      EXPECT_NEAR(b.element < node ? b.xi : 1.0 - b.xi, 1.0, 1e-9) << "step " << step << " node " << node;
    } else {
      EXPECT_NEAR(a.xi, b.xi, 1e-9) << "step " << step << " element " << a.element;
    }
    EXPECT_LT((a.normal - b.normal).norm(), 1e-9) << "step " << step << " element " << a.element;
    if (a.kind == ContactKind::kWall) ++*compared;
  }
}

// Segments' wall candidates are taken again in later steps and passes while
// they still cover what is needed (a Verlet list): along a deployment into a
// bumpy sphere, the contacts of the main detection and of a projection pass
// are those of a detection that gathers every list afresh, step after step.
// Lists were in fact taken again, many of them because their nearest
// triangle lay within what they still reach although they no longer reach
// as far as a contact after the free motion could be (the rule before: such
// a segment's list was gathered anew).
TEST(DetectCollisions, ListsTakenAgainGiveTheContactsOfFreshQueries) {
  const int elements = 60;
  const SimModel model = CoilInWall(RestShapeKind::kThreeD, 30e-3, elements, 5e-3, BumpySphere(3e-3, 4, 0.01, 4));
  ASSERT_TRUE(model.wall);
  std::string error;
  CatheterPose tip;
  tip.tip_position_m = Vec3(0.0, 0.0, -1.5e-3);
  SimData run, kept, fresh;
  ASSERT_TRUE(MakeSimData(model, tip, &run, &error)) << error;
  ASSERT_TRUE(MakeSimData(model, tip, &kept, &error)) << error;
  ASSERT_TRUE(MakeSimData(model, tip, &fresh, &error)) << error;
  StepInput input;
  input.tip_pose = tip;
  input.push_speed_m_per_s = 30e-3;
  int compared = 0, compared_in_passes = 0, stale_lists = 0, taken_by_nearest = 0, taken_in_passes = 0;
  int self_in_passes = 0, pairs_kept = 0, pairs_formed = 0;
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  for (int step = 0; step < 900; ++step) {
    Step(model, input, &run);
    ASSERT_NE(run.stats.status, StepStatus::kNonFinite);
    // The step's start and end as the start and free motion of a detection.
    for (SimData* d : {&kept, &fresh}) {
      d->coils[0] = run.coils[0];
      d->last_good = run.last_good;
      d->wall_load_point_m = run.wall_load_point_m;
      d->wall_load_force_n = run.wall_load_force_n;
      d->previous_wall_load_point_m = run.previous_wall_load_point_m;
      d->previous_wall_load_force_n = run.previous_wall_load_force_n;
    }
    std::fill(fresh.wall_candidate_reach_m.begin(), fresh.wall_candidate_reach_m.end(), 0.0);
    std::fill(fresh.wall_clearance_m.begin(), fresh.wall_clearance_m.end(), -std::numeric_limits<double>::infinity());
    const CoilPose& start = run.last_good.pose;
    const CoilPose& end = run.coils[0].pose;
    const double radius = 0.5 * model.coils[0].spec.primary_diameter_m;
    std::vector<double> kept_reach(elements, 0.0);
    std::vector<bool> short_list(elements, false);
    for (int k = 0; k < elements; ++k) {
      if (kept.wall_candidate_reach_m[k] <= 0.0) continue;
      if (kept.wall_candidate_x_m[2 * k] != start.x_m[k] || kept.wall_candidate_x_m[2 * k + 1] != start.x_m[k + 1]) {
        ++stale_lists;
      }
      kept_reach[k] = kept.wall_candidate_reach_m[k] - std::max((start.x_m[k] - kept.wall_candidate_x_m[2 * k]).norm(),
                                                                (start.x_m[k + 1] - kept.wall_candidate_x_m[2 * k + 1]).norm());
      const double moved = std::max((end.x_m[k] - start.x_m[k]).norm(), (end.x_m[k + 1] - start.x_m[k + 1]).norm());
      short_list[k] = kept_reach[k] < radius + model.contact.alarm_distance_m + moved +
                                          WallIndentationBound(model, kept, start.x_m[k], start.x_m[k + 1]);
    }
    std::vector<Vec3> gathered_at = kept.wall_candidate_x_m;
    DetectCollisions(model, start, model.contact.alarm_distance_m, &kept);
    DetectCollisions(model, start, model.contact.alarm_distance_m, &fresh);
    for (int k = 0; k < elements; ++k) {
      const bool taken_again = kept.wall_candidate_reach_m[k] > 0.0 && kept.wall_candidate_x_m[2 * k] == gathered_at[2 * k] &&
                               kept.wall_candidate_x_m[2 * k + 1] == gathered_at[2 * k + 1] &&
                               gathered_at[2 * k] != start.x_m[k];
      if (taken_again && short_list[k]) ++taken_by_nearest;
    }
    ASSERT_NO_FATAL_FAILURE(ExpectSameContacts(kept, fresh, step, &compared));
    // A projection pass on the step's end pose, from the lists as the main
    // detection left them (and as each pass leaves them for the next).
    std::fill(fresh.wall_candidate_reach_m.begin(), fresh.wall_candidate_reach_m.end(), 0.0);
    std::fill(fresh.wall_clearance_m.begin(), fresh.wall_clearance_m.end(), -std::numeric_limits<double>::infinity());
    fresh.main_pairs_valid = false;  // its passes run the broad phase
    for (int pass = 0; pass < 2; ++pass) {
      gathered_at = kept.wall_candidate_x_m;
      // The second pass on the end pose moved by up to 80 um a node: some
      // segments' boxes then leave the main detection's.
      CoilPose at = end;
      if (pass == 1) {
        for (Vec3& x : at.x_m) x += 80e-6 * 0.577 * Vec3(unit(rng), unit(rng), unit(rng));
      }
      kept.coils[0].pose = at;
      fresh.coils[0].pose = at;
      DetectCollisions(model, at, model.contact.projection_tolerance_m, &kept, CandidateMode::kReuse);
      DetectCollisions(model, at, model.contact.projection_tolerance_m, &fresh, CandidateMode::kReuse);
      ASSERT_NO_FATAL_FAILURE(ExpectSameContacts(kept, fresh, step, &compared_in_passes));
      for (const Contact& c : kept.contacts) self_in_passes += c.kind == ContactKind::kSelf;
      if (kept.pairs == kept.main_pairs) {
        pairs_kept += kept.pairs.size() > fresh.pairs.size();  // the main detection's, more than the pass needs
      } else {
        ++pairs_formed;
      }
      for (int k = 0; k < elements; ++k) {
        if (kept.wall_candidate_reach_m[k] > 0.0 && kept.wall_candidate_x_m[2 * k] == gathered_at[2 * k] &&
            gathered_at[2 * k] != end.x_m[k]) {
          ++taken_in_passes;
        }
      }
      std::fill(fresh.wall_candidate_reach_m.begin(), fresh.wall_candidate_reach_m.end(), 0.0);
      std::fill(fresh.wall_clearance_m.begin(), fresh.wall_clearance_m.end(), -std::numeric_limits<double>::infinity());
    }
  }
  EXPECT_GT(compared, 1000);
  EXPECT_GT(compared_in_passes, 1000);
  EXPECT_GT(stale_lists, 5000);
  EXPECT_GT(taken_by_nearest, 500);
  EXPECT_GT(taken_in_passes, 5000);
  EXPECT_GT(self_in_passes, 200);
  EXPECT_GT(pairs_kept, 200);
  EXPECT_GT(pairs_formed, 100);
}

// A straight coil of 10 beams (5 mm) in the smooth 6 mm sphere (its wall
// 3 mm from the centre), every node free (no catheter holds it).
void FreeStraightCoilInSphere(SimModel* model, SimData* data) {
  *model = CoilInWall(RestShapeKind::kStraight, 5e-3, 10, 6e-3, BumpySphere(3e-3, 4, 0.0, 1));
  ASSERT_TRUE(model->wall);
  std::string error;
  ASSERT_TRUE(MakeSimData(*model, CatheterPose{}, data, &error)) << error;
  for (auto& h : data->coils[0].held) h = 0;
}

// Lists taken again after moves of every size: a coil laid along an arc
// parallel to the sphere's wall, 0 to 0.25 mm from it (its nodes on a circle
// about the centre, in a random plane), its lists gathered there,
// then moved by up to 0.15 mm (the next step's start) and by up to 0.4 mm more
// (its free motion): the main detection from the kept lists finds the
// contacts of one that gathers every list afresh, and so does a pass on the
// moved pose. Many lists are taken again by their nearest triangle, where
// they no longer reach as far as a contact after the free motion could be.
TEST(DetectCollisions, ListsTakenAgainAfterRandomMovesGiveTheContactsOfFreshQueries) {
  // A fine mesh (edges of about 55 um), so that a triangle near the moved
  // segment can lie beyond what its list holds; lists long enough to hold
  // every triangle within a fresh query's reach (a capped list is no
  // reference).
  SimModel model = CoilInWall(RestShapeKind::kStraight, 5e-3, 10, 6e-3, BumpySphere(3e-3, 6, 0.0, 1));
  ASSERT_TRUE(model.wall);
  model.contact.max_triangles_per_segment = 8192;
  SimData kept, fresh;
  std::string error;
  ASSERT_TRUE(MakeSimData(model, CatheterPose{}, &kept, &error)) << error;
  ASSERT_TRUE(MakeSimData(model, CatheterPose{}, &fresh, &error)) << error;
  for (SimData* d : {&kept, &fresh}) {
    for (auto& h : d->coils[0].held) h = 0;
  }
  const int elements = model.coils[0].element_count;
  const double radius = 0.5 * model.coils[0].spec.primary_diameter_m;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> unit(-1.0, 1.0);
  auto random_vector = [&](double length) {
    Vec3 v;
    do {
      v = Vec3(unit(rng), unit(rng), unit(rng));
    } while (v.squaredNorm() > 1.0);
    return Vec3(length * v);
  };
  auto forget_lists = [&](SimData* d) {
    std::fill(d->wall_candidate_reach_m.begin(), d->wall_candidate_reach_m.end(), 0.0);
    std::fill(d->wall_clearance_m.begin(), d->wall_clearance_m.end(), -std::numeric_limits<double>::infinity());
  };
  int compared = 0, compared_in_passes = 0, taken_by_nearest = 0;
  for (int trial = 0; trial < 500; ++trial) {
    const Mat3 turn = Quat::UnitRandom().toRotationMatrix();  // Eigen's, from std::rand
    const double rho = 3e-3 - radius - 0.25e-3 * (0.5 * unit(rng) + 0.5);  // m, the nodes from the centre
    CoilPose gathered = kept.coils[0].pose;
    for (int i = 0; i <= elements; ++i) {
      const double angle = 0.5e-3 * i / rho;  // rad
      gathered.x_m[i] = turn * Vec3(rho * std::cos(angle), rho * std::sin(angle), 0.0);
    }
    forget_lists(&kept);
    kept.coils[0].pose = gathered;
    kept.last_good.pose = gathered;
    DetectCollisions(model, gathered, model.contact.alarm_distance_m, &kept);  // records the lists
    CoilPose start = gathered, free = gathered;
    const Vec3 step = random_vector(0.15e-3), motion = random_vector(0.4e-3);
    for (int i = 0; i <= elements; ++i) {
      start.x_m[i] += step + random_vector(20e-6);
      free.x_m[i] = start.x_m[i] + motion + random_vector(20e-6);
    }
    std::vector<double> kept_reach(elements);
    for (int k = 0; k < elements; ++k) {
      kept_reach[k] = kept.wall_candidate_reach_m[k] - std::max((start.x_m[k] - gathered.x_m[k]).norm(),
                                                                (start.x_m[k + 1] - gathered.x_m[k + 1]).norm());
    }
    for (SimData* d : {&kept, &fresh}) {
      d->coils[0].pose = free;
      d->last_good.pose = start;
    }
    forget_lists(&fresh);
    DetectCollisions(model, start, model.contact.alarm_distance_m, &kept);
    DetectCollisions(model, start, model.contact.alarm_distance_m, &fresh);
    ASSERT_NO_FATAL_FAILURE(ExpectSameContacts(kept, fresh, trial, &compared));
    for (int k = 0; k < elements; ++k) {
      const double moved = std::max((free.x_m[k] - start.x_m[k]).norm(), (free.x_m[k + 1] - start.x_m[k + 1]).norm());
      if (kept.wall_candidate_reach_m[k] > 0.0 && kept.wall_candidate_x_m[2 * k] == gathered.x_m[k] &&
          kept_reach[k] < radius + model.contact.alarm_distance_m + moved) {
        ++taken_by_nearest;
      }
    }
    // A pass on the moved pose, from the lists the main detection left.
    forget_lists(&fresh);
    DetectCollisions(model, free, model.contact.projection_tolerance_m, &kept, CandidateMode::kReuse);
    DetectCollisions(model, free, model.contact.projection_tolerance_m, &fresh, CandidateMode::kReuse);
    ASSERT_NO_FATAL_FAILURE(ExpectSameContacts(kept, fresh, trial, &compared_in_passes));
  }
  EXPECT_GT(compared, 1000);
  EXPECT_GT(compared_in_passes, 1000);
  EXPECT_GT(taken_by_nearest, 500);
}

// A projection pass after a large correction: segment 0 has been thrown
// 0.2 to 0.7 mm behind the wall since the start of the step (the five-coil
// embolization's fifth coil did this). The pass's detection, whose own
// reach is the alarm distance, must still measure its depth: a segment
// cannot be deeper than it travelled since the step began, and the pass's
// query reaches that far (before, it found no triangle, or one without the
// depth of the axis, and the coil stayed outside).
TEST(DetectCollisions, APassFindsASegmentThrownFarBehindTheWall) {
  SimModel model;
  SimData data;
  ASSERT_NO_FATAL_FAILURE(FreeStraightCoilInSphere(&model, &data));
  CoilData& c = data.coils[0];
  // The start of the step: a chord well inside the sphere, segment 0 at
  // 2.7 mm from the centre, 0.3 mm from the wall.
  for (int i = 0; i <= 10; ++i) c.pose.x_m[i] = Vec3(2.7e-3 - 0.5e-3 * i, 0.0, 0.0);
  data.last_good = c;
  const double tolerance = model.contact.projection_tolerance_m;
  DetectCollisions(model, c.pose, model.contact.alarm_distance_m, &data);
  EXPECT_TRUE(data.contacts.empty());
  // The corrected pose: segment 0 moved out by 1 mm, its axis 0.7 mm behind the wall.
  c.pose.x_m[0] += Vec3(1e-3, 0.0, 0.0);
  c.pose.x_m[1] += Vec3(1e-3, 0.0, 0.0);
  DetectCollisions(model, c.pose, tolerance, &data, CandidateMode::kReuse);
  double deepest = 0.0;
  for (const Contact& k : data.contacts) {
    if (k.kind == ContactKind::kWall) deepest = std::min(deepest, k.gap_m);
  }
  EXPECT_LT(deepest, -0.5e-3);  // the surface 0.7 mm + d/2 behind (the deepest sample of the axis)
  const PenetrationSurvey survey = SurveyPenetration(model, &data);
  EXPECT_NEAR(-deepest, survey.max_wall_penetration_m, 0.1e-3);
}

// A projection pass on a segment pressed deep into the compliant wall: the
// wall indented 0.35 mm by a load, segment 0's candidates recorded by the
// main detection 0.1 mm inside the lumen, then the coil moved 0.4 mm out,
// its tip node 0.3 mm behind the undeformed wall. What the recorded list
// still reaches (its reach less the 0.4 mm the segment moved) is enough
// for a segment near the wall but not for the depth of this one's axis,
// whose samples there are not trusted: the pass must measure it afresh.
// Before, it took the recorded list, found only a shallower sample, and
// left the segment out (the five-coil embolization's third coil: 7 um of
// overlap that the survey saw and the step did not).
TEST(DetectCollisions, APassMeasuresASegmentDeepInTheIndentedWall) {
  SimModel model;
  SimData data;
  ASSERT_NO_FATAL_FAILURE(FreeStraightCoilInSphere(&model, &data));
  CoilData& c = data.coils[0];
  const Vec3 towards_lumen(-1.0, 0.0, 0.0);  // the wall's normal at (3 mm, 0, 0)
  data.wall_load_point_m = {Vec3(3.2e-3, 0.0, 0.0)};
  data.wall_load_force_n = {6.0 * towards_lumen};
  data.previous_wall_load_point_m = data.wall_load_point_m;
  data.previous_wall_load_force_n = data.wall_load_force_n;
  const double indentation = WallIndentation(model, data, Vec3(3.3e-3, 0.0, 0.0), towards_lumen);
  ASSERT_GT(indentation, 0.3e-3);
  ASSERT_LT(indentation, 0.4e-3);
  for (int i = 0; i <= 10; ++i) c.pose.x_m[i] = Vec3(2.9e-3 - 0.5e-3 * i, 0.0, 0.0);
  data.last_good = c;
  DetectCollisions(model, c.pose, model.contact.alarm_distance_m, &data);  // records segment 0's candidates
  ASSERT_GT(data.wall_candidate_reach_m[0], 0.5e-3);
  for (int i = 0; i <= 10; ++i) c.pose.x_m[i] += Vec3(0.4e-3, 0.0, 0.0);
  data.last_good = c;  // the pass's pose is the step's start: nothing travelled since
  const double radius = 0.5 * model.coils[0].spec.primary_diameter_m;
  const double kept_reach = data.wall_candidate_reach_m[0] - 0.4e-3;
  ASSERT_GT(kept_reach, radius + model.contact.projection_tolerance_m);  // the list is reusable as far as it goes
  ASSERT_LT(kept_reach, 0.3e-3);                                          // but not 0.3 mm behind the wall
  DetectCollisions(model, c.pose, model.contact.projection_tolerance_m, &data, CandidateMode::kReuse);
  double deepest = std::numeric_limits<double>::infinity();
  for (const Contact& k : data.contacts) {
    if (k.kind == ContactKind::kWall && k.element == 0) deepest = std::min(deepest, k.gap_m);
  }
  const PenetrationSurvey survey = SurveyPenetration(model, &data);
  EXPECT_EQ(survey.worst_wall_element, 0);
  EXPECT_GT(survey.max_wall_penetration_m, 20e-6);  // 0.3 mm + d/2 behind the undeformed wall, less the indentation
  ASSERT_TRUE(std::isfinite(deepest)) << "segment 0 left out";
  EXPECT_NEAR(-deepest, survey.max_wall_penetration_m, 1e-6);
  // And as the geometry says: the tip node 0.3 mm beyond the 3 mm sphere,
  // plus the wire's radius, less the wall's indentation there (the mesh's
  // facets lie within a few micrometres of the sphere).
  const Vec3 tip = c.pose.x_m[0];
  const double expected = (tip.norm() - 3e-3) + radius - WallIndentation(model, data, tip, -tip.normalized());
  EXPECT_NEAR(-deepest, expected, 5e-6);
}

// The independent survey, for a coil whose tip segment lies wholly behind
// the wall, 0.6 to 1.1 mm (farther than the survey's first query reaches,
// and than a triangle's size beyond it: no triangle is near it). The next
// segment lies 0.1 to 0.6 mm behind (within that reach of the wall), the
// one after crosses into the lumen. The tip's depth is the deepest (1.1 mm
// + d/2); before, the survey saw no triangle near the tip segment and
// reported the next one's 0.6 mm + d/2.
TEST(SurveyPenetration, FindsASegmentWhollyBehindTheWall) {
  SimModel model;
  SimData data;
  ASSERT_NO_FATAL_FAILURE(FreeStraightCoilInSphere(&model, &data));
  CoilData& c = data.coils[0];
  const double radius = 0.5 * model.coils[0].spec.primary_diameter_m;
  for (int i = 0; i <= 10; ++i) c.pose.x_m[i] = Vec3(4.1e-3 - 0.5e-3 * i, 0.0, 0.0);  // wall at 3 mm
  const PenetrationSurvey survey = SurveyPenetration(model, &data);
  EXPECT_EQ(survey.worst_wall_element, 0);
  EXPECT_NEAR(survey.max_wall_penetration_m, 1.1e-3 + radius, 20e-6);  // the icosphere lies within 20 um of the sphere
  // The same coil inside the lumen, its tip 0.6 mm from the wall: nothing.
  for (int i = 0; i <= 10; ++i) c.pose.x_m[i] = Vec3(2.4e-3 - 0.5e-3 * i, 0.0, 0.0);
  EXPECT_EQ(SurveyPenetration(model, &data).max_wall_penetration_m, 0.0);
}

// Elements shorter than the wire is thick (0.1 mm of a 0.254 mm wire, as a
// planning run of a short coil with the case's element count gets): along a
// straight wire the next-but-one segments are 0.1 mm apart and overlapped
// by construction. They are no contact, so a helical coil pushed out into
// free space with contacts on takes its rest shape as it does with them off
// (before, those contacts held it straight: the tip 0.14 mm off the axis
// after 16 mm).
TEST(DetectCollisions, ShortElementsOfOneWireAreNoContact) {
  auto coil_with = [](bool contacts) {
    SimModel model;
    CoilSpec spec;
    spec.shape.kind = RestShapeKind::kHelical;
    spec.shape.length_m = 12e-3;
    spec.shape.loop_diameter_m = 4e-3;
    spec.shape.element_count = 120;  // 0.1 mm
    spec.rayleigh_stiffness_s = 1e-2;
    CoilModel coil;
    std::string error;
    EXPECT_TRUE(BuildCoilModel(spec, &coil, &error)) << error;
    model.coils.push_back(coil);
    model.contact.enabled = contacts;
    return model;
  };
  const SimModel on = coil_with(true), off = coil_with(false);
  SimData with, without;
  std::string error;
  ASSERT_TRUE(MakeSimData(on, CatheterPose{}, &with, &error)) << error;
  ASSERT_TRUE(MakeSimData(off, CatheterPose{}, &without, &error)) << error;
  StepInput input;
  input.push_speed_m_per_s = 20e-3;
  for (int step = 0; step < 700; ++step) {  // 12 mm out at 600, then settling
    if (step == 600) input.push_speed_m_per_s = 0.0;
    Step(on, input, &with);
    Step(off, input, &without);
    ASSERT_EQ(with.stats.status, StepStatus::kOk) << "step " << step;
  }
  // A close-wound helix touches itself turn on turn (pitch = d), a loop
  // (12.6 mm of wire) apart: not within 12 mm. Segments a few elements apart
  // on the curve come within the alarm distance (listed, open, no force).
  EXPECT_EQ(SurveyPenetration(on, &with).max_self_penetration_m, 0.0);
  // The same coil as without contacts (to round-off: the open contacts'
  // zero forces still pass through the correction).
  double worst = 0.0;
  for (size_t i = 0; i < with.coils[0].pose.x_m.size(); ++i) {
    worst = std::max(worst, (with.coils[0].pose.x_m[i] - without.coils[0].pose.x_m[i]).norm());
  }
  EXPECT_LT(worst, 1e-12) << worst;
  // And it curled: nodes as far as about a loop's diameter (4 mm) off the catheter's axis.
  double farthest = 0.0;
  for (const Vec3& x : with.coils[0].pose.x_m) farthest = std::max(farthest, std::hypot(x.x(), x.y()));
  EXPECT_GT(farthest, 3e-3) << farthest;
}

}  // namespace
}  // namespace coilsim::physics
