#pragma once
// Sac isolation at the neck plane and sac morphology (pure Eigen).
//
// The wall is clipped to the sac side of the plane (the normal points into
// the sac) and, when sac_radius_m > 0, to the "sac ball" of that radius
// around the plane's point (triangles crossing either surface are split at
// the edge crossings). The connected part holding the plane cut nearest to the
// plane's point is the sac. Its boundary is the neck loop on the plane plus,
// where vessels leave the sac ball (branches arising from or touching the
// sac), outlet loops on the sphere; their stumps inside the ball count into
// the sac. A plane that also crosses the parent vessel inside the ball gives
// a second plane loop, or a loop running from the plane onto the sphere, and
// is refused with a message. For a sidewall aneurysm the plane sits just
// above the parent vessel's top line, across the ostium.
// The closed sac is the sac wall plus a cap on each loop, a fan from the
// loop's centroid (exact on the plane for a star-shaped neck contour).
#include <string>
#include <vector>

#include <Eigen/Core>

#include "segmentation/mesh.h"
#include "segmentation/phantom_mesh.h"  // NeckPlane

namespace coilsim::segmentation {

// A neck plane from three points on the neck (m), its normal oriented towards
// `inside_m` (a point in the sac, e.g. the dome). False if the points are collinear.
bool NeckPlaneFromPoints(const Eigen::Vector3d& a_m, const Eigen::Vector3d& b_m, const Eigen::Vector3d& c_m,
                         const Eigen::Vector3d& inside_m, NeckPlane* out, std::string* error);

struct SacMorphology {
  double sac_volume_m3 = 0.0;      // m^3, of the closed sac
  double wall_area_m2 = 0.0;       // m^2, of the sac wall (the cap excluded)
  double neck_area_m2 = 0.0;       // m^2, of the neck cap
  double neck_diameter_m = 0.0;    // m, 2 sqrt(neck area / pi) (equivalent-area diameter of the ostium)
  double neck_max_width_m = 0.0;   // m, largest distance between two neck contour points
  double dome_height_m = 0.0;      // m, largest distance of the sac wall from the neck plane
  double max_width_m = 0.0;        // m, largest sac diameter parallel to the neck plane
  double aspect_ratio = 0.0;       // 1, dome height / neck diameter
};

struct SacResult {
  TriMesh wall;                    // open sac wall, oriented as the input (normals out of the lumen)
  TriMesh closed_sac;              // wall + neck cap: closed, outward
  MatX3d neck_contour_m;           // #C by 3, m, the neck loop in order
  int outlet_count = 0;            // loops on the sac ball (vessels leaving it), capped too
  SacMorphology morphology;
};

// False (with a reason) for an empty wall, a plane that misses it (within
// the ball), or a cut that does not give one neck loop on the plane.
bool IsolateSac(const TriMesh& wall, const NeckPlane& neck, double sac_radius_m, SacResult* out,
                std::string* error);

}  // namespace coilsim::segmentation
