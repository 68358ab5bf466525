#include "physics/beam_element.h"

namespace coilsim::physics {

ElementStrain ComputeStrain(const Vec3& x_a, const Quat& q_a, const Vec3& x_b, const Quat& q_b, double l0) {
  ElementStrain s;
  const Vec3 psi = LogQuat(q_a.conjugate() * q_b);
  const Quat q_e = q_a * ExpQuat(0.5 * psi);
  s.curvature_per_m = psi / l0;
  s.shear = q_e.conjugate() * (x_b - x_a) / l0;
  return s;
}

namespace {

using Vec6 = Eigen::Matrix<double, 6, 1>;

Vec6 StrainStiffness(const CoilModel& model, int k) {
  Vec6 c;
  c << model.shear_stiffness_n[k], model.bending_stiffness_n_m2;
  return c;
}

Vec6 StrainDeviation(const CoilModel& model, int k, const ElementStrain& s) {
  Vec6 e;
  e << s.shear - model.rest_shear[k], s.curvature_per_m - model.rest_curvature_per_m[k];
  return e;
}

}  // namespace

double ElementEnergy(const CoilModel& model, int k, const Vec3& x_a, const Quat& q_a, const Vec3& x_b,
                     const Quat& q_b) {
  const double l0 = model.rest_length_m[k];
  const Vec6 e = StrainDeviation(model, k, ComputeStrain(x_a, q_a, x_b, q_b, l0));
  return 0.5 * l0 * e.dot(StrainStiffness(model, k).cwiseProduct(e));
}

void ComputeElementForces(const CoilModel& model, int k, const Vec3& x_a, const Quat& q_a, const Vec3& x_b,
                          const Quat& q_b, ElementForces* out) {
  const double l0 = model.rest_length_m[k];
  const double inv_l0 = 1.0 / l0;
  const Vec3 psi = LogQuat(q_a.conjugate() * q_b);
  const Quat q_e = q_a * ExpQuat(0.5 * psi);
  const Mat3 r_e = q_e.toRotationMatrix();
  const Mat3 r_b = q_b.toRotationMatrix();
  const Vec3 d = x_b - x_a;

  ElementStrain strain;
  strain.curvature_per_m = psi * inv_l0;
  strain.shear = r_e.transpose() * d * inv_l0;
  const Vec6 e = StrainDeviation(model, k, strain);
  const Vec6 c = StrainStiffness(model, k);
  const Vec6 sigma = c.cwiseProduct(e);  // (shear/axial force N, moments N m) in the element frame
  out->energy_j = 0.5 * l0 * e.dot(sigma);

  // B = d(strain)/dq, 6 x 12, columns (x_a, theta_a, x_b, theta_b).
  const Mat3 a = RightJacobianInverse(psi) * r_b.transpose();   // dpsi = a (dtheta_b - dtheta_a)
  const Mat3 g = 0.5 * r_e * RightJacobian(0.5 * psi) * a;     // dtheta_e = dtheta_a + g (...)
  const Mat3 ret_dx = r_e.transpose() * Skew(d);
  Eigen::Matrix<double, 6, 12> b;
  b.setZero();
  b.block<3, 3>(0, 0) = -r_e.transpose() * inv_l0;
  b.block<3, 3>(0, 3) = ret_dx * (Mat3::Identity() - g) * inv_l0;
  b.block<3, 3>(0, 6) = r_e.transpose() * inv_l0;
  b.block<3, 3>(0, 9) = ret_dx * g * inv_l0;
  b.block<3, 3>(3, 3) = -a * inv_l0;
  b.block<3, 3>(3, 9) = a * inv_l0;

  out->force = l0 * b.transpose() * sigma;
  // A coefficient-wise product: at 12 x 6 x 12 Eigen would otherwise take its
  // general blocked matrix product, whose packing costs more than the sums.
  const Eigen::Matrix<double, 6, 12> cb = (l0 * c).asDiagonal() * b;
  out->stiffness = b.transpose().lazyProduct(cb);
}

void ElementFullTangent(const CoilModel& model, int k, const Vec3& x_a, const Quat& q_a, const Vec3& x_b,
                        const Quat& q_b, Mat12* out) {
  const double l0 = model.rest_length_m[k];
  ElementForces plus, minus;
  for (int j = 0; j < 12; ++j) {
    const bool rotation = (j % 6) >= 3;
    const double eps = rotation ? 1e-6 : 1e-6 * l0;
    Vec3 d = Vec3::Zero();
    d[j % 3] = eps;
    Vec3 xa = x_a, xb = x_b;
    Quat qa = q_a, qb = q_b;
    auto eval = [&](double sign, ElementForces* f) {
      Vec3 xa2 = xa, xb2 = xb;
      Quat qa2 = qa, qb2 = qb;
      if (j < 3) xa2 += sign * d;
      else if (j < 6) qa2 = ExpQuat(sign * d) * qa;
      else if (j < 9) xb2 += sign * d;
      else qb2 = ExpQuat(sign * d) * qb;
      ComputeElementForces(model, k, xa2, qa2, xb2, qb2, f);
    };
    eval(1.0, &plus);
    eval(-1.0, &minus);
    out->col(j) = (plus.force - minus.force) / (2.0 * eps);
  }
  *out = 0.5 * (*out + out->transpose()).eval();
}

}  // namespace coilsim::physics
