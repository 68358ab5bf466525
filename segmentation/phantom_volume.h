#pragma once
// Phantom angiography volumes (pure C++): a PhantomShape rendered to a grid
// the way an imaging system would see it:
//   1. partial volume: each voxel's value is the lumen fraction of the voxel,
//      estimated on a supersampling^3 sub-grid (voxels whose centre lies
//      farther than a half diagonal from the wall are all in or all out);
//   2. intensity: background + fraction * (lumen - background);
//   3. blur: a Gaussian point spread function (sigma in voxels);
//   4. noise: white Gaussian noise, seeded (std::mt19937_64), so a phantom is reproducible.
// The grid is axis-aligned (identity direction), covers the sac with a margin
// and cuts the vessel `vessel_cut_m` inside its caps at both ends, so the
// vessel leaves the volume through its x faces as a real parent artery does.
#include <cstdint>

#include "segmentation/phantom_shape.h"
#include "segmentation/volume.h"

namespace coilsim::segmentation {

struct PhantomVolumeParams {
  double voxel_m = 0.3e-3;            // m, isotropic voxel size (0.2 - 0.4 mm is typical of 3DRA)
  int supersampling = 4;              // 1, sub-samples per axis for the partial-volume fraction
  double background = 20.0;           // intensity outside the lumen
  double lumen = 200.0;               // intensity of contrast-filled lumen
  double blur_sigma_voxels = 0.5;     // voxels, Gaussian PSF
  double noise_sigma = 4.0;           // intensity, standard deviation of the noise
  std::uint64_t seed = 1;             // noise seed
  double margin_m = 1.5e-3;           // m, free space around the lumen (y, z)
  double vessel_cut_m = 2e-3;         // m, how far inside the caps the grid stops along x
};

Volume RenderPhantomVolume(const PhantomShape& shape, const PhantomVolumeParams& params);

// The signed distance (negated: positive inside, in m) sampled on a grid of
// step step_m covering the whole capped shape, for extracting its exact
// surface with ExtractIsoSurface at level 0.
Volume SamplePhantomDistance(const PhantomShape& shape, double step_m);

}  // namespace coilsim::segmentation
