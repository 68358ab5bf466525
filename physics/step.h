#pragma once
// One simulation step, in the paper's stages (section 3.2):
//   1. AdvanceCatheter  feed the coil out or back, roll it, move the tip (held nodes' targets);
//   2. FreeMotion       eq. (1) with f = 0: backward Euler, one linearisation (free_motion.h);
//   3. DetectCollisions   wall and coil-coil contacts at the free-motion pose (collision.h);
//   4. ContactResponse    Signorini-Coulomb on W, then the correction (contact_response.h).
// A step that fails (tangent not positive definite, non-finite state) restores
// the coil's last good state, counts it and reports the status; it never throws.
#include "physics/sim.h"

namespace coilsim::physics {

void AdvanceCatheter(const SimModel& model, const StepInput& input, SimData* data);
void Step(const SimModel& model, const StepInput& input, SimData* data);

// "ok", "jammed", "factorization-failed", "non-finite".
const char* StepStatusName(StepStatus status);

}  // namespace coilsim::physics
