#pragma once
// Region of interest of an angiography volume (paper section 2: "thresholding
// the volumetric data with an appropriate value given by the user"), pure C++.
//
// The region is the set of voxels with I >= threshold that are 6-connected to
// the seed voxel (or, without a seed, the largest such 6-connected set).
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "segmentation/volume.h"

namespace coilsim::segmentation {

// An index box, both corners included (voxels), for cropping.
struct CropBox {
  Eigen::Vector3i lo = Eigen::Vector3i::Zero();
  Eigen::Vector3i hi = Eigen::Vector3i::Zero();
};

// The sub-volume inside `box` (clamped to the grid), with its origin moved so
// that every voxel keeps its world position. False (with a message) if the
// clamped box is empty.
bool Crop(const Volume& in, const CropBox& box, Volume* out, std::string* error);

// Otsu's threshold (Otsu 1979): the level that maximises the between-class
// variance of a 256-bin histogram of all samples, returned as the lower edge
// of the upper class (samples >= it are "inside").
double OtsuThreshold(const Volume& volume);

struct RegionStats {
  double threshold = 0.0;          // intensity, the level used (given or Otsu)
  bool threshold_from_otsu = false;
  std::int64_t above_count = 0;    // voxels >= threshold
  std::int64_t region_count = 0;   // voxels in the kept component (before filling)
  std::int64_t filled_count = 0;   // cavity voxels added (enclosed by the component, unreachable from outside)
  int component_count = 0;         // 6-connected components above threshold (0 when a seed is given)
  Eigen::Vector3i seed_voxel = Eigen::Vector3i::Constant(-1);  // voxel the region grew from
};

// mask[i] = 1 for the voxels of the region, 0 elsewhere (volume.values order).
// Cavities (below-threshold voxels enclosed by the region) are filled, so the
// region has a single boundary surface.
// With seed_m, the voxel containing the seed must be above the threshold, or
// one within 2 voxels of it is used; otherwise false (with the reason).
bool SelectRegion(const Volume& volume, std::optional<double> threshold, const std::optional<Eigen::Vector3d>& seed_m,
                  std::vector<std::uint8_t>* mask, RegionStats* stats, std::string* error);

// A copy of `volume` in which the samples outside the region are lowered to at
// most `threshold - margin` and those inside (filled cavities) raised to at
// least `threshold + margin` (margin = 1e-3 of the intensity range), so that
// an iso-surface at the threshold bounds exactly the region (other bright
// structures touching it diagonally are cut off).
Volume RegionImage(const Volume& volume, const std::vector<std::uint8_t>& mask, double threshold);

}  // namespace coilsim::segmentation
