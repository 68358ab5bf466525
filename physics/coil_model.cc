#include "physics/coil_model.h"

#include <cmath>

#include "physics/beam_element.h"

namespace coilsim::physics {

Section SectionOf(const CoilSpec& spec) {
  Section s;
  const double d = spec.primary_diameter_m;
  s.area_m2 = M_PI * d * d / 4.0;
  s.second_moment_m4 = M_PI * d * d * d * d / 64.0;
  s.polar_moment_m4 = 2.0 * s.second_moment_m4;
  s.shear_modulus_pa = spec.young_modulus_pa / (2.0 * (1.0 + spec.poisson_ratio));
  s.shear_factor = 6.0 * (1.0 + spec.poisson_ratio) / (7.0 + 6.0 * spec.poisson_ratio);
  return s;
}

namespace {

bool Positive(double v) { return std::isfinite(v) && v > 0.0; }

}  // namespace

bool BuildCoilModel(const CoilSpec& spec, CoilModel* out, std::string* error) {
  if (!Positive(spec.primary_diameter_m)) {
    *error = "the primary diameter must be positive";
    return false;
  }
  if (!Positive(spec.young_modulus_pa)) {
    *error = "Young's modulus must be positive";
    return false;
  }
  if (!std::isfinite(spec.poisson_ratio) || spec.poisson_ratio <= -1.0 || spec.poisson_ratio >= 0.5) {
    *error = "the Poisson ratio must lie in (-1, 0.5)";
    return false;
  }
  if (!Positive(spec.density_kg_per_m3)) {
    *error = "the density must be positive";
    return false;
  }
  if (!std::isfinite(spec.rayleigh_mass_per_s) || spec.rayleigh_mass_per_s < 0.0 ||
      !std::isfinite(spec.rayleigh_stiffness_s) || spec.rayleigh_stiffness_s < 0.0) {
    *error = "Rayleigh damping coefficients must be zero or positive";
    return false;
  }
  RestShape rest;
  if (!MakeRestShape(spec.shape, &rest, error)) return false;

  CoilModel& m = *out;
  m = CoilModel{};
  m.spec = spec;
  m.section = SectionOf(spec);
  m.element_count = spec.shape.element_count;
  m.node_count = m.element_count + 1;
  m.rest_positions_m = rest.positions_m;
  m.rest_frames = rest.frames;
  const Section& s = m.section;
  const double e = spec.young_modulus_pa;
  const double ei = e * s.second_moment_m4;
  m.bending_stiffness_n_m2 = Vec3(ei, ei, s.shear_modulus_pa * s.polar_moment_m4);

  m.rest_length_m.resize(m.element_count);
  m.rest_shear.resize(m.element_count);
  m.rest_curvature_per_m.resize(m.element_count);
  m.shear_stiffness_n.resize(m.element_count);
  m.arc_position_m.assign(m.node_count, 0.0);
  for (int k = 0; k < m.element_count; ++k) {
    const double l0 = (rest.positions_m[k + 1] - rest.positions_m[k]).norm();
    m.rest_length_m[k] = l0;
    m.arc_position_m[k + 1] = m.arc_position_m[k] + l0;
    const ElementStrain strain = ComputeStrain(rest.positions_m[k], rest.frames[k], rest.positions_m[k + 1],
                                               rest.frames[k + 1], l0);
    m.rest_shear[k] = strain.shear;
    m.rest_curvature_per_m[k] = strain.curvature_per_m;
    // Shear compliance 1/(k G A) plus MacNeal's residual bending flexibility
    // l0^2 / (12 E I): makes the one-point element exact for linear bending.
    const double shear_compliance = 1.0 / (s.shear_factor * s.shear_modulus_pa * s.area_m2) + l0 * l0 / (12.0 * ei);
    const double ks = 1.0 / shear_compliance;
    m.shear_stiffness_n[k] = Vec3(ks, ks, e * s.area_m2);
  }
  m.length_m = m.arc_position_m.back();

  // Lumped mass and rotational inertia: half of each adjacent element.
  m.node_mass_kg.assign(m.node_count, 0.0);
  m.node_inertia_kg_m2.assign(m.node_count, Vec3::Zero());
  const double rho = spec.density_kg_per_m3;
  for (int k = 0; k < m.element_count; ++k) {
    const double half = 0.5 * m.rest_length_m[k];
    const double mass = rho * s.area_m2 * half;
    const Vec3 inertia = rho * half * Vec3(s.second_moment_m4, s.second_moment_m4, s.polar_moment_m4);
    for (int node : {k, k + 1}) {
      m.node_mass_kg[node] += mass;
      m.node_inertia_kg_m2[node] += inertia;
    }
  }
  m.total_mass_kg = 0.0;
  for (double mass : m.node_mass_kg) m.total_mass_kg += mass;
  return true;
}

}  // namespace coilsim::physics
