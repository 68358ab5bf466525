#pragma once
// One simulation step, in the paper's stages (section 3.2):
//   1. AdvanceCatheter  feed the coil out or back, roll it, move the tip (held nodes' targets);
//   2. FreeMotion       eq. (1) with f = 0: backward Euler, one linearisation (free_motion.h);
//   3. DetectCollisions   wall and coil-coil contacts at the free-motion pose (collision.h);
//   4. ContactResponse    Signorini-Coulomb on W, then the correction (contact_response.h).
// A step that fails (tangent not positive definite, non-finite state) restores
// the coil's last good state, counts it and reports the status; it never throws.
// A step that jams (its passes leave an overlap) is taken again from the state
// before it as ContactParams::jam_substeps sub-steps of h / n; if one of them
// jams too, the step ends at the state before it, the feed held for a while.
#include "physics/sim.h"

namespace coilsim::physics {

void AdvanceCatheter(const SimModel& model, const StepInput& input, SimData* data);
void Step(const SimModel& model, const StepInput& input, SimData* data);

// What Step does with a step that jammed: the step from the current state as
// n sub-steps of h / n, the catheter fed and rolled for h / n in each, its tip
// moved a fraction (i + 1) / n of the way to input.tip_pose (position
// linearly, orientation by slerp). Stops at the first sub-step that fails
// (undone, as Step undoes a step) and returns its status. It neither counts
// nor advances the step (Step does).
StepStatus TakeSubsteps(const SimModel& model, const StepInput& input, int n, SimData* data);

// The steps the feed holds after a jam (ContactParams::jam_hold_s at the
// model's h, at least 1).
int FeedHoldSteps(const SimModel& model);

// "ok", "jammed", "factorization-failed", "non-finite".
const char* StepStatusName(StepStatus status);

}  // namespace coilsim::physics
