// The metrics in the batch result (server/metrics_report.h) on the shipped
// sphere case with a coil placed by hand, and the coil catalogue's
// first-coil recommendation (server/coil_catalogue.h).
#include "server/metrics_report.h"

#include <cmath>
#include <cstdio>
#include <fstream>

#include <gtest/gtest.h>

#include "server/coil_catalogue.h"

namespace coilsim::server {
namespace {

using nlohmann::json;

Case SphereCase() {
  Case c;
  std::string error;
  EXPECT_TRUE(LoadCase(std::string(COILSIM_CASES_DIR) + "/sphere-3d.json", &c, &error)) << error;
  return c;
}

// A circle of radius rho in the sphere's equatorial plane, against the wall.
physics::CoilCurve Ring(double rho, double d, int n) {
  physics::CoilCurve ring;
  ring.primary_diameter_m = d;
  for (int k = 0; k <= n; ++k) {
    const double t = 2.0 * M_PI * k / n;
    ring.nodes_m.emplace_back(rho * std::cos(t), rho * std::sin(t), 0.0);
  }
  return ring;
}

// Ring of radius rho = r - d/2 on the equator of the sphere of radius r: the
// wall within R = d/2 + delta of it is the band |latitude| <= phi with
// cos phi = (r^2 + rho^2 - R^2) / (2 r rho), a share sin(phi) of the sphere.
// In the AP view it projects onto the band |z| <= d/2 of the disc.
TEST(MetricsReport, EquatorialRingInTheSphereCase) {
  const Case c = SphereCase();
  const double r = 3e-3, d = 0.254e-3, rho = r - 0.5 * d;
  MetricsOptions options;
  const json m = MetricsReport(c, {Ring(rho, d, 400)}, options);
  const double R = 0.5 * d + options.params.coverage_distance_m;
  const double phi = std::acos((r * r + rho * rho - R * R) / (2.0 * r * rho));
  EXPECT_NEAR(m["cesr"].get<double>() / std::sin(phi), 1.0, 0.02);
  const double a = 0.5 * d;
  const double band = 2.0 * (a * std::sqrt(r * r - a * a) + r * r * std::asin(a / r)) / (M_PI * r * r);
  EXPECT_NEAR(m["cesr_2d"].get<double>() / band, 1.0, 0.03);
  const double volume = m["metrics"]["sac_volume_m3"].get<double>();
  EXPECT_NEAR(volume / (4.0 / 3.0 * M_PI * r * r * r), 1.0, 5e-3);
  EXPECT_NEAR(m["packing_density"].get<double>(), M_PI * a * a * 2.0 * M_PI * rho / volume, 1e-3 * m["packing_density"].get<double>());
  EXPECT_TRUE(m["neck_coverage"].is_null());  // closed sphere: no neck area
  EXPECT_EQ(m["cesr_per_coil"].size(), 1u);
}

// The shipped ellipsoid case (5 x 5 x 8 mm, long axis z, neck plane at the
// bottom pole): the sac volume against pi/6 abc within 0.5 % at the case's
// subdivision level (the inscribed mesh falls short by 0.22 % at s = 4,
// tests/segmentation/phantom_mesh_test.cc), dome height and width against the
// axes, and the same equatorial ring as above (the equator is a circle of
// radius a/2 in the plane z = 0) covering the band where the wall is within
// R = d/2 + delta of it.
TEST(MetricsReport, EllipsoidCaseSacAndEquatorialRing) {
  Case c;
  std::string error;
  ASSERT_TRUE(LoadCase(std::string(COILSIM_CASES_DIR) + "/ellipsoid-3d.json", &c, &error)) << error;
  const double a = 5e-3, b = 5e-3, h = 8e-3, d = 0.254e-3;
  const double rho = 0.5 * a - 0.5 * d;
  MetricsOptions options;
  const json m = MetricsReport(c, {Ring(rho, d, 400)}, options);
  const double exact = M_PI / 6.0 * a * b * h;
  const double volume = m["metrics"]["sac_volume_m3"].get<double>();
  EXPECT_NEAR(volume / exact, 1.0, 5e-3);
  EXPECT_LT(volume, exact);  // inscribed
  EXPECT_NEAR(m["metrics"]["dome_height_m"].get<double>(), h, 1e-9);
  // The width is searched over directions 1 degree apart; the equator is a circle.
  EXPECT_NEAR(m["metrics"]["dome_width_m"].get<double>(), a, 0.01 * a);
  EXPECT_TRUE(m["neck_coverage"].is_null());  // closed: the plane touches the pole
  EXPECT_NEAR(m["packing_density"].get<double>(), M_PI * 0.25 * d * d * 2.0 * M_PI * rho / volume,
              1e-3 * m["packing_density"].get<double>());
  // Covered band: the wall points of the meridian ellipse (r, z) = (a/2 cos t, h/2 sin t)
  // within R of the ring (rho, 0); its area by the surface-of-revolution integral
  // 2 pi r ds, over the closed-form ellipsoid area (numerical quadrature, fine steps).
  const double R = 0.5 * d + options.params.coverage_distance_m;
  const int n = 200000;
  double covered = 0.0, total = 0.0;
  for (int k = 0; k < n; ++k) {
    const double t = -0.5 * M_PI + M_PI * (k + 0.5) / n;
    const double r = 0.5 * a * std::cos(t), z = 0.5 * h * std::sin(t);
    const double ds = std::hypot(0.5 * a * std::sin(t), 0.5 * h * std::cos(t)) * M_PI / n;
    const double band = 2.0 * M_PI * r * ds;
    total += band;
    if (std::hypot(r - rho, z) <= R) covered += band;
  }
  EXPECT_NEAR(m["cesr"].get<double>() / (covered / total), 1.0, 0.02);
}

TEST(MetricsReport, UndeployedCoilAndFreeSpaceGiveZeroOrNull) {
  const Case c = SphereCase();
  physics::SimData data;
  std::string error;
  ASSERT_TRUE(physics::MakeSimData(c.model, c.tip, &data, &error)) << error;
  json result;
  AddMetrics(c, data, MetricsOptions{}, &result);  // the coil is still in the catheter
  EXPECT_EQ(result["cesr"].get<double>(), 0.0);
  EXPECT_EQ(result["packing_density"].get<double>(), 0.0);
  Case free_space = c;
  free_space.wall_mesh = physics::WallMesh{};
  const json none = MetricsReport(free_space, {Ring(1e-3, 0.254e-3, 40)}, MetricsOptions{});
  for (const char* key : {"cesr", "cesr_2d", "packing_density", "neck_coverage"}) EXPECT_TRUE(none[key].is_null()) << key;
}

TEST(MetricsReport, WritesTheFluoroscopicPicture) {
  const Case c = SphereCase();
  MetricsOptions options;
  options.fluoro_png = ::testing::TempDir() + "coilsim_fluoro_test.png";
  std::string error;
  ASSERT_TRUE(ParseMetricsFlag("--view-lao-deg", "30", &options, &error)) << error;
  EXPECT_FALSE(ParseMetricsFlag("--view-cra-deg", "95", &options, &error));
  EXPECT_FALSE(ParseMetricsFlag("--coverage-distance-mm", "x", &options, &error));
  const json m = MetricsReport(c, {Ring(2.8e-3, 0.254e-3, 200)}, options);
  EXPECT_EQ(m["metrics"].value("fluoro_png", ""), options.fluoro_png);
  std::ifstream in(options.fluoro_png, std::ios::binary);
  char magic[8] = {};
  in.read(magic, 8);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  std::remove(options.fluoro_png.c_str());
}

TEST(CoilCatalogue, ShippedCatalogueLoadsAndRecommendsA3DFramingCoil) {
  std::vector<CatalogueCoil> catalogue;
  std::string error;
  ASSERT_TRUE(LoadCatalogue(COILSIM_CATALOGUE, &catalogue, &error)) << error;
  for (const CatalogueCoil& coil : catalogue) EXPECT_FALSE(coil.source.empty()) << coil.family;
  // 6 mm dome, 4 mm neck: a 6 mm 3D coil, the longest of its family.
  const Recommendation r = RecommendFirstCoil(catalogue, {6e-3, 6e-3, 4e-3, 4.0 / 3.0 * M_PI * 27e-9});
  ASSERT_TRUE(r.found);
  EXPECT_EQ(r.coil.shape, "3d");
  EXPECT_DOUBLE_EQ(r.coil.loop_diameter_m, 6e-3);
  for (const CatalogueCoil& coil : catalogue) {
    if (coil.family == r.coil.family && coil.loop_diameter_m == 6e-3) {
      EXPECT_LE(coil.length_m, r.coil.length_m);
    }
  }
  EXPECT_GE(r.reasons.size(), 4u);
  // A neck wider than the dome's 6 mm size rules the 6 mm coils out.
  const Recommendation wide = RecommendFirstCoil(catalogue, {6e-3, 6e-3, 6.5e-3, 0.0});
  ASSERT_TRUE(wide.found);
  EXPECT_GT(wide.coil.loop_diameter_m, 6.5e-3);
}

TEST(CoilCatalogue, HelicalOnlyCatalogueAndBadFiles) {
  std::vector<CatalogueCoil> catalogue;
  std::string error;
  ASSERT_TRUE(ParseCatalogue(json::parse(R"({"families": [{"family": "H", "shape": "helical",
      "primary_diameter_mm": 0.254, "sizes_mm_cm": [[4, 8], [5, 10]], "source": "test"}]})"), &catalogue, &error)) << error;
  const Recommendation r = RecommendFirstCoil(catalogue, {5e-3, 5e-3, 3e-3, 0.0});
  ASSERT_TRUE(r.found);
  EXPECT_EQ(r.coil.shape, "helical");
  EXPECT_DOUBLE_EQ(r.coil.loop_diameter_m, 5e-3);
  EXPECT_FALSE(ParseCatalogue(json::parse(R"({"families": [{"family": "X", "shape": "spiral",
      "primary_diameter_mm": 0.254, "sizes_mm_cm": [[4, 8]]}]})"), &catalogue, &error));
  EXPECT_NE(error.find("shape"), std::string::npos);
  EXPECT_FALSE(ParseCatalogue(json::parse(R"({"families": [{"family": "X", "shape": "3d",
      "primary_diameter_mm": 0.254, "sizes_mm_cm": [[4, -8]]}]})"), &catalogue, &error));
  EXPECT_NE(error.find("sizes_mm_cm"), std::string::npos);
}

}  // namespace
}  // namespace coilsim::server
