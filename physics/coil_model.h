#pragma once
// The immutable model of one coil, compiled once from its spec: rest shape,
// rest strains, section stiffness, lumped mass and rotational inertia.
//
// The beam (see beam_element.h) is a geometrically exact two-node beam
// (Simo-Reissner kinematics, i.e. Timoshenko with shear) whose strains are
// measured in the element's own rotated midpoint frame, i.e. corotational in
// the exact sense; its shear compliance carries MacNeal's residual bending
// flexibility so that, in the linear range, nodal values equal those of exact
// Euler-Bernoulli/Timoshenko theory. Why Timoshenko rather than Euler-Bernoulli:
// each node keeps an independent rotation (6 DOF as in the paper), the element
// needs only C0 interpolation, and with one-point (midpoint) quadrature plus the
// residual bending flexibility it is free of shear locking, so for the slender
// coil wire (L/d ~ 400) it answers like Euler-Bernoulli.
#include <string>
#include <vector>

#include "physics/rest_shape.h"

namespace coilsim::physics {

struct CoilSpec {
  RestShapeSpec shape;                    // rest shape, length and element count
  double primary_diameter_m = 0.254e-3;   // m, wire diameter d (a "10" coil)
  double young_modulus_pa = 75e9;         // Pa, E (paper section 4)
  double poisson_ratio = 0.39;            // 1, nu (paper section 4)
  double density_kg_per_m3 = 21450.0;     // kg/m^3, platinum
  double rayleigh_mass_per_s = 0.0;       // 1/s, alpha in D = alpha M + beta K
  double rayleigh_stiffness_s = 1e-4;     // s, beta in D = alpha M + beta K
};

// Cross-section constants of a circular wire of diameter d.
struct Section {
  double area_m2 = 0.0;           // m^2, A = pi d^2 / 4
  double second_moment_m4 = 0.0;  // m^4, I = pi d^4 / 64
  double polar_moment_m4 = 0.0;   // m^4, J = 2 I
  double shear_modulus_pa = 0.0;  // Pa, G = E / (2 (1 + nu))
  double shear_factor = 0.0;      // 1, Cowper's k = 6 (1 + nu) / (7 + 6 nu)
};
Section SectionOf(const CoilSpec& spec);

struct CoilModel {
  CoilSpec spec;
  Section section;
  int element_count = 0;  // 1, N
  int node_count = 0;     // 1, N + 1
  double length_m = 0.0;  // m, sum of element rest lengths (== spec length)
  std::vector<double> rest_length_m;       // m, per element (N)
  std::vector<double> arc_position_m;      // m, arc length of each node from the distal end (N + 1)
  std::vector<Vec3> rest_positions_m;      // m, rest shape in the coil frame (N + 1)
  std::vector<Quat> rest_frames;           // 1, rest material frames (N + 1)
  std::vector<Vec3> rest_shear;            // 1, Gamma0 per element (N)
  std::vector<Vec3> rest_curvature_per_m;  // 1/m, kappa0 per element (N)
  // Strain stiffness, diagonal in the element frame (d1, d2, d3):
  std::vector<Vec3> shear_stiffness_n;        // N, (k_s, k_s, EA) per element, k_s with MacNeal's RBF
  Vec3 bending_stiffness_n_m2 = Vec3::Zero();  // N m^2, (EI, EI, GJ)
  std::vector<double> node_mass_kg;            // kg, lumped (N + 1)
  std::vector<Vec3> node_inertia_kg_m2;        // kg m^2, principal, in the node frame (N + 1)
  double total_mass_kg = 0.0;                  // kg
};

// Returns false with a message when the spec is not usable.
bool BuildCoilModel(const CoilSpec& spec, CoilModel* out, std::string* error);

}  // namespace coilsim::physics
