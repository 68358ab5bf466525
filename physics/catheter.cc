#include "physics/catheter.h"

namespace coilsim::physics {

Vec3 CatheterAxis(const CatheterPose& pose) { return pose.tip_orientation * Vec3::UnitZ(); }

Vec3 HeldPosition(const CatheterState& c, double arc_m) {
  return c.pose.tip_position_m + (c.deployed_length_m - arc_m) * CatheterAxis(c.pose);
}

Quat HeldFrame(const CatheterState& c) {
  // Roll about the tip's z, then turn half a revolution about x so that the
  // node tangent d3 points back into the tube (-z_T).
  const Quat roll(Eigen::AngleAxisd(c.roll_rad, Vec3::UnitZ()));
  const Quat flip(Eigen::AngleAxisd(M_PI, Vec3::UnitX()));
  return (c.pose.tip_orientation * roll * flip).normalized();
}

}  // namespace coilsim::physics
