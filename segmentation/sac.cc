#include "segmentation/sac.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
#include <set>
#include <unordered_map>
#include <utility>

#include <Eigen/Geometry>

#include "segmentation/mesh_check.h"

namespace coilsim::segmentation {
namespace {

using Eigen::Vector2d;
using Eigen::Vector3d;

// Largest distance between two of `points` (2D): over the convex hull (monotone chain).
double Diameter2d(std::vector<Vector2d> p) {
  if (p.size() < 2) return 0.0;
  std::sort(p.begin(), p.end(), [](const Vector2d& a, const Vector2d& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  const auto cross = [](const Vector2d& o, const Vector2d& a, const Vector2d& b) {
    return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
  };
  std::vector<Vector2d> hull(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i-- > 0;) {
    while (k >= t && cross(hull[k - 2], hull[k - 1], p[i]) <= 0) --k;
    hull[k++] = p[i];
  }
  hull.resize(k);
  double best = 0.0;
  for (size_t i = 0; i < hull.size(); ++i)
    for (size_t j = i + 1; j < hull.size(); ++j) best = std::max(best, (hull[i] - hull[j]).norm());
  return best;
}

}  // namespace

bool NeckPlaneFromPoints(const Vector3d& a, const Vector3d& b, const Vector3d& c, const Vector3d& inside,
                         NeckPlane* out, std::string* error) {
  Vector3d n = (b - a).cross(c - a);
  const double scale = std::max({(b - a).norm(), (c - a).norm(), (c - b).norm()});
  if (!(n.norm() > 1e-6 * scale * scale)) {
    if (error) *error = "neck plane: the three points are (nearly) collinear";
    return false;
  }
  n.normalize();
  out->point_m = (a + b + c) / 3.0;
  out->normal = n.dot(inside - out->point_m) >= 0.0 ? n : Vector3d(-n);
  return true;
}

namespace {

// Keeps the part of (points, tris) where f > 0, splitting the triangles that
// cross f = 0 at the linearly interpolated edge crossings, which are then
// projected onto the surface by `project` and flagged in on_surface.
template <typename F, typename P>
void ClipPositive(const F& f, const P& project, std::vector<Vector3d>* points, std::vector<Eigen::Vector3i>* tris,
                  std::vector<char>* on_surface, double tiny) {
  const int n = static_cast<int>(points->size());
  std::vector<double> s(n);
  for (int v = 0; v < n; ++v) {
    s[v] = f((*points)[v]);
    if (std::abs(s[v]) < tiny) s[v] = -tiny;  // on the surface: nudge out, every crossing splits an edge
  }
  std::map<std::pair<int, int>, int> cut;
  const auto cut_vertex = [&](int a, int b) {
    const std::pair<int, int> key(std::min(a, b), std::max(a, b));
    const auto found = cut.find(key);
    if (found != cut.end()) return found->second;
    const double t = s[a] / (s[a] - s[b]);
    const int id = static_cast<int>(points->size());
    points->push_back(project((1.0 - t) * (*points)[a] + t * (*points)[b]));
    on_surface->push_back(1);
    cut.emplace(key, id);
    return id;
  };
  std::vector<Eigen::Vector3i> kept;
  for (const Eigen::Vector3i& t : *tris) {
    const int inside = (s[t[0]] > 0) + (s[t[1]] > 0) + (s[t[2]] > 0);
    if (inside == 0) continue;
    if (inside == 3) {
      kept.push_back(t);
      continue;
    }
    int r = 0;  // t[r] is alone on its side
    for (int i = 0; i < 3; ++i) {
      const bool in_i = s[t[i]] > 0, in_j = s[t[(i + 1) % 3]] > 0, in_k = s[t[(i + 2) % 3]] > 0;
      if (in_i != in_j && in_i != in_k) r = i;
    }
    const int a = t[r], b = t[(r + 1) % 3], c = t[(r + 2) % 3];
    const int ab = cut_vertex(a, b), ac = cut_vertex(a, c);
    if (inside == 1) {
      kept.emplace_back(a, ab, ac);
    } else {
      kept.emplace_back(ab, b, c);
      kept.emplace_back(ab, c, ac);
    }
  }
  tris->swap(kept);
}

}  // namespace

bool IsolateSac(const TriMesh& wall, const NeckPlane& neck_in, double sac_radius_m, SacResult* out,
                std::string* error) {
  *out = SacResult();
  const auto fail = [&](const std::string& why) {
    if (error) *error = "sac isolation: " + why;
    *out = SacResult();
    return false;
  };
  const int nv = static_cast<int>(wall.vertices_m.rows()), nf = static_cast<int>(wall.triangles.rows());
  if (nv == 0 || nf == 0) return fail("the wall mesh is empty");
  NeckPlane neck = neck_in;
  if (!(neck.normal.norm() > 0.0) || !neck.normal.allFinite() || !neck.point_m.allFinite()) {
    return fail("the neck normal must be a non-zero finite vector");
  }
  if (!(sac_radius_m >= 0.0)) return fail("the sac radius must be >= 0");
  neck.normal.normalize();
  const double bbox = (wall.vertices_m.colwise().maxCoeff() - wall.vertices_m.colwise().minCoeff()).norm();
  const double tiny = 1e-9 * bbox;

  std::vector<Vector3d> points(nv);
  for (int v = 0; v < nv; ++v) points[v] = wall.vertices_m.row(v).transpose();
  std::vector<Eigen::Vector3i> tris(nf);
  for (int f = 0; f < nf; ++f) tris[f] = wall.triangles.row(f).transpose();
  // 1: on the plane, 2: on the sphere.
  std::vector<char> on_plane(nv, 0), on_sphere(nv, 0);
  ClipPositive([&](const Vector3d& p) { return neck.SignedDistance(p); },
               [&](const Vector3d& p) { return Vector3d(p - neck.SignedDistance(p) * neck.normal); }, &points, &tris,
               &on_plane, tiny);
  on_sphere.resize(points.size(), 0);
  if (sac_radius_m > 0.0) {
    const Vector3d c = neck.point_m;
    ClipPositive([&](const Vector3d& p) { return sac_radius_m - (p - c).norm(); },
                 [&](const Vector3d& p) { return Vector3d(c + sac_radius_m * (p - c).normalized()); }, &points,
                 &tris, &on_sphere, tiny);
    on_plane.resize(points.size(), 0);
  }
  if (tris.empty()) return fail("no part of the wall lies on the sac side of the neck plane");

  // Connected parts (through shared vertices); the sac's part holds the plane
  // vertex nearest the plane's point.
  const int np = static_cast<int>(points.size());
  std::vector<int> parent(np);
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  std::vector<char> used(np, 0);
  for (const auto& t : tris) {
    parent[find(t[1])] = find(t[0]);
    parent[find(t[2])] = find(t[0]);
    used[t[0]] = used[t[1]] = used[t[2]] = 1;
  }
  int nearest = -1;
  double best = std::numeric_limits<double>::infinity();
  for (int v = 0; v < np; ++v) {
    if (!used[v] || !on_plane[v] || on_sphere[v]) continue;
    const double d = (points[v] - neck.point_m).norm();
    if (d < best) {
      best = d;
      nearest = v;
    }
  }
  if (nearest < 0) return fail("the neck plane does not cut the wall" +
                               std::string(sac_radius_m > 0.0 ? " within the sac radius" : ""));
  const int sac_root = find(nearest);
  std::vector<int> index(np, -1);
  std::vector<Vector3d> sac_points;
  std::vector<Eigen::Vector3i> sac_tris;
  for (const auto& t : tris) {
    if (find(t[0]) != sac_root) continue;
    Eigen::Vector3i u;
    for (int c = 0; c < 3; ++c) {
      if (index[t[c]] < 0) {
        index[t[c]] = static_cast<int>(sac_points.size());
        sac_points.push_back(points[t[c]]);
      }
      u[c] = index[t[c]];
    }
    sac_tris.push_back(u);
  }
  std::vector<char> sac_on_plane(sac_points.size()), sac_on_sphere(sac_points.size());
  for (int v = 0; v < np; ++v) {
    if (index[v] >= 0) {
      sac_on_plane[index[v]] = on_plane[v];
      sac_on_sphere[index[v]] = on_sphere[v];
    }
  }

  // Boundary loops (half-edges without their opposite): one on the plane (the
  // neck), the others on the sphere (vessels leaving the sac ball).
  std::map<std::pair<int, int>, int> half;
  for (const auto& t : sac_tris)
    for (int c = 0; c < 3; ++c) ++half[{t[c], t[(c + 1) % 3]}];
  std::unordered_map<int, int> next;
  for (const auto& [e, count] : half) {
    if (half.count({e.second, e.first})) continue;
    if (count != 1 || next.count(e.first)) return fail("the cut gives a non-manifold boundary");
    next[e.first] = e.second;
  }
  std::vector<std::vector<int>> loops;
  std::set<int> visited;
  for (const auto& [start, unused] : next) {
    if (visited.count(start)) continue;
    std::vector<int> loop;
    int at = start;
    while (!visited.count(at)) {
      visited.insert(at);
      loop.push_back(at);
      const auto it = next.find(at);
      if (it == next.end()) return fail("a boundary of the sac is not closed");
      at = it->second;
    }
    if (at != start) return fail("a boundary of the sac is not a simple loop");
    loops.push_back(loop);
  }
  int neck_loop = -1;
  for (size_t l = 0; l < loops.size(); ++l) {
    int plane_count = 0, sphere_count = 0, other = 0;
    for (int id : loops[l]) {
      plane_count += sac_on_plane[id] && !sac_on_sphere[id];
      sphere_count += sac_on_sphere[id] && !sac_on_plane[id];
      other += !sac_on_plane[id] && !sac_on_sphere[id];
    }
    if (other > 0) return fail("the sac's part reaches the mesh border (the wall is not closed)");
    if (plane_count > 0 && sphere_count > 0) {
      return fail("the neck plane cuts the wall along a curve that leaves the sac ball (radius " +
                  std::to_string(1e3 * sac_radius_m) +
                  " mm): it crosses the parent vessel; place it across the ostium only (or enlarge the ball)");
    }
    if (plane_count > 0) {
      if (neck_loop >= 0) {
        return fail("the neck plane cuts the sac's part in several loops: it also crosses the parent vessel "
                    "or a branch; place it across the ostium only (or shrink the sac ball)");
      }
      neck_loop = static_cast<int>(l);
    }
  }
  if (neck_loop < 0) return fail("no neck loop on the plane");
  const std::vector<int>& loop = loops[neck_loop];

  // Outputs.
  out->wall.vertices_m.resize(static_cast<Eigen::Index>(sac_points.size()), 3);
  for (size_t i = 0; i < sac_points.size(); ++i) out->wall.vertices_m.row(static_cast<Eigen::Index>(i)) = sac_points[i];
  out->wall.triangles.resize(static_cast<Eigen::Index>(sac_tris.size()), 3);
  for (size_t f = 0; f < sac_tris.size(); ++f) out->wall.triangles.row(static_cast<Eigen::Index>(f)) = sac_tris[f];
  out->neck_contour_m.resize(static_cast<Eigen::Index>(loop.size()), 3);
  for (size_t i = 0; i < loop.size(); ++i) out->neck_contour_m.row(static_cast<Eigen::Index>(i)) = sac_points[loop[i]];
  out->outlet_count = static_cast<int>(loops.size()) - 1;
  // Caps: a fan from each loop's arc-length weighted centroid. A boundary
  // half-edge a -> b belongs to a wall triangle; the cap triangle runs it
  // backwards (b, a, centre), which keeps the orientation consistent.
  std::vector<Vector3d> closed_points = sac_points;
  std::vector<Eigen::Vector3i> closed_tris = sac_tris;
  double neck_area = 0.0;
  Vector3d centroid = Vector3d::Zero();
  for (size_t l = 0; l < loops.size(); ++l) {
    const std::vector<int>& ring = loops[l];
    Vector3d centre = Vector3d::Zero();
    double length = 0.0;
    for (size_t i = 0; i < ring.size(); ++i) {
      const Vector3d& p = sac_points[ring[i]];
      const Vector3d& q = sac_points[ring[(i + 1) % ring.size()]];
      centre += (p - q).norm() * 0.5 * (p + q);
      length += (p - q).norm();
    }
    centre /= length;
    const int c = static_cast<int>(closed_points.size());
    closed_points.push_back(centre);
    for (size_t i = 0; i < ring.size(); ++i) {
      const int a = ring[i], b = ring[(i + 1) % ring.size()];
      closed_tris.emplace_back(b, a, c);
      if (static_cast<int>(l) == neck_loop) {
        neck_area += 0.5 * (sac_points[a] - centre).cross(sac_points[b] - centre).norm();
      }
    }
    if (static_cast<int>(l) == neck_loop) centroid = centre;
  }
  TriMesh& closed = out->closed_sac;
  closed.vertices_m.resize(static_cast<Eigen::Index>(closed_points.size()), 3);
  for (size_t i = 0; i < closed_points.size(); ++i) closed.vertices_m.row(static_cast<Eigen::Index>(i)) = closed_points[i];
  closed.triangles.resize(static_cast<Eigen::Index>(closed_tris.size()), 3);
  for (size_t f = 0; f < closed_tris.size(); ++f) closed.triangles.row(static_cast<Eigen::Index>(f)) = closed_tris[f];

  SacMorphology& m = out->morphology;
  const MeshReport closed_report = CheckMesh(closed);
  if (!closed_report.closed || !closed_report.consistently_oriented) {
    return fail("the closed sac is not watertight (" + std::to_string(closed_report.boundary_edge_count) +
                " boundary, " + std::to_string(closed_report.inconsistent_edge_count) + " inconsistent edges)");
  }
  m.sac_volume_m3 = closed_report.signed_volume_m3;
  m.wall_area_m2 = CheckMesh(out->wall).area_m2;
  m.neck_area_m2 = neck_area;
  m.neck_diameter_m = 2.0 * std::sqrt(neck_area / M_PI);
  // A frame of the plane for the widths.
  const Vector3d e1 = neck.normal.unitOrthogonal(), e2 = neck.normal.cross(e1);
  std::vector<Vector2d> contour2d, sac2d;
  for (int id : loop) contour2d.emplace_back((sac_points[id] - centroid).dot(e1), (sac_points[id] - centroid).dot(e2));
  for (const Vector3d& p : sac_points) {
    sac2d.emplace_back((p - centroid).dot(e1), (p - centroid).dot(e2));
    m.dome_height_m = std::max(m.dome_height_m, neck.SignedDistance(p));
  }
  m.neck_max_width_m = Diameter2d(contour2d);
  m.max_width_m = Diameter2d(sac2d);
  m.aspect_ratio = m.neck_diameter_m > 0.0 ? m.dome_height_m / m.neck_diameter_m : 0.0;
  if (m.sac_volume_m3 <= 0.0) return fail("the closed sac has a non-positive volume (is the wall oriented outward?)");
  return true;
}

}  // namespace coilsim::segmentation
