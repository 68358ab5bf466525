#pragma once
// Image filters on Volume (pure C++): Gaussian smoothing, gradient magnitude,
// trilinear sampling. Used by the phantom renderer (blur) and the active
// surface (its external energy on a smoothed image).
#include "segmentation/volume.h"

namespace coilsim::segmentation {

// Separable Gaussian of standard deviation sigma_voxels along each index axis
// (kernel cut at 3 sigma, normalised; samples beyond the border repeat the
// edge). sigma_voxels <= 0 returns a copy.
Volume GaussianSmooth(const Volume& in, double sigma_voxels);

// |grad I| in intensity per m, by central differences (one-sided at the
// border) in the index frame, mapped to W through the index -> world Jacobian.
Volume GradientMagnitude(const Volume& in);

// Trilinear interpolation at world point p_W (clamped to the grid).
double SampleTrilinear(const Volume& v, const Eigen::Vector3d& p_W);

}  // namespace coilsim::segmentation
