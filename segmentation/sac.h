#pragma once
// Sac isolation at the neck plane and sac morphology (pure Eigen).
//
// The wall is clipped by the plane (triangles crossing it are split at the
// edge crossings); of the parts on the sac side (normal points into the sac),
// the connected part whose cut passes nearest to the plane's point is the sac.
// Its boundary must be ONE closed loop, the neck contour: a plane that also
// cuts the parent vessel gives more loops (or a part that runs away along the
// vessel) and is refused with a message. For a sidewall aneurysm this means
// the plane sits just above the parent vessel's top line, across the ostium.
// The closed sac is the sac wall plus the neck cap, a fan from the contour's
// centroid (exact for a star-shaped contour, which a neck cross-section is).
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
  SacMorphology morphology;
};

// False (with a reason) for an empty wall, a plane that misses it, a cut
// that does not give one neck loop, or (max_neck_radius_m > 0) a neck contour
// reaching farther than max_neck_radius_m from the plane's point: a plane that
// crosses the parent vessel lengthwise gives ONE long loop around the vessel's
// top strip and the sac, and only this check catches it.
bool IsolateSac(const TriMesh& wall, const NeckPlane& neck, double max_neck_radius_m, SacResult* out,
                std::string* error);

}  // namespace coilsim::segmentation
