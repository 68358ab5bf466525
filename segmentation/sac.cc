#include "segmentation/sac.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>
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

bool IsolateSac(const TriMesh& wall, const NeckPlane& neck_in, double max_neck_radius_m, SacResult* out,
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
  neck.normal.normalize();
  // Signed distances; vertices on the plane are nudged to the vessel side so
  // that every crossing is a proper edge split.
  const double bbox = (wall.vertices_m.colwise().maxCoeff() - wall.vertices_m.colwise().minCoeff()).norm();
  const double tiny = 1e-9 * bbox;
  std::vector<double> s(nv);
  for (int v = 0; v < nv; ++v) {
    s[v] = neck.SignedDistance(wall.vertices_m.row(v).transpose());
    if (std::abs(s[v]) < tiny) s[v] = -tiny;
  }

  // Clip: keep the sac side, split crossing triangles. New vertices: kept
  // originals first (renumbered), then one per cut edge.
  std::vector<Vector3d> points;
  std::vector<int> remap(nv, -1);
  for (int v = 0; v < nv; ++v) {
    if (s[v] > 0.0) {
      remap[v] = static_cast<int>(points.size());
      points.push_back(wall.vertices_m.row(v).transpose());
    }
  }
  std::map<std::pair<int, int>, int> cut;
  const auto cut_vertex = [&](int a, int b) {
    const std::pair<int, int> key(std::min(a, b), std::max(a, b));
    const auto found = cut.find(key);
    if (found != cut.end()) return found->second;
    const double t = s[a] / (s[a] - s[b]);
    const Vector3d p = (1.0 - t) * wall.vertices_m.row(a).transpose() + t * wall.vertices_m.row(b).transpose();
    const int id = static_cast<int>(points.size());
    points.push_back(p - neck.SignedDistance(p) * neck.normal);  // exactly on the plane
    cut.emplace(key, id);
    return id;
  };
  std::vector<Eigen::Vector3i> tris;
  for (int f = 0; f < nf; ++f) {
    const int v[3] = {wall.triangles(f, 0), wall.triangles(f, 1), wall.triangles(f, 2)};
    const int inside = (s[v[0]] > 0) + (s[v[1]] > 0) + (s[v[2]] > 0);
    if (inside == 0) continue;
    if (inside == 3) {
      tris.emplace_back(remap[v[0]], remap[v[1]], remap[v[2]]);
      continue;
    }
    // Rotate so that v[0] is the odd one out (alone on its side), keeping the order.
    int r = 0;
    for (int i = 0; i < 3; ++i) {
      const bool in_i = s[v[i]] > 0;
      const bool in_j = s[v[(i + 1) % 3]] > 0, in_k = s[v[(i + 2) % 3]] > 0;
      if (in_i != in_j && in_i != in_k) r = i;
    }
    const int a = v[r], b = v[(r + 1) % 3], c = v[(r + 2) % 3];
    const int ab = cut_vertex(a, b), ac = cut_vertex(a, c);
    if (inside == 1) {  // a inside
      tris.emplace_back(remap[a], ab, ac);
    } else {            // b and c inside
      tris.emplace_back(ab, remap[b], remap[c]);
      tris.emplace_back(ab, remap[c], ac);
    }
  }
  if (tris.empty() || cut.empty()) return fail("the neck plane does not cut the wall");

  // Connected parts of the clipped mesh (through shared vertices).
  const int np = static_cast<int>(points.size());
  std::vector<int> parent(np);
  std::iota(parent.begin(), parent.end(), 0);
  const auto find = [&](int x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  };
  for (const auto& t : tris) {
    parent[find(t[1])] = find(t[0]);
    parent[find(t[2])] = find(t[0]);
  }
  // The sac's part: the one holding the cut vertex nearest to the plane's point.
  int best_cut = -1;
  double best = std::numeric_limits<double>::infinity();
  for (const auto& [key, id] : cut) {
    const double d = (points[id] - neck.point_m).norm();
    if (d < best) {
      best = d;
      best_cut = id;
    }
  }
  const int sac_root = find(best_cut);

  // Compact the sac part.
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
  // Boundary half-edges (no opposite half-edge): they must form one loop.
  std::map<std::pair<int, int>, int> half;
  for (const auto& t : sac_tris)
    for (int c = 0; c < 3; ++c) ++half[{t[c], t[(c + 1) % 3]}];
  std::unordered_map<int, int> next;
  int boundary = 0;
  for (const auto& [e, count] : half) {
    if (half.count({e.second, e.first})) continue;
    if (count != 1 || next.count(e.first)) return fail("the cut gives a non-manifold boundary");
    next[e.first] = e.second;
    ++boundary;
  }
  if (boundary < 3) return fail("the cut gives no neck loop");
  std::vector<int> loop;
  int at = next.begin()->first;
  for (int guard = 0; guard <= boundary; ++guard) {
    loop.push_back(at);
    const auto it = next.find(at);
    if (it == next.end()) return fail("the neck contour is not closed");
    at = it->second;
    if (at == loop.front()) break;
  }
  if (static_cast<int>(loop.size()) != boundary) {
    return fail("the neck plane cuts the sac's part of the wall in several loops (" + std::to_string(boundary) +
                " boundary edges, " + std::to_string(loop.size()) +
                " in the first loop): it also crosses the parent vessel; place it across the ostium only");
  }
  for (int id : loop) {
    if (std::abs(neck.SignedDistance(sac_points[id])) > 1e-6 * bbox) {
      return fail("the sac's part reaches the mesh border away from the neck plane (the wall is not closed)");
    }
    const double reach = (sac_points[id] - neck.point_m).norm();
    if (max_neck_radius_m > 0.0 && reach > max_neck_radius_m) {
      return fail("the neck contour reaches " + std::to_string(1e3 * reach) + " mm from the plane's point (limit " +
                  std::to_string(1e3 * max_neck_radius_m) +
                  " mm): the plane crosses the parent vessel; place it across the ostium only");
    }
  }

  // Outputs.
  out->wall.vertices_m.resize(static_cast<Eigen::Index>(sac_points.size()), 3);
  for (size_t i = 0; i < sac_points.size(); ++i) out->wall.vertices_m.row(static_cast<Eigen::Index>(i)) = sac_points[i];
  out->wall.triangles.resize(static_cast<Eigen::Index>(sac_tris.size()), 3);
  for (size_t f = 0; f < sac_tris.size(); ++f) out->wall.triangles.row(static_cast<Eigen::Index>(f)) = sac_tris[f];
  out->neck_contour_m.resize(static_cast<Eigen::Index>(loop.size()), 3);
  Vector3d centroid = Vector3d::Zero();
  double length = 0.0;
  for (size_t i = 0; i < loop.size(); ++i) {  // arc-length weighted centroid
    const Vector3d& p = sac_points[loop[i]];
    const Vector3d& q = sac_points[loop[(i + 1) % loop.size()]];
    out->neck_contour_m.row(static_cast<Eigen::Index>(i)) = p;
    centroid += (p - q).norm() * 0.5 * (p + q);
    length += (p - q).norm();
  }
  centroid /= length;
  TriMesh& closed = out->closed_sac;
  closed.vertices_m.resize(out->wall.vertices_m.rows() + 1, 3);
  closed.vertices_m << out->wall.vertices_m, centroid.transpose();
  const int c = static_cast<int>(closed.vertices_m.rows()) - 1;
  closed.triangles.resize(out->wall.triangles.rows() + static_cast<Eigen::Index>(loop.size()), 3);
  closed.triangles.topRows(out->wall.triangles.rows()) = out->wall.triangles;
  double neck_area = 0.0;
  for (size_t i = 0; i < loop.size(); ++i) {
    // Boundary half-edge loop[i] -> loop[i+1] belongs to a wall triangle; the
    // cap triangle runs it backwards, which keeps the orientation consistent.
    const int a = loop[i], b = loop[(i + 1) % loop.size()];
    closed.triangles.row(out->wall.triangles.rows() + static_cast<Eigen::Index>(i)) << b, a, c;
    neck_area += 0.5 * (sac_points[a] - centroid).cross(sac_points[b] - centroid).norm();
  }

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
