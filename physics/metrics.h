#pragma once
// Clinical metrics of a coil deployment (paper section 4, Table 1; issue #6):
// CESR (coil embolization surface ratio), packing density (the paper's CER),
// neck coverage. Pure geometry on the wall mesh and the coil centrelines:
// no I/O, no clock. Definitions, discretisation errors and defaults are in
// docs/metrics.md; in short:
//
// Sac. The neck is a plane (point p0, unit normal n into the sac). The sac
// wall is the part of the wall mesh on the sac side, n . (x - p0) > 0: every
// triangle is clipped EXACTLY by the plane (Sutherland-Hodgman on one plane:
// a triangle crossing it keeps a triangle or a quad, split into two
// triangles, orientation kept); the clipped triangles' cut edges lie on the
// plane and bound the neck (ostium) region. The neck plane must be chosen so
// that the sac side holds only the sac (for the built-in sidewall phantom: the
// plane tangent to the vessel's top line, see docs/metrics.md).
//
// Sac volume. The closed sac is the sac wall plus the planar neck cap. By the
// divergence theorem with the origin at p0, V = (1/3) sum over the closed
// surface of (x - p0) . n_out dA; the cap's term vanishes ((x - p0) . n = 0 on
// the plane), so V = sum over sac-wall triangles of (a - p0) . ((b - p0) x
// (c - p0)) / 6: exact for the mesh. Neck area: the closed surface's vector
// area vanishes, so A_neck = n . sum of the sac-wall triangles' vector areas.
//
// CESR. A wall point is covered by a coil when it lies within the coverage
// distance delta of the coil's surface, modelled as the capsules of radius
// d / 2 around the centreline segments: |x - segment| <= d / 2 + delta.
// CESR = covered sac-wall area / sac-wall area, for each coil alone and for
// the union of the coils (the sequence). Integration: every clipped triangle
// is split into k^2 congruent sub-triangles (k = ceil(longest edge /
// sample_spacing)), each represented by its centroid with its area as weight.
// Only sub-triangles cut by the boundary of the covered region are in error,
// so |error| <= (perimeter of the covered region) x (sub-triangle diameter),
// a loose bound; the strip test measures 0.1 % at the default spacing.
//
// Packing density (CER). pi (d/2)^2 L_inside / V_sac with L_inside the
// centreline length on the sac side of the plane AND inside the closed sac:
// every element is split into arc_subdivisions pieces, each counted when its
// midpoint is inside (error <= one piece per crossing of the sac boundary).
// Inside: odd parity of crossings of a ray from the point that moves away
// from the plane (it can only cross the sac wall, never the cap).
//
// Neck coverage. The neck region (the part of the plane bounded by the cut
// edges, even-odd rule) is sampled on a square grid of sample_spacing; the
// share of the samples within d / 2 + delta of a coil segment.
#include <cstdint>
#include <utility>
#include <vector>

#include "physics/rotation.h"
#include "physics/wall.h"

namespace coilsim::physics {

struct Triangle {
  Vec3 a_m, b_m, c_m;  // m, in W, counter-clockwise seen from outside the lumen
};

// The sac cut from a wall mesh by the neck plane (see above).
struct SacGeometry {
  Vec3 neck_point_m = Vec3::Zero();           // m, p0, in W
  Vec3 neck_normal = Vec3::UnitZ();           // 1, unit, into the sac
  std::vector<Triangle> wall;                 // the clipped sac-wall triangles
  std::vector<std::pair<Vec3, Vec3>> neck_edges_m;  // m, cut edges on the plane (the neck contour)
  double wall_area_m2 = 0.0;                  // m^2, sac-wall area
  double volume_m3 = 0.0;                     // m^3, closed sac (wall + neck cap)
  double neck_area_m2 = 0.0;                  // m^2, neck cap area
};

// `neck_normal` need not be unit (it is normalised); a zero normal gives an
// empty sac.
SacGeometry BuildSac(const WallMesh& wall, const Vec3& neck_point_m, const Vec3& neck_normal);

// One coil as the metrics see it: its centreline and wire diameter.
struct CoilCurve {
  std::vector<Vec3> nodes_m;        // m, in W, node positions along the coil
  std::vector<uint8_t> skip_element;  // 1: element ignored (e.g. still in the catheter); empty: none
  double primary_diameter_m = 0.254e-3;  // m, d
};

struct MetricsParams {
  double coverage_distance_m = 0.25e-3;  // m, delta: gap between coil surface and wall still "covered"
  double sample_spacing_m = 0.025e-3;    // m, longest sub-triangle edge / neck grid step
  int arc_subdivisions = 8;              // 1, pieces per element for L_inside
};

struct CoilMetrics {
  double cesr = 0.0;                // 1, this coil alone
  double cumulative_cesr = 0.0;     // 1, coils 0..i together
  double length_inside_m = 0.0;     // m, L_inside
  double packing_density = 0.0;     // 1, this coil alone
  double cumulative_packing_density = 0.0;  // 1, coils 0..i
  double neck_coverage = 0.0;       // 1, this coil alone
  double cumulative_neck_coverage = 0.0;    // 1, coils 0..i
};

struct SacMetrics {
  std::vector<CoilMetrics> coils;   // one per coil, in sequence order
  double cesr = 0.0;                // 1, all coils (union)
  double packing_density = 0.0;     // 1, all coils (sum)
  double neck_coverage = 0.0;       // 1, all coils (union); 0 when the neck area is 0
  double covered_area_m2 = 0.0;     // m^2, sac wall covered by all coils (sampled)
  int wall_samples = 0;             // 1, sample points on the sac wall
  int neck_samples = 0;             // 1, sample points on the neck
};

SacMetrics ComputeMetrics(const SacGeometry& sac, const std::vector<CoilCurve>& coils, const MetricsParams& params);

// Sizes of the sac for coil selection: dome height along the neck normal,
// dome width (largest extent across the normal, over 180 directions 1 degree
// apart), neck width (the same over the neck contour).
struct SacMorphology {
  double dome_height_m = 0.0;  // m
  double dome_width_m = 0.0;   // m
  double neck_width_m = 0.0;   // m, 0 for a closed sac
};
SacMorphology MeasureMorphology(const SacGeometry& sac);

// Whether p_m is inside the closed sac (on the sac side and odd ray parity).
bool InsideSac(const SacGeometry& sac, const Vec3& p_m);

// Distance (m) from p to the segment [a, b].
double PointSegmentDistance(const Vec3& p, const Vec3& a, const Vec3& b);

}  // namespace coilsim::physics
