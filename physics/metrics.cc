#include "physics/metrics.h"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace coilsim::physics {
namespace {

// Two unit vectors completing the unit n to a right-handed frame (e1, e2, n).
void PlaneBasis(const Vec3& n, Vec3* e1, Vec3* e2) {
  const Vec3 helper = std::abs(n.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  *e1 = n.cross(helper).normalized();
  *e2 = n.cross(*e1);
}

// A centreline segment inflated to the covering radius d / 2 + delta.
struct Seg {
  Vec3 a, b;
  double radius_m;
  int coil;
};

// A dense uniform grid over a box; each cell lists the segments whose
// inflated bounding box overlaps it. Cells are at least `cell_m` wide and at
// most ~2e6 in number.
class SegmentGrid {
 public:
  SegmentGrid(const std::vector<Seg>& segs, const Vec3& lo_m, const Vec3& hi_m, double cell_m) : lo_(lo_m) {
    const Vec3 extent = (hi_m - lo_m).cwiseMax(Vec3::Constant(1e-9));
    cell_ = std::max(cell_m, std::cbrt(extent.prod() / 2e6));
    for (int k = 0; k < 3; ++k) dims_[k] = std::max(1, static_cast<int>(std::ceil(extent[k] / cell_)));
    cells_.resize(static_cast<size_t>(dims_[0]) * dims_[1] * dims_[2]);
    for (size_t s = 0; s < segs.size(); ++s) {
      const Vec3 r = Vec3::Constant(segs[s].radius_m);
      const Vec3 smin = segs[s].a.cwiseMin(segs[s].b) - r;
      const Vec3 smax = segs[s].a.cwiseMax(segs[s].b) + r;
      int i0[3], i1[3];
      bool outside = false;
      for (int k = 0; k < 3; ++k) {
        i0[k] = std::max(0, static_cast<int>(std::floor((smin[k] - lo_[k]) / cell_)));
        i1[k] = std::min(dims_[k] - 1, static_cast<int>(std::floor((smax[k] - lo_[k]) / cell_)));
        if (i0[k] > i1[k]) outside = true;
      }
      if (outside) continue;
      for (int x = i0[0]; x <= i1[0]; ++x)
        for (int y = i0[1]; y <= i1[1]; ++y)
          for (int z = i0[2]; z <= i1[2]; ++z) cells_[Index(x, y, z)].push_back(static_cast<int>(s));
    }
  }

  // The segments listed in p's cell (empty outside the grid).
  const std::vector<int>& Near(const Vec3& p) const {
    int i[3];
    for (int k = 0; k < 3; ++k) {
      i[k] = static_cast<int>(std::floor((p[k] - lo_[k]) / cell_));
      if (i[k] < 0 || i[k] >= dims_[k]) return empty_;
    }
    return cells_[Index(i[0], i[1], i[2])];
  }

 private:
  size_t Index(int x, int y, int z) const { return (static_cast<size_t>(x) * dims_[1] + y) * dims_[2] + z; }
  Vec3 lo_;
  double cell_ = 1.0;
  int dims_[3] = {1, 1, 1};
  std::vector<std::vector<int>> cells_;
  std::vector<int> empty_;
};

std::vector<Seg> Segments(const std::vector<CoilCurve>& coils, double delta_m) {
  std::vector<Seg> segs;
  for (size_t c = 0; c < coils.size(); ++c) {
    const CoilCurve& coil = coils[c];
    for (size_t e = 0; e + 1 < coil.nodes_m.size(); ++e) {
      if (e < coil.skip_element.size() && coil.skip_element[e]) continue;
      segs.push_back({coil.nodes_m[e], coil.nodes_m[e + 1], 0.5 * coil.primary_diameter_m + delta_m, static_cast<int>(c)});
    }
  }
  return segs;
}

struct Sample {
  Vec3 x_m;
  double weight_m2;
};

// Coverage of weighted samples: area covered by each coil alone, and by
// coils 0..i together (through the lowest-index coil covering each sample).
struct Coverage {
  std::vector<double> alone_m2, cumulative_m2;
  double total_m2 = 0.0, covered_m2 = 0.0;
};

Coverage Cover(const std::vector<Sample>& samples, const std::vector<Seg>& segs, int coil_count) {
  Coverage out;
  out.alone_m2.assign(coil_count, 0.0);
  out.cumulative_m2.assign(coil_count, 0.0);
  if (samples.empty()) return out;
  Vec3 lo = samples[0].x_m, hi = samples[0].x_m;
  double max_radius = 0.0;
  for (const Sample& s : samples) {
    lo = lo.cwiseMin(s.x_m);
    hi = hi.cwiseMax(s.x_m);
  }
  for (const Seg& s : segs) max_radius = std::max(max_radius, s.radius_m);
  const SegmentGrid grid(segs, lo, hi + Vec3::Constant(1e-12), std::max(max_radius, 1e-6));
  std::vector<int> stamp(coil_count, -1);
  std::vector<double> first_cover(coil_count, 0.0);
  for (size_t i = 0; i < samples.size(); ++i) {
    const Sample& s = samples[i];
    out.total_m2 += s.weight_m2;
    int first = coil_count;
    for (int k : grid.Near(s.x_m)) {
      const Seg& g = segs[k];
      if (stamp[g.coil] == static_cast<int>(i)) continue;
      if (PointSegmentDistance(s.x_m, g.a, g.b) <= g.radius_m) {
        stamp[g.coil] = static_cast<int>(i);
        out.alone_m2[g.coil] += s.weight_m2;
        first = std::min(first, g.coil);
      }
    }
    if (first < coil_count) {
      first_cover[first] += s.weight_m2;
      out.covered_m2 += s.weight_m2;
    }
  }
  double running = 0.0;
  for (int c = 0; c < coil_count; ++c) {
    running += first_cover[c];
    out.cumulative_m2[c] = running;
  }
  return out;
}

// Centroids of the k^2 congruent sub-triangles of every sac-wall triangle.
std::vector<Sample> WallSamples(const SacGeometry& sac, double spacing_m) {
  std::vector<Sample> samples;
  for (const Triangle& t : sac.wall) {
    const double area = 0.5 * (t.b_m - t.a_m).cross(t.c_m - t.a_m).norm();
    if (!(area > 0.0)) continue;
    const double longest = std::max({(t.b_m - t.a_m).norm(), (t.c_m - t.b_m).norm(), (t.a_m - t.c_m).norm()});
    const int k = std::max(1, static_cast<int>(std::ceil(longest / spacing_m)));
    const Vec3 du = (t.b_m - t.a_m) / k, dv = (t.c_m - t.a_m) / k;
    const double w = area / (static_cast<double>(k) * k);
    for (int i = 0; i < k; ++i) {
      for (int j = 0; i + j < k; ++j) {
        const Vec3 corner = t.a_m + i * du + j * dv;
        samples.push_back({corner + (du + dv) / 3.0, w});                    // upward sub-triangle
        if (i + j < k - 1) samples.push_back({corner + 2.0 * (du + dv) / 3.0, w});  // downward one
      }
    }
  }
  return samples;
}

// Grid points of the neck region (even-odd rule on the cut edges).
std::vector<Sample> NeckSamples(const SacGeometry& sac, double spacing_m) {
  std::vector<Sample> samples;
  if (sac.neck_edges_m.empty() || !(sac.neck_area_m2 > 0.0)) return samples;
  Vec3 e1, e2;
  PlaneBasis(sac.neck_normal, &e1, &e2);
  std::vector<Eigen::Vector4d> edges;  // (u0, v0, u1, v1)
  double umin = 1e300, umax = -1e300, vmin = 1e300, vmax = -1e300;
  for (const auto& [p, q] : sac.neck_edges_m) {
    const Eigen::Vector4d e(e1.dot(p - sac.neck_point_m), e2.dot(p - sac.neck_point_m), e1.dot(q - sac.neck_point_m),
                            e2.dot(q - sac.neck_point_m));
    edges.push_back(e);
    umin = std::min({umin, e[0], e[2]});
    umax = std::max({umax, e[0], e[2]});
    vmin = std::min({vmin, e[1], e[3]});
    vmax = std::max({vmax, e[1], e[3]});
  }
  const int nu = static_cast<int>(std::ceil((umax - umin) / spacing_m));
  const int nv = static_cast<int>(std::ceil((vmax - vmin) / spacing_m));
  for (int j = 0; j < nv; ++j) {
    const double v = vmin + (j + 0.5) * spacing_m;
    for (int i = 0; i < nu; ++i) {
      const double u = umin + (i + 0.5) * spacing_m;
      bool inside = false;
      for (const Eigen::Vector4d& e : edges) {
        if ((e[1] > v) == (e[3] > v)) continue;
        const double cross_u = e[0] + (v - e[1]) / (e[3] - e[1]) * (e[2] - e[0]);
        if (cross_u > u) inside = !inside;
      }
      if (inside) samples.push_back({sac.neck_point_m + u * e1 + v * e2, spacing_m * spacing_m});
    }
  }
  return samples;
}

// Moller-Trumbore: whether the ray o + t d (t > 0) crosses the triangle.
bool RayHits(const Vec3& o, const Vec3& d, const Triangle& t) {
  const Vec3 e1 = t.b_m - t.a_m, e2 = t.c_m - t.a_m;
  const Vec3 p = d.cross(e2);
  const double det = e1.dot(p);
  if (std::abs(det) < 1e-30) return false;
  const double inv = 1.0 / det;
  const Vec3 s = o - t.a_m;
  const double u = s.dot(p) * inv;
  if (u < 0.0 || u > 1.0) return false;
  const Vec3 q = s.cross(e1);
  const double v = d.dot(q) * inv;
  if (v < 0.0 || u + v > 1.0) return false;
  return e2.dot(q) * inv > 0.0;
}

}  // namespace

double PointSegmentDistance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double len2 = ab.squaredNorm();
  const double t = len2 > 0.0 ? std::clamp((p - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
  return (p - (a + t * ab)).norm();
}

SacGeometry BuildSac(const WallMesh& wall, const Vec3& neck_point_m, const Vec3& neck_normal) {
  SacGeometry sac;
  sac.neck_point_m = neck_point_m;
  if (!(neck_normal.norm() > 0.0)) return sac;
  const Vec3 n = neck_normal.normalized();
  sac.neck_normal = n;
  Vec3 vector_area = Vec3::Zero();
  for (const Eigen::Vector3i& f : wall.triangles) {
    const Vec3 v[3] = {wall.vertices_m[f[0]], wall.vertices_m[f[1]], wall.vertices_m[f[2]]};
    double s[3];
    for (int k = 0; k < 3; ++k) s[k] = n.dot(v[k] - neck_point_m);
    if (s[0] <= 0.0 && s[1] <= 0.0 && s[2] <= 0.0) continue;
    // Clip to s > 0, keeping the vertex order (hence the orientation).
    Vec3 poly[4];
    int count = 0;
    Vec3 cut[2];
    int cuts = 0;
    for (int k = 0; k < 3; ++k) {
      const int l = (k + 1) % 3;
      if (s[k] > 0.0) poly[count++] = v[k];
      if ((s[k] > 0.0) != (s[l] > 0.0)) {
        const Vec3 x = v[k] + s[k] / (s[k] - s[l]) * (v[l] - v[k]);
        poly[count++] = x;
        if (cuts < 2) cut[cuts++] = x;
      }
    }
    if (cuts == 2) sac.neck_edges_m.emplace_back(cut[0], cut[1]);
    for (int k = 1; k + 1 < count; ++k) {
      const Triangle t{poly[0], poly[k], poly[k + 1]};
      const Vec3 area2 = (t.b_m - t.a_m).cross(t.c_m - t.a_m);
      sac.wall.push_back(t);
      sac.wall_area_m2 += 0.5 * area2.norm();
      vector_area += 0.5 * area2;
      sac.volume_m3 += (t.a_m - neck_point_m).dot((t.b_m - neck_point_m).cross(t.c_m - neck_point_m)) / 6.0;
    }
  }
  sac.neck_area_m2 = std::max(0.0, n.dot(vector_area));
  return sac;
}

SacMorphology MeasureMorphology(const SacGeometry& sac) {
  SacMorphology m;
  Vec3 e1, e2;
  PlaneBasis(sac.neck_normal, &e1, &e2);
  std::vector<Vec3> dome, neck;
  for (const Triangle& t : sac.wall) dome.insert(dome.end(), {t.a_m, t.b_m, t.c_m});
  for (const auto& [p, q] : sac.neck_edges_m) neck.insert(neck.end(), {p, q});
  for (const Vec3& x : dome) m.dome_height_m = std::max(m.dome_height_m, sac.neck_normal.dot(x - sac.neck_point_m));
  const auto width = [&](const std::vector<Vec3>& points) {
    double best = 0.0;
    for (int k = 0; k < 180; ++k) {
      const double angle = M_PI * k / 180.0;
      const Vec3 dir = std::cos(angle) * e1 + std::sin(angle) * e2;
      double lo = 1e300, hi = -1e300;
      for (const Vec3& x : points) {
        lo = std::min(lo, dir.dot(x));
        hi = std::max(hi, dir.dot(x));
      }
      if (!points.empty()) best = std::max(best, hi - lo);
    }
    return best;
  };
  m.dome_width_m = width(dome);
  m.neck_width_m = sac.neck_area_m2 > 0.0 ? width(neck) : 0.0;
  return m;
}

bool InsideSac(const SacGeometry& sac, const Vec3& p_m) {
  const Vec3& n = sac.neck_normal;
  if (!(n.dot(p_m - sac.neck_point_m) > 0.0)) return false;
  Vec3 e1, e2;
  PlaneBasis(n, &e1, &e2);
  // A direction away from the plane, off the mesh's axes (no edge-on hits in practice).
  const Vec3 d = (n + 0.1234567 * e1 + 0.0765432 * e2).normalized();
  int crossings = 0;
  for (const Triangle& t : sac.wall) crossings += RayHits(p_m, d, t) ? 1 : 0;
  return crossings % 2 == 1;
}

SacMetrics ComputeMetrics(const SacGeometry& sac, const std::vector<CoilCurve>& coils, const MetricsParams& params) {
  SacMetrics out;
  const int count = static_cast<int>(coils.size());
  out.coils.resize(count);
  const std::vector<Seg> segs = Segments(coils, params.coverage_distance_m);
  const double spacing = std::max(params.sample_spacing_m, 1e-7);

  const std::vector<Sample> wall = WallSamples(sac, spacing);
  out.wall_samples = static_cast<int>(wall.size());
  const Coverage wc = Cover(wall, segs, count);
  const std::vector<Sample> neck = NeckSamples(sac, spacing);
  out.neck_samples = static_cast<int>(neck.size());
  const Coverage nc = Cover(neck, segs, count);

  const int pieces = std::max(1, params.arc_subdivisions);
  double packing_sum = 0.0;
  for (int c = 0; c < count; ++c) {
    CoilMetrics& m = out.coils[c];
    const CoilCurve& coil = coils[c];
    for (size_t e = 0; e + 1 < coil.nodes_m.size(); ++e) {
      if (e < coil.skip_element.size() && coil.skip_element[e]) continue;
      const Vec3& a = coil.nodes_m[e];
      const Vec3& b = coil.nodes_m[e + 1];
      const double piece = (b - a).norm() / pieces;
      for (int k = 0; k < pieces; ++k) {
        if (InsideSac(sac, a + (k + 0.5) / pieces * (b - a))) m.length_inside_m += piece;
      }
    }
    const double wire_area = M_PI * 0.25 * coil.primary_diameter_m * coil.primary_diameter_m;
    m.packing_density = sac.volume_m3 > 0.0 ? wire_area * m.length_inside_m / sac.volume_m3 : 0.0;
    packing_sum += m.packing_density;
    m.cumulative_packing_density = packing_sum;
    m.cesr = wc.total_m2 > 0.0 ? wc.alone_m2[c] / wc.total_m2 : 0.0;
    m.cumulative_cesr = wc.total_m2 > 0.0 ? wc.cumulative_m2[c] / wc.total_m2 : 0.0;
    m.neck_coverage = nc.total_m2 > 0.0 ? nc.alone_m2[c] / nc.total_m2 : 0.0;
    m.cumulative_neck_coverage = nc.total_m2 > 0.0 ? nc.cumulative_m2[c] / nc.total_m2 : 0.0;
  }
  out.cesr = wc.total_m2 > 0.0 ? wc.covered_m2 / wc.total_m2 : 0.0;
  out.covered_area_m2 = wc.total_m2 > 0.0 ? wc.covered_m2 / wc.total_m2 * sac.wall_area_m2 : 0.0;
  out.packing_density = packing_sum;
  out.neck_coverage = nc.total_m2 > 0.0 ? nc.covered_m2 / nc.total_m2 : 0.0;
  return out;
}

}  // namespace coilsim::physics
