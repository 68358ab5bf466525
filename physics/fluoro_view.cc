#include "physics/fluoro_view.h"

#include <algorithm>
#include <cmath>

namespace coilsim::physics {
namespace {

using Vec2 = Eigen::Vector2d;

Vec2 Project(const ViewFrame& view, const Vec3& x) { return Vec2(view.right.dot(x), view.up.dot(x)); }

// Calls f(pixel index, barycentric weights) for every pixel centre inside the
// projected triangle (a, b, c) (either orientation; centres on an edge count).
template <class F>
void RasterTriangle(const ImageGrid& g, const Vec2& a, const Vec2& b, const Vec2& c, F f) {
  const double area2 = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();
  if (std::abs(area2) < 1e-300) return;
  const double umin = std::min({a.x(), b.x(), c.x()}), umax = std::max({a.x(), b.x(), c.x()});
  const double vmin = std::min({a.y(), b.y(), c.y()}), vmax = std::max({a.y(), b.y(), c.y()});
  const int i0 = std::max(0, static_cast<int>(std::ceil((umin - g.u0_m) / g.pixel_m - 0.5)));
  const int i1 = std::min(g.width - 1, static_cast<int>(std::floor((umax - g.u0_m) / g.pixel_m - 0.5)));
  const int j0 = std::max(0, static_cast<int>(std::ceil((g.v_top_m - vmax) / g.pixel_m - 0.5)));
  const int j1 = std::min(g.height - 1, static_cast<int>(std::floor((g.v_top_m - vmin) / g.pixel_m - 0.5)));
  for (int j = j0; j <= j1; ++j) {
    const double v = g.v_top_m - (j + 0.5) * g.pixel_m;
    for (int i = i0; i <= i1; ++i) {
      const Vec2 p(g.u0_m + (i + 0.5) * g.pixel_m, v);
      const double wa = ((b - p).x() * (c - p).y() - (b - p).y() * (c - p).x()) / area2;
      const double wb = ((c - p).x() * (a - p).y() - (c - p).y() * (a - p).x()) / area2;
      const double wc = 1.0 - wa - wb;
      if (wa >= 0.0 && wb >= 0.0 && wc >= 0.0) f(static_cast<size_t>(j) * g.width + i, wa, wb, wc);
    }
  }
}

// Calls f(pixel index, distance from the axis) for every pixel centre within
// r of the projected segment [a, b].
template <class F>
void RasterCapsule(const ImageGrid& g, const Vec2& a, const Vec2& b, double r, F f) {
  const int i0 = std::max(0, static_cast<int>(std::ceil((std::min(a.x(), b.x()) - r - g.u0_m) / g.pixel_m - 0.5)));
  const int i1 = std::min(g.width - 1, static_cast<int>(std::floor((std::max(a.x(), b.x()) + r - g.u0_m) / g.pixel_m - 0.5)));
  const int j0 = std::max(0, static_cast<int>(std::ceil((g.v_top_m - std::max(a.y(), b.y()) - r) / g.pixel_m - 0.5)));
  const int j1 = std::min(g.height - 1, static_cast<int>(std::floor((g.v_top_m - std::min(a.y(), b.y()) + r) / g.pixel_m - 0.5)));
  const Vec2 ab = b - a;
  const double len2 = ab.squaredNorm();
  for (int j = j0; j <= j1; ++j) {
    const double v = g.v_top_m - (j + 0.5) * g.pixel_m;
    for (int i = i0; i <= i1; ++i) {
      const Vec2 p(g.u0_m + (i + 0.5) * g.pixel_m, v);
      const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
      const double rho = (p - a - t * ab).norm();
      if (rho <= r) f(static_cast<size_t>(j) * g.width + i, rho);
    }
  }
}

template <class F>
void ForEachSegment(const std::vector<CoilCurve>& coils, F f) {
  for (const CoilCurve& coil : coils) {
    for (size_t e = 0; e + 1 < coil.nodes_m.size(); ++e) {
      if (e < coil.skip_element.size() && coil.skip_element[e]) continue;
      f(coil.nodes_m[e], coil.nodes_m[e + 1], 0.5 * coil.primary_diameter_m);
    }
  }
}

}  // namespace

ViewFrame ViewFromDirection(const Vec3& beam, const Vec3& up_hint) {
  ViewFrame view;
  view.beam = beam.normalized();
  Vec3 up = up_hint - up_hint.dot(view.beam) * view.beam;
  if (up.norm() < 1e-9) {
    const Vec3 other = std::abs(view.beam.y()) < 0.9 ? Vec3(-Vec3::UnitY()) : Vec3(Vec3::UnitZ());
    up = other - other.dot(view.beam) * view.beam;
  }
  view.up = up.normalized();
  view.right = view.up.cross(view.beam);
  return view;
}

ViewFrame ViewFromCArm(double lao_rad, double cra_rad) {
  const Vec3 beam(std::sin(lao_rad) * std::cos(cra_rad), -std::cos(lao_rad) * std::cos(cra_rad), std::sin(cra_rad));
  return ViewFromDirection(beam, Vec3::UnitZ());
}

ImageGrid GridAroundSac(const SacGeometry& sac, const ViewFrame& view, double pixel_m, double margin_m) {
  ImageGrid g;
  g.pixel_m = pixel_m;
  if (sac.wall.empty()) return g;
  Vec2 lo = Project(view, sac.wall[0].a_m), hi = lo;
  for (const Triangle& t : sac.wall) {
    for (const Vec3* x : {&t.a_m, &t.b_m, &t.c_m}) {
      lo = lo.cwiseMin(Project(view, *x));
      hi = hi.cwiseMax(Project(view, *x));
    }
  }
  g.u0_m = lo.x() - margin_m;
  g.v_top_m = hi.y() + margin_m;
  g.width = static_cast<int>(std::ceil((hi.x() - lo.x() + 2.0 * margin_m) / pixel_m));
  g.height = static_cast<int>(std::ceil((hi.y() - lo.y() + 2.0 * margin_m) / pixel_m));
  return g;
}

FluoroProjection ProjectView(const SacGeometry& sac, const std::vector<CoilCurve>& coils, const ViewFrame& view,
                             const ImageGrid& grid) {
  FluoroProjection out;
  out.grid = grid;
  out.sac_mask.assign(grid.size(), 0);
  out.coil_mask.assign(grid.size(), 0);
  for (const Triangle& t : sac.wall) {
    RasterTriangle(grid, Project(view, t.a_m), Project(view, t.b_m), Project(view, t.c_m),
                   [&](size_t k, double, double, double) { out.sac_mask[k] = 1; });
  }
  ForEachSegment(coils, [&](const Vec3& a, const Vec3& b, double r) {
    RasterCapsule(grid, Project(view, a), Project(view, b), r, [&](size_t k, double) { out.coil_mask[k] = 1; });
  });
  size_t sac_pixels = 0, covered = 0;
  for (size_t k = 0; k < grid.size(); ++k) {
    sac_pixels += out.sac_mask[k];
    covered += out.sac_mask[k] & out.coil_mask[k];
  }
  out.sac_area_m2 = static_cast<double>(sac_pixels) * grid.pixel_m * grid.pixel_m;
  out.cesr_2d = sac_pixels > 0 ? static_cast<double>(covered) / static_cast<double>(sac_pixels) : 0.0;
  return out;
}

std::vector<float> LumenThickness(const WallMesh& wall, const ViewFrame& view, const ImageGrid& grid) {
  std::vector<double> sum(grid.size(), 0.0);
  for (const Eigen::Vector3i& f : wall.triangles) {
    const Vec3& a = wall.vertices_m[f[0]];
    const Vec3& b = wall.vertices_m[f[1]];
    const Vec3& c = wall.vertices_m[f[2]];
    const double facing = (b - a).cross(c - a).dot(view.beam);
    if (facing == 0.0) continue;
    const double sign = facing > 0.0 ? 1.0 : -1.0;  // > 0: the ray leaves the lumen here
    const double da = view.beam.dot(a), db = view.beam.dot(b), dc = view.beam.dot(c);
    RasterTriangle(grid, Project(view, a), Project(view, b), Project(view, c),
                   [&](size_t k, double wa, double wb, double wc) { sum[k] += sign * (wa * da + wb * db + wc * dc); });
  }
  std::vector<float> out(grid.size());
  for (size_t k = 0; k < grid.size(); ++k) out[k] = static_cast<float>(std::max(0.0, sum[k]));
  return out;
}

std::vector<float> CoilThickness(const std::vector<CoilCurve>& coils, const ViewFrame& view, const ImageGrid& grid) {
  std::vector<float> out(grid.size(), 0.0f);
  ForEachSegment(coils, [&](const Vec3& a, const Vec3& b, double r) {
    RasterCapsule(grid, Project(view, a), Project(view, b), r, [&](size_t k, double rho) {
      out[k] = std::max(out[k], static_cast<float>(2.0 * std::sqrt(std::max(0.0, r * r - rho * rho))));
    });
  });
  return out;
}

}  // namespace coilsim::physics
