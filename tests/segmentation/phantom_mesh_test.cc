#include "segmentation/phantom_mesh.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iostream>
#include <vector>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "segmentation/mesh_check.h"

namespace coilsim::segmentation {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(SphereSac, CountsAndTopology) {
  for (int s = 0; s <= 4; ++s) {
    const TriMesh mesh = MakeSphereSac(6e-3, Eigen::Vector3d::Zero(), s);
    const int four_s = 1 << (2 * s);
    EXPECT_EQ(mesh.triangles.rows(), 20 * four_s) << s;
    EXPECT_EQ(mesh.vertices_m.rows(), 10 * four_s + 2) << s;
    const MeshReport r = CheckMesh(mesh);
    EXPECT_TRUE(r.IsClosedOutwardWall()) << s;
    EXPECT_EQ(r.euler_characteristic, 2) << s;
    EXPECT_EQ(r.degenerate_triangle_count, 0) << s;
  }
}

TEST(SphereSac, VerticesOnTheSphereAndVolume) {
  const double diameter_m = 6e-3, r = 3e-3;
  const Eigen::Vector3d center_m(1e-3, 2e-3, -4e-3);
  const TriMesh mesh = MakeSphereSac(diameter_m, center_m, 4);
  ASSERT_EQ(mesh.triangles.rows(), 5120);
  for (Eigen::Index i = 0; i < mesh.vertices_m.rows(); ++i) {
    EXPECT_NEAR((mesh.vertices_m.row(i).transpose() - center_m).norm(), r, 1e-15) << i;
  }
  // The inscribed polyhedron misses a thin lens under each triangle: for a near
  // equilateral triangle of edge h (circumradius h / sqrt 3) the gap's mean
  // depth is 3 (h / sqrt 3)^2 / (8 r), so V_sphere - V ~ A * h^2 / (8 r) and
  // (V_sphere - V) / V_sphere ~ 3 <h^2> / (8 r^2): 0.213 % predicted, 0.2165 % measured at s = 4.
  double h2_sum = 0.0;
  for (Eigen::Index f = 0; f < mesh.triangles.rows(); ++f) {
    for (int k = 0; k < 3; ++k) {
      h2_sum += (mesh.vertices_m.row(mesh.triangles(f, k)) - mesh.vertices_m.row(mesh.triangles(f, (k + 1) % 3))).squaredNorm();
    }
  }
  const double mean_h2 = h2_sum / (3.0 * mesh.triangles.rows());
  const double predicted = 3.0 * mean_h2 / (8.0 * r * r);
  const double exact = 4.0 / 3.0 * kPi * r * r * r;
  const MeshReport report = CheckMesh(mesh);
  const double deficit = (exact - report.signed_volume_m3) / exact;
  std::cout << "sphere s=4: volume deficit " << 100 * deficit << " %, predicted " << 100 * predicted << " %\n";
  EXPECT_GT(deficit, 0.0);  // inscribed
  EXPECT_LT(deficit, 0.01);
  EXPECT_NEAR(deficit, predicted, 0.1 * predicted);  // the estimate is first order in h^2 / r^2
  EXPECT_LT((4.0 * kPi * r * r - report.area_m2) / (4.0 * kPi * r * r), 0.01);
  EXPECT_NEAR(report.bbox_max_m.x(), center_m.x() + r, 1e-15);  // an icosahedron vertex at (phi, 0, +-1) is not on the axis
}

TEST(SphereSac, InvalidInputGivesEmptyMesh) {
  EXPECT_EQ(MakeSphereSac(0.0, Eigen::Vector3d::Zero(), 2).triangles.rows(), 0);
  EXPECT_EQ(MakeSphereSac(-1.0, Eigen::Vector3d::Zero(), 2).triangles.rows(), 0);
  EXPECT_EQ(MakeSphereSac(1e-3, Eigen::Vector3d::Zero(), -1).triangles.rows(), 0);
  EXPECT_EQ(MakeSphereSac(1e-3, Eigen::Vector3d::Zero(), 9).triangles.rows(), 0);
}

TEST(EllipsoidSac, CountsAndTopology) {
  const Eigen::Vector3d axes_m(5e-3, 5e-3, 8e-3);
  for (int s = 0; s <= 5; ++s) {
    const TriMesh mesh = MakeEllipsoidSac(axes_m, Eigen::Vector3d::Zero(), s);
    const int four_s = 1 << (2 * s);
    EXPECT_EQ(mesh.triangles.rows(), 20 * four_s) << s;
    EXPECT_EQ(mesh.vertices_m.rows(), 10 * four_s + 2) << s;
    const MeshReport r = CheckMesh(mesh);
    EXPECT_TRUE(r.closed) << s;
    EXPECT_TRUE(r.edge_manifold) << s;
    EXPECT_TRUE(r.consistently_oriented) << s;
    EXPECT_TRUE(r.IsClosedOutwardWall()) << s;  // also: outward (positive volume), valid indices
    EXPECT_EQ(r.euler_characteristic, 2) << s;
    EXPECT_EQ(r.degenerate_triangle_count, 0) << s;
  }
}

// Volume against the closed form pi/6 abc. The mesh is the unit icosphere
// under the linear map diag(a/2, b/2, c/2), which multiplies every volume by
// abc/8, so the relative deficit is the unit icosphere's. That one is bounded
// without estimates: with the origin at the centre the mesh volume is the sum
// of the tetrahedra (0, face); each lies inside the unit ball and holds the
// part of its solid angle Omega_f within d_f = sqrt(1 - rho_f^2) of the
// centre (d_f: distance of the face's plane, rho_f: its circumradius), and
// the solid angles tile the sphere, so
//   (4/3 pi) (1 - rho_max^2)^(3/2) <= V_unit <= 4/3 pi.
TEST(EllipsoidSac, VerticesOnTheEllipsoidAndVolume) {
  const Eigen::Vector3d axes_m(5e-3, 5e-3, 8e-3);
  const Eigen::Vector3d semi_m = 0.5 * axes_m;
  const Eigen::Vector3d center_m(1e-3, -2e-3, 0.5e-3);
  const double exact = kPi / 6.0 * axes_m.prod();
  for (int s = 1; s <= 5; ++s) {
    const TriMesh mesh = MakeEllipsoidSac(axes_m, center_m, s);
    ASSERT_EQ(mesh.triangles.rows(), 20 << (2 * s));
    std::vector<Eigen::Vector3d> unit(static_cast<size_t>(mesh.vertices_m.rows()));
    for (Eigen::Index i = 0; i < mesh.vertices_m.rows(); ++i) {
      unit[i] = (mesh.vertices_m.row(i).transpose() - center_m).cwiseQuotient(semi_m);
      EXPECT_NEAR(unit[i].squaredNorm(), 1.0, 1e-12) << i;  // on the ellipsoid
    }
    double rho_max = 0.0;
    for (Eigen::Index f = 0; f < mesh.triangles.rows(); ++f) {
      const Eigen::Vector3d& p = unit[mesh.triangles(f, 0)];
      const Eigen::Vector3d& q = unit[mesh.triangles(f, 1)];
      const Eigen::Vector3d& w = unit[mesh.triangles(f, 2)];
      const double twice_area = (q - p).cross(w - p).norm();
      rho_max = std::max(rho_max, (q - p).norm() * (w - q).norm() * (p - w).norm() / (2.0 * twice_area));
    }
    const double bound = 1.0 - std::pow(1.0 - rho_max * rho_max, 1.5);
    const MeshReport report = CheckMesh(mesh);
    const double deficit = (exact - report.signed_volume_m3) / exact;
    std::cout << "ellipsoid 5 x 5 x 8 mm, s=" << s << ": volume deficit " << 100 * deficit << " %, bound "
              << 100 * bound << " % (rho_max " << rho_max << ")\n";
    EXPECT_GT(deficit, 0.0) << s;  // inscribed
    EXPECT_LE(deficit, bound) << s;
    // The bounding box: vertices at the six poles.
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(report.bbox_min_m[k], center_m[k] - semi_m[k], 1e-15) << s << " " << k;
      EXPECT_NEAR(report.bbox_max_m[k], center_m[k] + semi_m[k], 1e-15) << s << " " << k;
    }
  }
  // The case files' default (s = 4) is the coarsest level whose volume is
  // within 0.5 % of the closed form: the deficit falls about fourfold per level
  // (0.86 % at s = 3).
  const double deficit4 = (exact - CheckMesh(MakeEllipsoidSac(axes_m, center_m, 4)).signed_volume_m3) / exact;
  const double deficit3 = (exact - CheckMesh(MakeEllipsoidSac(axes_m, center_m, 3)).signed_volume_m3) / exact;
  EXPECT_LT(deficit4, 0.005);
  EXPECT_GT(deficit3, 0.005);
}

TEST(EllipsoidSac, InvalidInputGivesEmptyMesh) {
  const Eigen::Vector3d c = Eigen::Vector3d::Zero();
  EXPECT_EQ(MakeEllipsoidSac(Eigen::Vector3d(5e-3, 0.0, 8e-3), c, 2).triangles.rows(), 0);
  EXPECT_EQ(MakeEllipsoidSac(Eigen::Vector3d(-5e-3, 5e-3, 8e-3), c, 2).triangles.rows(), 0);
  EXPECT_EQ(MakeEllipsoidSac(Eigen::Vector3d(5e-3, 5e-3, std::nan("")), c, 2).triangles.rows(), 0);
  EXPECT_EQ(MakeEllipsoidSac(Eigen::Vector3d(5e-3, 5e-3, HUGE_VAL), c, 2).triangles.rows(), 0);
  EXPECT_EQ(MakeEllipsoidSac(Eigen::Vector3d(5e-3, 5e-3, 8e-3), Eigen::Vector3d(0.0, HUGE_VAL, 0.0), 2).triangles.rows(), 0);
  EXPECT_EQ(MakeEllipsoidSac(Eigen::Vector3d(5e-3, 5e-3, 8e-3), c, -1).triangles.rows(), 0);
  EXPECT_EQ(MakeEllipsoidSac(Eigen::Vector3d(5e-3, 5e-3, 8e-3), c, 9).triangles.rows(), 0);
}

// The default phantom, built once for all tests below.
const SidewallPhantom& DefaultSidewall() {
  static const SidewallPhantom phantom = [] {
    const auto start = std::chrono::steady_clock::now();
    SidewallPhantom p = MakeSidewallAneurysm(SidewallParams());
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cout << "sidewall phantom: " << p.mesh.triangles.rows() << " triangles, " << p.mesh.vertices_m.rows()
              << " vertices in " << seconds << " s\n";
    return p;
  }();
  return phantom;
}

TEST(SidewallAneurysm, ClosedManifoldOutward) {
  const SidewallPhantom& p = DefaultSidewall();
  ASSERT_TRUE(p.ok()) << p.error;
  const MeshReport r = CheckMesh(p.mesh);
  EXPECT_TRUE(r.closed);
  EXPECT_TRUE(r.edge_manifold);
  EXPECT_TRUE(r.consistently_oriented);
  EXPECT_GT(r.signed_volume_m3, 0.0);
  EXPECT_EQ(r.euler_characteristic, 2);  // one sphere-like surface
  EXPECT_GT(r.triangle_count, 2000);
  EXPECT_LT(r.triangle_count, 20000);
  // Bounded by the vessel alone and by the vessel plus the whole sphere.
  const SidewallParams d;
  const double cylinder = kPi * d.vessel_radius_m * d.vessel_radius_m * d.vessel_length_m;
  const double sphere = kPi / 6.0 * std::pow(d.sac_diameter_m, 3);
  EXPECT_GT(r.signed_volume_m3, cylinder);
  EXPECT_LT(r.signed_volume_m3, cylinder + sphere);
  // Bounding box: the caps at +-L/2, the vessel bottom at -R, the sac top at c + Rs.
  const double tol = d.grid_step_m;
  EXPECT_NEAR(r.bbox_max_m.x(), 0.5 * d.vessel_length_m, tol);
  EXPECT_NEAR(r.bbox_min_m.x(), -0.5 * d.vessel_length_m, tol);
  EXPECT_NEAR(r.bbox_min_m.z(), -d.vessel_radius_m, tol);
  EXPECT_NEAR(r.bbox_max_m.z(), p.sac_center_m.z() + p.sac_radius_m, tol);
}

TEST(SidewallAneurysm, SacAndVesselMatchTheirShapes) {
  const SidewallPhantom& p = DefaultSidewall();
  ASSERT_TRUE(p.ok()) << p.error;
  const SidewallParams d;
  // Away from the neck fillet and the cap rims the sampled function is the
  // exact distance to the sphere or the cylinder, whose curvature is at most
  // 1 / rho (rho = min(R, Rs)); marching cubes interpolates it linearly along
  // cell edges of length h, which misplaces the zero crossing by at most
  // h^2 / (8 rho) (4 um at the default h = 0.25 mm). Allow twice that.
  const double rho = std::min(d.vessel_radius_m, 0.5 * d.sac_diameter_m);
  const double tol = d.grid_step_m * d.grid_step_m / (4.0 * rho);
  int sac_points = 0, vessel_points = 0;
  double worst_sac = 0.0, worst_vessel = 0.0;
  for (Eigen::Index i = 0; i < p.mesh.vertices_m.rows(); ++i) {
    const Eigen::Vector3d v = p.mesh.vertices_m.row(i).transpose();
    const Eigen::Vector3d from_center = v - p.sac_center_m;
    if (from_center.normalized().z() > 0.0) {  // the upper half of the sac: far from the neck
      ++sac_points;
      worst_sac = std::max(worst_sac, std::abs(from_center.norm() - p.sac_radius_m));
    }
    const double x = std::abs(v.x());
    if (x > p.sac_radius_m + d.vessel_radius_m && x < 0.5 * d.vessel_length_m - 2 * d.grid_step_m) {
      ++vessel_points;
      worst_vessel = std::max(worst_vessel, std::abs(std::hypot(v.y(), v.z()) - d.vessel_radius_m));
    }
  }
  std::cout << "sidewall: sac " << sac_points << " points, worst |r - Rs| " << worst_sac * 1e6 << " um; vessel "
            << vessel_points << " points, worst |r - R| " << worst_vessel * 1e6 << " um\n";
  EXPECT_GT(sac_points, 200);
  EXPECT_GT(vessel_points, 200);
  EXPECT_LT(worst_sac, tol);
  EXPECT_LT(worst_vessel, tol);
}

TEST(SidewallAneurysm, NeckPlaneSeparatesSacFromVessel) {
  const SidewallPhantom& p = DefaultSidewall();
  ASSERT_TRUE(p.ok()) << p.error;
  const SidewallParams d;
  const double r = d.vessel_radius_m, rs = 0.5 * d.sac_diameter_m, a = 0.5 * d.neck_diameter_m;
  EXPECT_NEAR(p.neck.normal.norm(), 1.0, 1e-15);
  EXPECT_NEAR(p.sac_center_m.z(), r + std::sqrt(rs * rs - a * a), 1e-15);
  EXPECT_GT(p.neck.SignedDistance(p.sac_center_m), 0.0);
  EXPECT_GT(p.neck.SignedDistance(p.sac_center_m + rs * p.neck.normal), 0.0);  // the dome
  for (double x : {-0.5 * d.vessel_length_m, 0.0, 0.5 * d.vessel_length_m}) {
    EXPECT_LT(p.neck.SignedDistance(Eigen::Vector3d(x, 0.0, 0.0)), 0.0) << x;  // the vessel axis
  }
  // The neck curve spans heights from z* (across the vessel) to R (on its top
  // line); z* from intersecting the sphere and cylinder at x = 0.
  const double c = p.sac_center_m.z();
  const double z_star = (c * c + r * r - rs * rs) / (2.0 * c);
  EXPECT_GT(p.neck.point_m.z(), z_star);
  EXPECT_LT(p.neck.point_m.z(), r);
  EXPECT_NEAR(p.neck_width_across_m, 2.0 * std::sqrt(r * r - z_star * z_star), 1e-12);
  // Every wall point on the sac side of the plane and off the vessel belongs to the sac.
  for (Eigen::Index i = 0; i < p.mesh.vertices_m.rows(); ++i) {
    const Eigen::Vector3d v = p.mesh.vertices_m.row(i).transpose();
    if (p.neck.SignedDistance(v) > d.blend_width_m) {
      EXPECT_LT((v - p.sac_center_m).norm(), rs + d.grid_step_m) << i;
    }
  }
}

TEST(SidewallAneurysm, DecimatedStaysClosed) {
  SidewallParams params;
  params.target_triangle_count = 4000;
  const SidewallPhantom p = MakeSidewallAneurysm(params);
  ASSERT_TRUE(p.ok()) << p.error;
  const MeshReport r = CheckMesh(p.mesh);
  EXPECT_TRUE(r.IsClosedOutwardWall());
  EXPECT_LE(r.triangle_count, 4000);
  EXPECT_GT(r.triangle_count, 3500);
}

TEST(SidewallAneurysm, InvalidParametersAreRejected) {
  SidewallParams p;
  p.neck_diameter_m = p.sac_diameter_m;
  EXPECT_FALSE(MakeSidewallAneurysm(p).ok());
  p = SidewallParams();
  p.vessel_length_m = 6e-3;
  EXPECT_FALSE(MakeSidewallAneurysm(p).ok());
  p = SidewallParams();
  p.grid_step_m = 1e-3;
  EXPECT_FALSE(MakeSidewallAneurysm(p).ok());
  p = SidewallParams();
  p.vessel_radius_m = -1.0;
  const SidewallPhantom bad = MakeSidewallAneurysm(p);
  EXPECT_FALSE(bad.ok());
  EXPECT_EQ(bad.mesh.triangles.rows(), 0);
  p = SidewallParams();
  p.sac_diameter_m = 20e-3;  // sac centre above the vessel, but the sphere reaches below it
  p.neck_diameter_m = 19.9e-3;
  p.vessel_length_m = 40e-3;
  EXPECT_FALSE(MakeSidewallAneurysm(p).ok());
}

}  // namespace
}  // namespace coilsim::segmentation
