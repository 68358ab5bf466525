#pragma once
// A scalar volume on a regular grid with its physical geometry (Eigen only).
//
// Frames: V is the voxel index space (continuous (i, j, k), voxel centres at
// integers), W the world / patient frame, in m, with the LPS axes that ITK and
// DICOM use (x to the patient's left, y posterior, z superior). The map is
//   p_W = origin_m + direction * diag(spacing_m) * ijk
// (ITK's convention: direction's column a is the unit axis of index a in W).
#include <cstddef>
#include <vector>

#include <Eigen/Core>
#include <Eigen/LU>

namespace coilsim::segmentation {

struct Volume {
  Eigen::Vector3i size = Eigen::Vector3i::Zero();             // voxels along i, j, k
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();         // m, p_W of voxel (0, 0, 0)
  Eigen::Vector3d spacing_m = Eigen::Vector3d::Ones();        // m, voxel size along i, j, k
  Eigen::Matrix3d direction = Eigen::Matrix3d::Identity();    // 1, orthonormal, columns = index axes in W
  std::vector<float> values;                                  // size.prod() samples, i fastest, then j, k

  std::size_t VoxelCount() const {
    return static_cast<std::size_t>(size[0]) * static_cast<std::size_t>(size[1]) * static_cast<std::size_t>(size[2]);
  }
  std::size_t Linear(int i, int j, int k) const {
    return static_cast<std::size_t>(i) +
           static_cast<std::size_t>(size[0]) * (static_cast<std::size_t>(j) + static_cast<std::size_t>(size[1]) * k);
  }
  float At(int i, int j, int k) const { return values[Linear(i, j, k)]; }
  // The affine index -> world map as a 3x3 matrix (direction * diag(spacing)).
  Eigen::Matrix3d IndexToWorldLinear() const { return direction * spacing_m.asDiagonal(); }
  Eigen::Vector3d IndexToWorld(const Eigen::Vector3d& ijk) const { return origin_m + IndexToWorldLinear() * ijk; }
  Eigen::Vector3d WorldToIndex(const Eigen::Vector3d& p_W) const {
    return IndexToWorldLinear().inverse() * (p_W - origin_m);
  }
  // Mean voxel size (m), the length unit of the image-side parameters.
  double MeanSpacing() const { return spacing_m.mean(); }
};

}  // namespace coilsim::segmentation
