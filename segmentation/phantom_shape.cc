#include "segmentation/phantom_shape.h"

#include <algorithm>
#include <cmath>

namespace coilsim::segmentation {
namespace {

using Eigen::Vector3d;

double EllipsoidDistance(const Vector3d& q, const Vector3d& axes) {
  if (axes.x() == axes.y() && axes.y() == axes.z()) return q.norm() - axes.x();
  const double k0 = q.cwiseQuotient(axes).norm();
  const double k1 = q.cwiseQuotient(axes.cwiseProduct(axes)).norm();
  if (k1 <= 0.0) return -axes.minCoeff();
  return k0 * (k0 - 1.0) / k1;
}

}  // namespace

double CappedCylinderDistance(const Vector3d& p, double r, double half_length) {
  const double radial = std::hypot(p.y(), p.z()) - r;
  const double axial = std::abs(p.x()) - half_length;
  const double outside = std::hypot(std::max(radial, 0.0), std::max(axial, 0.0));
  return outside + std::min(std::max(radial, axial), 0.0);
}

double SmoothMin(double a, double b, double k) {
  if (k <= 0.0) return std::min(a, b);
  const double h = std::max(k - std::abs(a - b), 0.0) / k;
  return std::min(a, b) - 0.25 * h * h * k;
}

bool ParsePhantomKind(const std::string& name, PhantomKind* kind) {
  if (name == "sidewall") *kind = PhantomKind::kSidewall;
  else if (name == "lobulated") *kind = PhantomKind::kLobulated;
  else if (name == "ellipsoidal") *kind = PhantomKind::kEllipsoidal;
  else if (name == "wide-neck") *kind = PhantomKind::kWideNeck;
  else return false;
  return true;
}

const char* PhantomKindName(PhantomKind kind) {
  switch (kind) {
    case PhantomKind::kSidewall: return "sidewall";
    case PhantomKind::kLobulated: return "lobulated";
    case PhantomKind::kEllipsoidal: return "ellipsoidal";
    case PhantomKind::kWideNeck: return "wide-neck";
  }
  return "?";
}

double PhantomShape::SacDistance(const Vector3d& p_m) const {
  const double sac = EllipsoidDistance(p_m - sac_center_m, sac_semi_axes_m);
  if (bleb_radius_m <= 0.0) return sac;
  return SmoothMin(sac, (p_m - bleb_center_m).norm() - bleb_radius_m, 0.5 * blend_width_m);
}

double PhantomShape::Distance(const Vector3d& p_m) const {
  return SmoothMin(CappedCylinderDistance(p_m, vessel_radius_m, 0.5 * vessel_length_m), SacDistance(p_m),
                   blend_width_m);
}

PhantomShape MakePhantomShape(PhantomKind kind) {
  PhantomShape s;
  s.kind = kind;
  const double r = s.vessel_radius_m;
  // A sac with semi-axes (ax, ay, az) meeting the vessel's top line z = R at x = +-a.
  const auto place = [&](double ax, double az, double a) {
    s.sac_semi_axes_m = Vector3d(ax, ax, az);
    s.sac_center_m = Vector3d(0.0, 0.0, r + az * std::sqrt(1.0 - (a / ax) * (a / ax)));
  };
  switch (kind) {
    case PhantomKind::kSidewall: place(3e-3, 3e-3, 2e-3); break;
    case PhantomKind::kWideNeck: place(3e-3, 3e-3, 2.8e-3); break;
    case PhantomKind::kEllipsoidal: place(2.5e-3, 4e-3, 2e-3); break;
    case PhantomKind::kLobulated: {
      place(3e-3, 3e-3, 2e-3);
      const Vector3d dir = Vector3d(0.55, 0.0, 0.85).normalized();
      s.bleb_radius_m = 1.2e-3;
      s.bleb_center_m = s.sac_center_m + (3e-3 - 0.2e-3) * dir;
      break;
    }
  }
  return s;
}

NeckPlane PhantomNeckPlane(const PhantomShape& shape) {
  const double r = shape.vessel_radius_m;
  const double half = 0.5 * shape.vessel_length_m;
  // The curve spans |t| <= t_max around the top line (y, z) = R (sin t, cos t),
  // where the sac still covers the line x = 0 (bisection: the shapes are convex there).
  const auto covered = [&](double t) { return shape.SacDistance(Vector3d(0.0, r * std::sin(t), r * std::cos(t))) < 0.0; };
  NeckPlane neck;
  neck.normal = Vector3d::UnitZ();
  neck.point_m = Vector3d(0.0, 0.0, r);
  if (!covered(0.0)) return neck;
  double t_lo = 0.0, t_hi = M_PI;
  if (covered(M_PI)) t_lo = M_PI;
  for (int it = 0; it < 60 && t_lo < M_PI; ++it) {
    const double mid = 0.5 * (t_lo + t_hi);
    (covered(mid) ? t_lo : t_hi) = mid;
  }
  const double t_max = t_lo;
  const int samples = 4000;
  double length = 0.0, z_sum = 0.0;
  Vector3d previous = Vector3d::Zero();
  for (int i = 0; i <= samples; ++i) {
    const double t = -t_max + 2.0 * t_max * i / samples;
    const double y = r * std::sin(t), z = r * std::cos(t);
    double lo = 0.0, hi = half;  // sac distance < 0 at lo, >= 0 at hi
    for (int it = 0; it < 60; ++it) {
      const double mid = 0.5 * (lo + hi);
      (shape.SacDistance(Vector3d(mid, y, z)) < 0.0 ? lo : hi) = mid;
    }
    const Vector3d q(0.5 * (lo + hi), y, z);
    if (i > 0) {
      const double ds = (q - previous).norm();
      length += ds;
      z_sum += ds * 0.5 * (q.z() + previous.z());
    }
    previous = q;
  }
  if (length > 0.0) neck.point_m.z() = z_sum / length;
  return neck;
}

NeckPlane PhantomSacPlane(const PhantomShape& shape) {
  NeckPlane plane;
  plane.normal = Vector3d::UnitZ();
  plane.point_m = Vector3d(0.0, 0.0, shape.vessel_radius_m + 0.25e-3);
  return plane;
}

double PhantomSacVolume(const PhantomShape& shape, const NeckPlane& neck, double h) {
  // Bounding box of the sac side: the sac's box (with the bleb), cut at the plane.
  Vector3d lo = shape.sac_center_m - shape.sac_semi_axes_m, hi = shape.sac_center_m + shape.sac_semi_axes_m;
  if (shape.bleb_radius_m > 0.0) {
    lo = lo.cwiseMin(shape.bleb_center_m - Vector3d::Constant(shape.bleb_radius_m));
    hi = hi.cwiseMax(shape.bleb_center_m + Vector3d::Constant(shape.bleb_radius_m));
  }
  lo -= Vector3d::Constant(shape.blend_width_m + 2 * h);
  hi += Vector3d::Constant(shape.blend_width_m + 2 * h);
  lo.z() = neck.point_m.z();  // the normal is +z: integrate from the plane up
  const Eigen::Vector3i n = ((hi - lo) / h).array().ceil().cast<int>();
  double sum = 0.0;
  for (int k = 0; k < n.z(); ++k) {
    for (int j = 0; j < n.y(); ++j) {
      for (int i = 0; i < n.x(); ++i) {
        const Vector3d p = lo + h * Vector3d(i + 0.5, j + 0.5, k + 0.5);
        sum += std::clamp(0.5 - shape.Distance(p) / h, 0.0, 1.0);
      }
    }
  }
  return sum * h * h * h;
}

}  // namespace coilsim::segmentation
