#pragma once
// Built-in analytic aneurysm walls (phantoms) for tests, demos and benchmarks,
// oriented as in mesh.h (normals out of the lumen), all lengths in m.
#include <string>

#include <Eigen/Core>

#include "segmentation/mesh.h"

namespace coilsim::segmentation {

// The plane through an aneurysm neck (ostium).
struct NeckPlane {
  Eigen::Vector3d point_m = Eigen::Vector3d::Zero();  // m, a point on the plane, at the neck centre
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // 1, unit, from the parent vessel into the sac
  // Signed distance of p_m from the plane (m): positive on the sac side.
  double SignedDistance(const Eigen::Vector3d& p_m) const { return normal.dot(p_m - point_m); }
};

// A closed sphere of diameter inner_diameter_m centred at center_m: the
// icosahedron subdivided `subdivisions` times (each triangle into four) with
// every vertex projected onto the sphere, 20 * 4^s triangles and
// 10 * 4^s + 2 vertices (s = 4: 5120 triangles, 2562 vertices). The polyhedron
// is inscribed, so its volume is slightly below 4/3 pi r^3 (0.22 % at
// s = 4, ~3 h^2 / (8 r^2) for mean edge length h). Returns an empty mesh when
// the diameter is not positive and finite or subdivisions is outside [0, 8].
TriMesh MakeSphereSac(double inner_diameter_m, const Eigen::Vector3d& center_m, int subdivisions);

// A closed ellipsoid with inner diameters inner_axes_m = (a, b, c) along the
// x, y and z axes of W, centred at center_m: the unit icosphere of
// MakeSphereSac (same counts, same topology) mapped by
//   x -> center_m + (a/2, b/2, c/2) .* x,
// so every vertex lies on the ellipsoid (x/(a/2))^2 + (y/(b/2))^2 + (z/(c/2))^2 = 1
// and, for s >= 1, there are vertices at the six poles (+-a/2, 0, 0), ... .
// The map is linear, so it multiplies every volume by abc/8: the mesh's
// volume falls short of pi/6 abc by exactly the unit icosphere's relative
// deficit (0.2165 % at s = 4, 0.86 % at s = 3), whatever the axes. A bound:
// the cone from the centre over a face with circumradius rho (on the unit
// sphere) holds the part of its solid angle within sqrt(1 - rho^2) of the
// centre, so the deficit is at most 1 - (1 - rho_max^2)^(3/2). Triangles are
// stretched by the axis ratio (up to c/a along z). Returns an empty mesh when
// an axis is not positive and finite, the centre is not finite or
// subdivisions is outside [0, 8].
TriMesh MakeEllipsoidSac(const Eigen::Vector3d& inner_axes_m, const Eigen::Vector3d& center_m, int subdivisions);

// A saccular sidewall aneurysm: a straight parent vessel along the x axis
// (centred at the origin) with a spherical sac above it (towards +z).
//
// Geometry: the vessel is a cylinder of radius R = vessel_radius_m and length
// vessel_length_m, CLOSED with flat caps at x = +-L/2 (so that the wall is one
// watertight surface whose inside is the lumen; the caps are far from the sac
// and only bound the domain). The sac is a sphere of radius Rs =
// sac_diameter_m / 2 centred at (0, 0, c) with c = R + sqrt(Rs^2 - a^2),
// a = neck_diameter_m / 2, so that the sharp sphere-cylinder intersection
// (the neck) spans exactly neck_diameter_m along the vessel (on the vessel's
// top line z = R); across the vessel it is narrower (at most 2R).
// The wall is the zero level set of the smooth union
//   d(p) = smin_k(d_cylinder(p), d_sphere(p)),  smin_k(a, b) = min(a, b) - max(k - |a - b|, 0)^2 / (4k)
// (k = blend_width_m: a fillet at the neck that moves the surface outwards by
// at most k / 4), sampled on a grid of step grid_step_m and extracted by
// vtkFlyingEdges3D (optionally decimated, see target_triangle_count), then
// oriented outwards from its signed volume. The sampled function is an exact
// distance away from the fillet, so the linear interpolation of marching cubes
// is accurate to ~h^2 / (8 rho) (rho = 2 mm: 4 um at h = 0.25 mm).
//
// Size: marching cubes gives ~3 A / h^2 triangles for area A (defaults, A ~ 350 mm^2):
//   h = 0.10 mm: 97k triangles   h = 0.20 mm: 24k   h = 0.25 mm: 15.5k (edges <= 0.42 mm)
// The default step is 0.25 mm without decimation, so that the triangles stay
// small and uniform. Quadric decimation reaches any count, but collapses along
// the straight vessel cost nothing, so it leaves cap-to-cap slivers (edges of
// ~L) on the vessel: exact geometry, poor triangles.
struct SidewallParams {
  double vessel_radius_m = 2e-3;     // m, R
  double vessel_length_m = 20e-3;    // m, L (cap to cap)
  double sac_diameter_m = 6e-3;      // m, 2 Rs
  double neck_diameter_m = 4e-3;     // m, neck length along the vessel, < sac diameter
  double blend_width_m = 0.5e-3;     // m, k of the smooth union (0: sharp union)
  double grid_step_m = 0.25e-3;      // m, sampling step h of the implicit function
  int target_triangle_count = 0;     // 1, decimate towards this count (0: keep the marching-cubes mesh)
};

struct SidewallPhantom {
  TriMesh mesh;                                  // closed, outward, in m
  NeckPlane neck;                                // least-squares plane of the sharp neck curve
  Eigen::Vector3d sac_center_m = Eigen::Vector3d::Zero();  // m, (0, 0, c)
  double sac_radius_m = 0.0;                     // m, Rs
  double neck_width_across_m = 0.0;              // m, width of the sharp neck across the vessel (along y)
  std::string error;                             // empty on success; on failure the reason (and mesh is empty)
  bool ok() const { return error.empty(); }
};

// Fails (error set, mesh empty) for non-positive or non-finite sizes, a neck not
// smaller than the sac, a sac that would swallow the vessel's cross-section or
// reach the caps, a grid too coarse for the vessel (step > R / 4), or a mesh
// that does not come out closed and manifold.
SidewallPhantom MakeSidewallAneurysm(const SidewallParams& p);

}  // namespace coilsim::segmentation
