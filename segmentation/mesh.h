#pragma once
// A triangle wall mesh as plain matrices (libigl style), the only mesh type
// that crosses from segmentation/ to physics/: no VTK in this header.
//
// Orientation convention: the triangles of a closed wall mesh are ordered
// counter-clockwise seen from outside, so that their normals
// (v1 - v0) x (v2 - v0) point OUT of the lumen, away from the blood / coil side.
// Its signed volume is then positive (mesh_check.h).
#include <Eigen/Core>

namespace coilsim::segmentation {

using MatX3d = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using MatX3i = Eigen::Matrix<int, Eigen::Dynamic, 3, Eigen::RowMajor>;

struct TriMesh {
  MatX3d vertices_m;  // #V by 3, m, vertex positions in the world (patient) frame W
  MatX3i triangles;   // #F by 3, 0-based vertex indices, counter-clockwise seen from outside
};

}  // namespace coilsim::segmentation
