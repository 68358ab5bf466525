// Heap allocations of the simulation step, counted (the real-time loop must
// not wait on the allocator).
#include <atomic>
#include <cerrno>
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

#include "physics/step.h"
#include "tests/physics/walls.h"

// Every heap allocation of this test binary is counted while `counting` is
// set: malloc and its kin are interposed (glibc's own entry points do the
// work), which catches operator new (it calls malloc) and Eigen's dynamic
// matrices (they call malloc directly) alike.
namespace {
std::atomic<bool> counting{false};
std::atomic<long> allocations{0};
void Count() {
  if (counting.load(std::memory_order_relaxed)) allocations.fetch_add(1, std::memory_order_relaxed);
}
}  // namespace
extern "C" {
void* __libc_malloc(size_t size);
void* __libc_calloc(size_t count, size_t size);
void* __libc_realloc(void* pointer, size_t size);
void* __libc_memalign(size_t alignment, size_t size);
void __libc_free(void* pointer);
void* malloc(size_t size) {
  Count();
  return __libc_malloc(size);
}
void* calloc(size_t count, size_t size) {
  Count();
  return __libc_calloc(count, size);
}
void* realloc(void* pointer, size_t size) {
  Count();
  return __libc_realloc(pointer, size);
}
void* memalign(size_t alignment, size_t size) {
  Count();
  return __libc_memalign(alignment, size);
}
void* aligned_alloc(size_t alignment, size_t size) {
  Count();
  return __libc_memalign(alignment, size);
}
int posix_memalign(void** out, size_t alignment, size_t size) {
  Count();
  void* pointer = __libc_memalign(alignment, size);
  if (pointer == nullptr) return ENOMEM;
  *out = pointer;
  return 0;
}
void free(void* pointer) { __libc_free(pointer); }
}

namespace coilsim::physics {
namespace {

using test_walls::BumpySphere;
using test_walls::CoilInWall;

// Once warmed up, a contact step allocates nothing, also where a segment
// leaves the catheter (the broad phase keeps every segment registered, the
// hidden ones parked far away). Every buffer of the step is sized when the
// coil is loaded or on first use. Counted step by step over 400 steps of a
// deployment into a bumpy sphere, with wall and coil-coil contacts and
// projection passes, after 400 steps of warm-up.
struct Tally {
  long at_release = 0;  // allocations in steps where a segment left the catheter
  long elsewhere = 0;   // in the other steps
  int release_steps = 0, contact_steps = 0, pass_steps = 0, substepped_steps = 0, jammed_steps = 0;
  int obstacle_steps = 0;  // steps with contacts against a detached coil
  int catheter_steps = 0;  // steps with contacts against the catheter's shaft
};

// With `detached_first` coils first deployed whole and detached (fixed
// obstacles), the next one loaded: 400 steps of warm-up, then 400 steps
// counted one by one.
Tally CountAllocations(const SimModel& model, int detached_first = 0) {
  Tally t;
  CatheterPose tip;
  tip.tip_position_m = Vec3(0.0, 0.0, -1.5e-3);
  SimData data;
  std::string error;
  EXPECT_TRUE(MakeSimData(model, tip, &data, &error)) << error;
  StepInput input;
  input.tip_pose = tip;
  input.push_speed_m_per_s = 30e-3;
  for (int coil = 0; coil < detached_first; ++coil) {
    for (int step = 0; step < 4000 && data.catheter.deployed_length_m < model.coils[coil].length_m - 1e-9; ++step) {
      Step(model, input, &data);
    }
    EXPECT_GE(data.catheter.deployed_length_m, model.coils[coil].length_m - 1e-9) << "coil " << coil;
    data.coils[coil].detached = true;
    LoadCoil(model, coil + 1, &data);
    // The next coil comes out 0.6 mm (more than two wire diameters) beside
    // the detached coil's end, which lies at the old mouth along the
    // catheter's axis. Straight out of the same mouth, whether it gets past
    // that end depends on where the round-off of the whole first deployment
    // left it: in 3 of 8 variants (the wall kernel cut off at e^-20 to e^-60
    // of its peak, with and without focused rounds in the passes) the second
    // coil stuck there for good (README, known limits); from 0.6 mm aside,
    // in none. Every node of the loaded coil is held, so the catheter's move
    // carries it whole.
    tip.tip_position_m.x() += 0.6e-3;
    input.tip_pose = tip;
  }
  for (int step = 0; step < 400; ++step) Step(model, input, &data);
  const int active = data.active_coil;
  auto free_segments = [&] {
    int count = 0;
    const auto& held = data.coils[active].held;
    for (size_t k = 0; k + 1 < held.size(); ++k) count += !(held[k] && held[k + 1]);
    return count;
  };
  for (int step = 0; step < 400; ++step) {
    const int before = free_segments();
    allocations = 0;
    counting = true;
    Step(model, input, &data);
    counting = false;
    const bool released = free_segments() > before;
    t.release_steps += released;
    (released ? t.at_release : t.elsewhere) += allocations.load();
    t.contact_steps += data.contact_stats.count > 0;
    t.pass_steps += data.contact_stats.projection_passes > 0;
    t.substepped_steps += data.stats.substeps > 0;
    t.jammed_steps += data.stats.status == StepStatus::kJammed;
    t.obstacle_steps += data.contact_stats.obstacle > 0;
    t.catheter_steps += data.contact_stats.catheter > 0;
  }
  return t;
}

SimModel BumpyDeployment() {
  return CoilInWall(RestShapeKind::kThreeD, 30e-3, 60, 5e-3, BumpySphere(3e-3, 4, 0.01, 4));
}

TEST(Step, NoAllocationOnceWarmedUp) {
  const SimModel model = BumpyDeployment();
  ASSERT_TRUE(model.wall);
  const Tally t = CountAllocations(model);
  EXPECT_EQ(t.elsewhere, 0);
  EXPECT_EQ(t.at_release, 0);
  EXPECT_GT(t.release_steps, 10);
  EXPECT_GT(t.contact_steps, 300);
  EXPECT_GT(t.pass_steps, 10);
}

// The same with W formed by parts in every step (ContactParams::
// compliance_form; the cost model rarely picks it in so small a coil).
TEST(Step, NoAllocationWithWFormedByParts) {
  SimModel model = BumpyDeployment();
  model.contact.compliance_form = ComplianceForm::kByParts;
  const Tally t = CountAllocations(model);
  EXPECT_EQ(t.elsewhere, 0);
  EXPECT_EQ(t.at_release, 0);
  EXPECT_GT(t.contact_steps, 300);
}

// The same where steps jam and are taken again in sub-steps: a jam is
// declared above 0.3 um of overlap, below the passes' 1 um tolerance, so
// that many steps jam (some in their sub-steps too, and are undone).
TEST(Step, NoAllocationInStepsTakenAgainInSubsteps) {
  SimModel model = BumpyDeployment();
  model.contact.jam_overlap_m = 0.3e-6;
  const Tally t = CountAllocations(model);
  EXPECT_EQ(t.elsewhere, 0);
  EXPECT_EQ(t.at_release, 0);
  EXPECT_GT(t.substepped_steps, 10);
  EXPECT_GT(t.jammed_steps, 0);
}

// The same for a second coil among a first one deployed whole and detached:
// the detached coil's own tree in the broad phase, collided with the active
// coil's, and its contacts.
TEST(Step, NoAllocationAmongADetachedCoil) {
  SimModel model = BumpyDeployment();
  model.coils.push_back(model.coils[0]);
  const Tally t = CountAllocations(model, 1);
  EXPECT_EQ(t.elsewhere, 0);
  EXPECT_EQ(t.at_release, 0);
  EXPECT_GT(t.release_steps, 10);
  EXPECT_GT(t.obstacle_steps, 100);
}

// The same with the catheter's shaft as an obstacle: its contacts, in the
// main solve and the passes.
TEST(Step, NoAllocationWithTheCathetersShaftAnObstacle) {
  SimModel model = BumpyDeployment();
  model.catheter_shaft.obstacle = true;
  const Tally t = CountAllocations(model);
  EXPECT_EQ(t.elsewhere, 0);
  EXPECT_EQ(t.at_release, 0);
  EXPECT_GT(t.catheter_steps, 10);
}

}  // namespace
}  // namespace coilsim::physics
