#pragma once
// Active surface refinement (paper section 2, after its ref. [11]): the
// vertices v_i of the marching-cubes surface move to minimise
//   E = sum_i E_internal(v_i) + lambda E_external(v_i),
//   E_internal(v_i) = |v_i - vbar_i|   (vbar_i: mean of the 1-ring neighbours),
//   E_external(v_i) = -|grad I_s(v_i)| (I_s: the image smoothed by a Gaussian),
// by explicit descent, one Gauss-Seidel sweep over the vertices per iteration:
//   v_i <- v_i + step * [ (vbar_i - v_i) + lambda h^2 (d g / d n_i) n_i ]
// with g = |grad I_s| / G (G: the median of |grad I_s| over the initial
// vertices, so lambda does not depend on the image's intensity scale),
// h the mean voxel size, n_i the area-weighted vertex normal, and d g / d n
// a central difference of trilinear samples of g at v_i +- h/2 n_i.
//
// Curvature correction (a departure, on by default): on a blurred curved wall
// the maximum of |grad I| along the normal is not on the wall. For a ball of
// radius R blurred by a Gaussian of width s, |grad I|(r) ~ (R / r) phi((r - R) / s),
// whose maximum sits s^2 / R inside; for a cylinder the factor is (R / r)^(1/2)
// and the shift s^2 / (2 R): in general s^2 kbar inwards, kbar = (k1 + k2) / 2
// the mean normal curvature. Undoing the spreading factor, i.e. maximising
// g (1 + kbar t) along the normal line v + t n, adds kbar g to d g / d n and
// puts the maximum back on the wall whatever s is (PSF, smoothing and the
// central differences together). kbar is estimated on the mesh from the
// vertex normals, per sweep.
//
// Departures from the paper, and why:
//  - the internal move is vbar - v, the gradient of |v - vbar|^2 / 2 rather
//    than of |v - vbar| (whose gradient has unit length whatever the distance
//    and makes an explicit scheme chatter);
//  - the external move acts along the vertex normal only: the tangential part
//    of grad |grad I| slides vertices along the wall and bunches them;
//  - safeguards keep the mesh a fold-free manifold: connectivity never
//    changes; each move is clamped to max_move_fraction of the vertex's mean
//    edge length; a move that turns an incident triangle's normal by more than
//    max_normal_turn_deg (or collapses it) is halved, then rejected.
#include <string>

#include "segmentation/mesh.h"
#include "segmentation/volume.h"

namespace coilsim::segmentation {

struct ActiveSurfaceParams {
  double lambda = 1.0;                  // 1, weight of the external term
  double step = 0.5;                    // 1, descent step (fraction of the combined move)
  int iterations = 20;                  // 1, Gauss-Seidel sweeps
  double smoothing_sigma_voxels = 0.5;  // voxels, Gaussian smoothing of the image before the gradient
  double max_move_fraction = 0.2;       // 1, cap of one move, fraction of the local mean edge length
  double max_normal_turn_deg = 60.0;    // deg, largest accepted turn of an incident triangle normal per move
  bool curvature_correction = true;     // add kbar g to d g / d n (see above)
};

struct ActiveSurfaceStats {
  int iterations = 0;            // sweeps done
  long long moves = 0;           // accepted vertex moves
  long long clamped_moves = 0;   // moves shortened by the edge-length cap
  long long halved_moves = 0;    // moves accepted after halving
  long long rejected_moves = 0;  // moves dropped by the fold check
  double gradient_scale = 0.0;   // intensity / m, G
  double energy_initial = 0.0;   // E in voxel units: sum |v - vbar| / h - lambda sum g
  double energy_final = 0.0;
  double last_mean_move_m = 0.0;  // m, mean vertex move of the last sweep
};

// The smoothed image I_s, the external field of the energy (precomputed once per image).
Volume ExternalField(const Volume& image, double smoothing_sigma_voxels);

// Refines `mesh` in place against `field` (from ExternalField). False (with a
// message) for bad parameters or an empty mesh / field.
bool RefineSurface(const Volume& field, const ActiveSurfaceParams& params, TriMesh* mesh,
                   ActiveSurfaceStats* stats, std::string* error);

}  // namespace coilsim::segmentation
