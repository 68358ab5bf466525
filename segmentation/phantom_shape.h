#pragma once
// Analytic aneurysm phantoms as implicit shapes (pure Eigen): a straight
// parent vessel along x with a saccular aneurysm above it (+z), joined by a
// smooth union. Used to render phantom volumes (phantom_volume.h), to build
// their exact surfaces, and as the ground truth of the segmentation tests.
//
//   d(p) = smin_k(d_vessel(p), d_sac(p)),  smin_k(a, b) = min(a, b) - max(k - |a - b|, 0)^2 / (4 k)
//
// d_vessel is the exact distance to a capped cylinder, d_sac the exact
// distance to a sphere (sidewall, wide neck), a sphere with a smaller bleb
// smooth-united to its dome (lobulated), or the first-order distance
// k0 (k0 - 1) / k1 of an ellipsoid (ellipsoidal; exact on the surface, with
// relative error O(d) off it). d < 0 inside the lumen.
#include <string>

#include <Eigen/Core>

#include "segmentation/phantom_mesh.h"

namespace coilsim::segmentation {

// The two building blocks, shared with phantom_mesh.cc (lengths in any one unit):
// the signed distance to a cylinder of radius r along x capped at |x| = half_length,
// and the polynomial smooth minimum (C1; equals min(a, b) when |a - b| >= k; k <= 0: min).
double CappedCylinderDistance(const Eigen::Vector3d& p, double r, double half_length);
double SmoothMin(double a, double b, double k);

enum class PhantomKind { kSidewall, kLobulated, kEllipsoidal, kWideNeck };

// "sidewall", "lobulated", "ellipsoidal", "wide-neck"; false for anything else.
bool ParsePhantomKind(const std::string& name, PhantomKind* kind);
const char* PhantomKindName(PhantomKind kind);

struct PhantomShape {
  PhantomKind kind = PhantomKind::kSidewall;
  double vessel_radius_m = 2e-3;         // m, R
  double vessel_length_m = 24e-3;        // m, cap to cap, centred at the origin
  Eigen::Vector3d sac_center_m = Eigen::Vector3d::Zero();      // m
  Eigen::Vector3d sac_semi_axes_m = Eigen::Vector3d::Zero();   // m (equal for a sphere)
  double bleb_radius_m = 0.0;            // m, 0: no bleb
  Eigen::Vector3d bleb_center_m = Eigen::Vector3d::Zero();     // m
  double blend_width_m = 0.8e-3;         // m, k of the smooth unions

  double Distance(const Eigen::Vector3d& p_m) const;     // m, d(p), negative inside
  double SacDistance(const Eigen::Vector3d& p_m) const;  // m, the sac alone (with its bleb)
};

// The default phantom of each kind (R = 2 mm; sac 6 mm wide with a 4 mm neck
// along the vessel; lobulated: plus a 1.2 mm bleb; ellipsoidal: 5 x 5 x 8 mm
// with a 4 mm neck; wide neck: 6 mm sac with a 5.6 mm neck).
PhantomShape MakePhantomShape(PhantomKind kind);

// The neck plane: normal +z (the shapes are symmetric in x and y), through
// the arc-length mean height of the sharp vessel-sac intersection curve.
NeckPlane PhantomNeckPlane(const PhantomShape& shape);

// The plane that isolates the sac in the tests and the phantom files: normal
// +z, 0.25 mm above the vessel's top line z = R (the neck plane above lies
// below that line and so also crosses the parent vessel along its length).
NeckPlane PhantomSacPlane(const PhantomShape& shape);

// The volume (m^3) of the lumen on the sac side of `neck`: midpoint rule on a
// grid of step step_m with the indicator smoothed as clamp(1/2 - d / step, 0, 1)
// (second-order accurate for a distance function: ~1e-4 relative at 0.04 mm).
double PhantomSacVolume(const PhantomShape& shape, const NeckPlane& neck, double step_m);

}  // namespace coilsim::segmentation
