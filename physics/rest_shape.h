#pragma once
// Rest shapes q0 of a coil: the stress-free curve the wire was heat-set into,
// sampled as N + 1 nodes at equal chord length L / N, with a material frame
// per node (d3 along the curve, from the distal towards the proximal end).
//
// Shapes (R = D / 2, D the loop or secondary diameter; u the curve parameter):
//   straight:  c(u) = (0, 0, u)
//   helical:   c(u) = (R cos u, R sin u, p u / 2 pi)          p = pitch (close-wound: p = d)
//   three_d:   c(u) = R * Rot(a, beta u / 2 pi) * (cos u, sin u, 0)
//              a = (sin 60deg, 0, cos 60deg), beta = loop_turn_rad (default 2.4 rad,
//              the golden angle): successive loops of diameter D that lie on the
//              sphere of diameter D (|c| = R exactly), each loop's plane turned by
//              beta about a fixed axis tilted 60 deg from the first loop's normal, so
//              that the loops cross the sphere at changing orientations like the
//              omega loops of a framing coil, with a smooth (C-infinity) curve.
// docs/coil-shapes.md shows the formulas with pictures.
#include <string>
#include <vector>

#include "physics/rotation.h"

namespace coilsim::physics {

enum class RestShapeKind { kStraight, kHelical, kThreeD };

struct RestShapeSpec {
  RestShapeKind kind = RestShapeKind::kHelical;
  double length_m = 0.1;            // m, wire length L
  double loop_diameter_m = 6e-3;    // m, secondary (loop) diameter D
  double pitch_m = 0.254e-3;        // m, helix advance per turn (helical only)
  double loop_turn_rad = 2.4;       // rad, plane turn per loop (three_d only)
  int element_count = 200;          // 1, N
};

struct RestShape {
  std::vector<Vec3> positions_m;  // m, N + 1 nodes in the coil's own frame
  std::vector<Quat> frames;       // 1, N + 1 material frames (d1, d2, d3 = tangent)
};

// Returns false (and leaves `out` empty) when the spec is not usable; `error`
// then says why.
bool MakeRestShape(const RestShapeSpec& spec, RestShape* out, std::string* error);

// Parallel-transported frames along a polyline (d3 = discrete tangent).
std::vector<Quat> FramesAlong(const std::vector<Vec3>& positions_m);

}  // namespace coilsim::physics
