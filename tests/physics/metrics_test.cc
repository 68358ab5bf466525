// Clinical metrics (physics/metrics.h, fluoro_view.h) against answers worked
// out by hand: sphere and cap volumes, the strip covered by a straight coil on
// a flat wall, the band covered on a neck disc and in a projected disc.
#include "physics/metrics.h"

#include <cmath>

#include <gtest/gtest.h>

#include "physics/fluoro_view.h"

namespace coilsim::physics {
namespace {

constexpr double kD = 0.254e-3;  // m, wire diameter

// A latitude-longitude sphere of radius r (m) centred at the origin, inscribed,
// triangles oriented outwards (rings x segments quads, split in two).
WallMesh UvSphere(double r, int rings, int segments) {
  WallMesh m;
  m.vertices_m.push_back(Vec3(0, 0, -r));
  for (int i = 1; i < rings; ++i) {
    const double theta = M_PI * i / rings;  // from the south pole
    for (int j = 0; j < segments; ++j) {
      const double phi = 2.0 * M_PI * j / segments;
      m.vertices_m.push_back(r * Vec3(std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), -std::cos(theta)));
    }
  }
  m.vertices_m.push_back(Vec3(0, 0, r));
  const int north = static_cast<int>(m.vertices_m.size()) - 1;
  auto ring = [&](int i, int j) { return 1 + (i - 1) * segments + (j % segments); };
  auto add = [&](int a, int b, int c) {
    const Vec3 &pa = m.vertices_m[a], &pb = m.vertices_m[b], &pc = m.vertices_m[c];
    if ((pb - pa).cross(pc - pa).dot(pa + pb + pc) > 0.0) m.triangles.emplace_back(a, b, c);
    else m.triangles.emplace_back(a, c, b);
  };
  for (int j = 0; j < segments; ++j) {
    add(0, ring(1, j), ring(1, j + 1));
    add(north, ring(rings - 1, j), ring(rings - 1, j + 1));
    for (int i = 1; i + 1 < rings; ++i) {
      add(ring(i, j), ring(i + 1, j), ring(i + 1, j + 1));
      add(ring(i, j), ring(i + 1, j + 1), ring(i, j + 1));
    }
  }
  return m;
}

// A flat square wall of side s (m) in the plane z = 0, normal -z (out of the
// lumen, which is above it).
WallMesh FlatSquare(double s) {
  WallMesh m;
  const double h = 0.5 * s;
  m.vertices_m = {Vec3(-h, -h, 0), Vec3(h, -h, 0), Vec3(h, h, 0), Vec3(-h, h, 0)};
  m.triangles = {Eigen::Vector3i(0, 2, 1), Eigen::Vector3i(0, 3, 2)};
  return m;
}

CoilCurve Straight(const Vec3& a, const Vec3& b, int elements) {
  CoilCurve c;
  c.primary_diameter_m = kD;
  for (int k = 0; k <= elements; ++k) c.nodes_m.push_back(a + (b - a) * (static_cast<double>(k) / elements));
  return c;
}

// Area of the band |y| <= a of a disc of radius r.
double BandInDisc(double a, double r) { return 2.0 * (a * std::sqrt(r * r - a * a) + r * r * std::asin(a / r)); }

TEST(Metrics, SphereVolumeAndArea) {
  const double r = 3e-3;
  // The plane just below the south pole: the sac is the whole sphere.
  const SacGeometry sac = BuildSac(UvSphere(r, 64, 128), Vec3(0, 0, -r - 1e-6), Vec3::UnitZ());
  EXPECT_NEAR(sac.volume_m3 / (4.0 / 3.0 * M_PI * r * r * r), 1.0, 5e-3);
  EXPECT_NEAR(sac.wall_area_m2 / (4.0 * M_PI * r * r), 1.0, 5e-3);
  EXPECT_NEAR(sac.neck_area_m2, 0.0, 1e-15);
  EXPECT_TRUE(sac.neck_edges_m.empty());
}

TEST(Metrics, ClippedCapVolumeAndNeckArea) {
  const double r = 3e-3, h = 2e-3;  // cap height h above the plane z = r - h
  const SacGeometry sac = BuildSac(UvSphere(r, 64, 128), Vec3(0, 0, r - h), Vec3(0, 0, 2.0));
  EXPECT_NEAR(sac.volume_m3 / (M_PI * h * h * (3.0 * r - h) / 3.0), 1.0, 5e-3);
  EXPECT_NEAR(sac.wall_area_m2 / (2.0 * M_PI * r * h), 1.0, 5e-3);
  EXPECT_NEAR(sac.neck_area_m2 / (M_PI * (r * r - (r - h) * (r - h))), 1.0, 5e-3);
  EXPECT_EQ(sac.neck_edges_m.size(), 2u * 128u);  // the plane cuts one band of quads
}

// A straight coil of length L lying on the flat wall (axis at d/2): the wall
// within d/2 + delta of the axis is a stadium of half-width
// w = sqrt((d/2 + delta)^2 - (d/2)^2): area 2 w L + pi w^2.
TEST(Metrics, StraightCoilOnAFlatWallCoversAStrip) {
  const double side = 10e-3, length = 6e-3;
  const SacGeometry sac = BuildSac(FlatSquare(side), Vec3(0, 0, -1e-3), Vec3::UnitZ());
  const MetricsParams params;
  // At 20 degrees to the sub-triangles' rows, so that the strip's edges do
  // not line up with the samples (aligned, the error can reach half a row of
  // samples along each edge: 0.4 % here).
  const Vec3 half = 0.5 * length * Vec3(std::cos(0.35), std::sin(0.35), 0.0);
  const Vec3 mid(0.2e-3, 0.3e-3, 0.5 * kD);
  const CoilCurve coil = Straight(mid - half, mid + half, 12);
  const SacMetrics m = ComputeMetrics(sac, {coil}, params);
  const double R = 0.5 * kD + params.coverage_distance_m;
  const double w = std::sqrt(R * R - 0.25 * kD * kD);
  const double expected = (2.0 * w * length + M_PI * w * w) / (side * side);
  EXPECT_NEAR(m.cesr / expected, 1.0, 2e-3) << "cesr " << m.cesr << " expected " << expected;
  EXPECT_NEAR(m.coils[0].cesr, m.cesr, 1e-15);
  EXPECT_NEAR(m.coils[0].cumulative_cesr, m.cesr, 1e-15);
  // Two copies of the coil: each alone covers the strip, the union too.
  const SacMetrics two = ComputeMetrics(sac, {coil, coil}, params);
  EXPECT_NEAR(two.cesr, m.cesr, 1e-15);
  EXPECT_NEAR(two.coils[1].cesr, m.cesr, 1e-15);
  EXPECT_NEAR(two.coils[1].cumulative_cesr, m.cesr, 1e-15);
}

TEST(Metrics, EmptySacGivesZero) {
  const double r = 3e-3;
  // No coil in a sphere.
  const SacGeometry sac = BuildSac(UvSphere(r, 32, 64), Vec3(0, 0, -r - 1e-6), Vec3::UnitZ());
  const SacMetrics none = ComputeMetrics(sac, {}, MetricsParams{});
  EXPECT_EQ(none.cesr, 0.0);
  EXPECT_EQ(none.packing_density, 0.0);
  EXPECT_EQ(none.neck_coverage, 0.0);
  // A plane above the whole wall: no sac at all, a coil present; zero, no NaN.
  const SacGeometry empty = BuildSac(UvSphere(r, 32, 64), Vec3(0, 0, 2 * r), Vec3::UnitZ());
  EXPECT_TRUE(empty.wall.empty());
  const SacMetrics m = ComputeMetrics(empty, {Straight(Vec3(0, 0, 0), Vec3(1e-3, 0, 0), 4)}, MetricsParams{});
  EXPECT_EQ(m.cesr, 0.0);
  EXPECT_EQ(m.packing_density, 0.0);
  EXPECT_EQ(m.neck_coverage, 0.0);
}

TEST(Metrics, PackingDensityCountsOnlyTheLengthInsideTheSac) {
  const double r = 3e-3;
  const SacGeometry hemi = BuildSac(UvSphere(r, 64, 128), Vec3(0, 0, 0), Vec3::UnitZ());
  const MetricsParams params;
  // Below the neck plane, inside the sphere: outside the sac.
  EXPECT_EQ(ComputeMetrics(hemi, {Straight(Vec3(-1e-3, 0, -1e-3), Vec3(1e-3, 0, -1e-3), 10)}, params).packing_density, 0.0);
  // Beyond the plane but outside the sphere.
  EXPECT_EQ(ComputeMetrics(hemi, {Straight(Vec3(-8e-3, 0, 1e-3), Vec3(-4e-3, 0, 1e-3), 10)}, params).packing_density, 0.0);
  // Along the axis from z = -2 mm to +4 mm: inside for 0 < z < r (the pole is at
  // r within the mesh's exact vertex), 25 elements of 0.24 mm, 8 pieces each.
  const SacMetrics m = ComputeMetrics(hemi, {Straight(Vec3(0, 0, -2e-3), Vec3(0, 0, 4e-3), 25)}, params);
  EXPECT_NEAR(m.coils[0].length_inside_m, r, 6e-3 / 25 / 8);
  EXPECT_NEAR(m.packing_density, M_PI * 0.25 * kD * kD * m.coils[0].length_inside_m / hemi.volume_m3, 1e-15);
  EXPECT_NEAR(m.packing_density / (M_PI * 0.25 * kD * kD * r / (2.0 / 3.0 * M_PI * r * r * r)), 1.0, 0.01);
}

// A straight coil across the middle of the neck disc of a hemisphere, in the
// neck plane: it covers the band |y| <= d/2 + delta of the disc.
TEST(Metrics, NeckCoverageOfACoilAcrossTheNeck) {
  const double r = 3e-3;
  const SacGeometry hemi = BuildSac(UvSphere(r, 64, 128), Vec3(0, 0, 0), Vec3::UnitZ());
  const MetricsParams params;
  const SacMetrics m = ComputeMetrics(hemi, {Straight(Vec3(-4e-3, 0, 0), Vec3(4e-3, 0, 0), 16)}, params);
  const double a = 0.5 * kD + params.coverage_distance_m;
  EXPECT_NEAR(m.neck_coverage / (BandInDisc(a, r) / (M_PI * r * r)), 1.0, 0.01);
  EXPECT_GT(m.neck_samples, 10000);
}

TEST(FluoroView, CArmConvention) {
  const ViewFrame ap = ViewFromCArm(0.0, 0.0);
  EXPECT_TRUE(ap.beam.isApprox(-Vec3::UnitY()));
  EXPECT_TRUE(ap.right.isApprox(Vec3::UnitX()));
  EXPECT_TRUE(ap.up.isApprox(Vec3::UnitZ()));
  const ViewFrame lao90 = ViewFromCArm(M_PI / 2, 0.0);  // detector at the patient's left
  EXPECT_TRUE(lao90.beam.isApprox(Vec3::UnitX()));
  EXPECT_TRUE(lao90.right.isApprox(Vec3::UnitY()));   // posterior to the right
  const ViewFrame cra30 = ViewFromCArm(0.0, M_PI / 6);
  EXPECT_TRUE(cra30.beam.isApprox(Vec3(0, -std::cos(M_PI / 6), 0.5)));
  EXPECT_NEAR(cra30.up.dot(cra30.beam), 0.0, 1e-15);
}

// AP view of a whole sphere with a straight coil along x through the centre:
// the projected coil covers the band |z| <= d/2 of the projected disc. Pixel
// error bound: half a pixel along the band's and the disc's outlines.
TEST(FluoroView, TwoDimensionalCesrOfABandAcrossADisc) {
  const double r = 3e-3, pixel = 5e-6;
  const WallMesh sphere = UvSphere(r, 64, 128);
  const SacGeometry sac = BuildSac(sphere, Vec3(0, 0, -r - 1e-6), Vec3::UnitZ());
  const ViewFrame view = ViewFromCArm(0.0, 0.0);
  const ImageGrid grid = GridAroundSac(sac, view, pixel, 0.2e-3);
  const FluoroProjection p = ProjectView(sac, {Straight(Vec3(-4e-3, 0, 0), Vec3(4e-3, 0, 0), 16)}, view, grid);
  const double expected = BandInDisc(0.5 * kD, r) / (M_PI * r * r);
  const double bound = 0.5 * pixel * (4.0 * r + 2.0 * M_PI * r) / (M_PI * r * r);
  EXPECT_NEAR(p.cesr_2d, expected, bound) << "2D CESR " << p.cesr_2d << " expected " << expected;
  EXPECT_NEAR(p.sac_area_m2 / (M_PI * r * r), 1.0, 3e-3);
  // The lumen chord through the centre is the diameter; the wire's is d.
  const std::vector<float> lumen = LumenThickness(sphere, view, grid);
  const std::vector<float> wire = CoilThickness({Straight(Vec3(-4e-3, 0, 0), Vec3(4e-3, 0, 0), 16)}, view, grid);
  float lumen_max = 0.0f, wire_max = 0.0f;
  for (size_t k = 0; k < grid.size(); ++k) {
    lumen_max = std::max(lumen_max, lumen[k]);
    wire_max = std::max(wire_max, wire[k]);
  }
  EXPECT_NEAR(lumen_max, 2.0 * r, 2e-3 * r);
  EXPECT_NEAR(wire_max, kD, 1e-3 * kD);
}

}  // namespace
}  // namespace coilsim::physics
