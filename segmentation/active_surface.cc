#include "segmentation/active_surface.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Geometry>

#include "segmentation/image_filter.h"

namespace coilsim::segmentation {
namespace {

using Eigen::Vector3d;

// Compressed adjacency: neighbours (1-ring vertices) and incident triangles per vertex.
struct Adjacency {
  std::vector<int> ring_start, ring;
  std::vector<int> face_start, faces;
};

Adjacency BuildAdjacency(const TriMesh& mesh) {
  const int nv = static_cast<int>(mesh.vertices_m.rows());
  const int nf = static_cast<int>(mesh.triangles.rows());
  Adjacency a;
  a.face_start.assign(nv + 1, 0);
  for (int f = 0; f < nf; ++f)
    for (int c = 0; c < 3; ++c) ++a.face_start[mesh.triangles(f, c) + 1];
  for (int v = 0; v < nv; ++v) a.face_start[v + 1] += a.face_start[v];
  a.faces.resize(a.face_start[nv]);
  std::vector<int> fill(a.face_start.begin(), a.face_start.end() - 1);
  for (int f = 0; f < nf; ++f)
    for (int c = 0; c < 3; ++c) a.faces[fill[mesh.triangles(f, c)]++] = f;
  a.ring_start.assign(nv + 1, 0);
  std::vector<int> scratch;
  for (int v = 0; v < nv; ++v) {
    scratch.clear();
    for (int k = a.face_start[v]; k < a.face_start[v + 1]; ++k)
      for (int c = 0; c < 3; ++c)
        if (mesh.triangles(a.faces[k], c) != v) scratch.push_back(mesh.triangles(a.faces[k], c));
    std::sort(scratch.begin(), scratch.end());
    scratch.erase(std::unique(scratch.begin(), scratch.end()), scratch.end());
    a.ring.insert(a.ring.end(), scratch.begin(), scratch.end());
    a.ring_start[v + 1] = static_cast<int>(a.ring.size());
  }
  return a;
}

Vector3d FaceNormal(const TriMesh& m, int f) {  // area-weighted (|n| = 2 area)
  const Vector3d a = m.vertices_m.row(m.triangles(f, 0)).transpose();
  const Vector3d b = m.vertices_m.row(m.triangles(f, 1)).transpose();
  const Vector3d c = m.vertices_m.row(m.triangles(f, 2)).transpose();
  return (b - a).cross(c - a);
}

Vector3d Mean1Ring(const TriMesh& m, const Adjacency& a, int v) {
  Vector3d sum = Vector3d::Zero();
  for (int k = a.ring_start[v]; k < a.ring_start[v + 1]; ++k) sum += m.vertices_m.row(a.ring[k]).transpose();
  const int n = a.ring_start[v + 1] - a.ring_start[v];
  return n > 0 ? Vector3d(sum / n) : Vector3d(m.vertices_m.row(v).transpose());
}

Vector3d VertexNormal(const TriMesh& m, const Adjacency& a, int v) {
  Vector3d n = Vector3d::Zero();
  for (int k = a.face_start[v]; k < a.face_start[v + 1]; ++k) n += FaceNormal(m, a.faces[k]);
  return n.norm() > 0.0 ? Vector3d(n.normalized()) : n;
}

double Energy(const TriMesh& m, const Adjacency& a, const Volume& smoothed, double scale, double lambda, double h) {
  double internal = 0.0, external = 0.0;
  for (int v = 0; v < m.vertices_m.rows(); ++v) {
    const Vector3d p = m.vertices_m.row(v).transpose();
    internal += (p - Mean1Ring(m, a, v)).norm();
    external += SampleTrilinear(smoothed, p) / scale;
  }
  return internal / h - lambda * external;
}

}  // namespace

Volume ExternalField(const Volume& image, double smoothing_sigma_voxels) {
  return GradientMagnitude(GaussianSmooth(image, smoothing_sigma_voxels));
}

bool RefineSurface(const Volume& field, const ActiveSurfaceParams& p, TriMesh* mesh, ActiveSurfaceStats* stats_out,
                   std::string* error) {
  const auto fail = [&](const std::string& why) {
    if (error) *error = "active surface: " + why;
    return false;
  };
  if (!(p.lambda >= 0.0) || !(p.step > 0.0 && p.step <= 1.0) || p.iterations < 0 ||
      !(p.max_move_fraction > 0.0 && p.max_move_fraction <= 1.0) ||
      !(p.max_normal_turn_deg > 0.0 && p.max_normal_turn_deg < 90.0)) {
    return fail("lambda must be >= 0, step in (0, 1], iterations >= 0, max move fraction in (0, 1], "
                "max normal turn in (0, 90) deg");
  }
  if (mesh->vertices_m.rows() == 0 || mesh->triangles.rows() == 0) return fail("the mesh is empty");
  if (field.values.empty()) return fail("the image is empty");
  ActiveSurfaceStats stats;
  const int nv = static_cast<int>(mesh->vertices_m.rows());
  const Adjacency adj = BuildAdjacency(*mesh);
  const double h = field.MeanSpacing();
  {
    std::vector<double> g(nv);
    for (int v = 0; v < nv; ++v) {
      g[v] = SampleTrilinear(field, mesh->vertices_m.row(v).transpose());
    }
    std::nth_element(g.begin(), g.begin() + nv / 2, g.end());
    stats.gradient_scale = g[nv / 2];
  }
  if (!(stats.gradient_scale > 0.0)) return fail("the image has no gradient at the surface");
  const double scale = stats.gradient_scale;
  const double min_cos = std::cos(p.max_normal_turn_deg * M_PI / 180.0);
  stats.energy_initial = Energy(*mesh, adj, field, scale, p.lambda, h);

  std::vector<Vector3d> old_normals;
  std::vector<Vector3d> normals(nv);
  std::vector<double> normal_curvature(nv, 0.0), raw_curvature(nv, 0.0);
  for (int it = 0; it < p.iterations; ++it) {
    double moved = 0.0;
    if (p.curvature_correction) {
      // Mean normal curvature (k1 + k2) / 2 at each vertex: the mean over its
      // edges e_ij of (n_j - n_i) . e_ij / |e_ij|^2 (1 / R on a sphere of radius R).
      for (int v = 0; v < nv; ++v) normals[v] = VertexNormal(*mesh, adj, v);
      for (int v = 0; v < nv; ++v) {
        double sum = 0.0;
        const int count = adj.ring_start[v + 1] - adj.ring_start[v];
        for (int k = adj.ring_start[v]; k < adj.ring_start[v + 1]; ++k) {
          const int j = adj.ring[k];
          const Vector3d e = (mesh->vertices_m.row(j) - mesh->vertices_m.row(v)).transpose();
          sum += (normals[j] - normals[v]).dot(e) / std::max(e.squaredNorm(), 1e-30);
        }
        raw_curvature[v] = count > 0 ? sum / count : 0.0;
      }
      // One 1-ring average (the estimate is noisy on a marching-cubes mesh),
      // clamped to |kbar| <= 1 / (2 h): walls curve little on the voxel scale.
      for (int v = 0; v < nv; ++v) {
        double sum = raw_curvature[v];
        for (int k = adj.ring_start[v]; k < adj.ring_start[v + 1]; ++k) sum += raw_curvature[adj.ring[k]];
        const double mean = sum / (1 + adj.ring_start[v + 1] - adj.ring_start[v]);
        normal_curvature[v] = std::clamp(mean, -0.5 / h, 0.5 / h);
      }
    }
    for (int v = 0; v < nv; ++v) {
      const Vector3d x = mesh->vertices_m.row(v).transpose();
      Vector3d normal = Vector3d::Zero();
      double edge = 0.0;
      old_normals.clear();
      for (int k = adj.face_start[v]; k < adj.face_start[v + 1]; ++k) {
        old_normals.push_back(FaceNormal(*mesh, adj.faces[k]));
        normal += old_normals.back();
      }
      const int ring = adj.ring_start[v + 1] - adj.ring_start[v];
      for (int k = adj.ring_start[v]; k < adj.ring_start[v + 1]; ++k) {
        edge += (mesh->vertices_m.row(adj.ring[k]).transpose() - x).norm();
      }
      if (ring == 0 || !(normal.norm() > 0.0)) continue;
      edge /= ring;
      normal.normalize();
      const double e = 0.5 * h;
      double dg_dn =
          (SampleTrilinear(field, x + e * normal) - SampleTrilinear(field, x - e * normal)) / (2.0 * e * scale);
      if (p.curvature_correction) dg_dn += normal_curvature[v] * SampleTrilinear(field, x) / scale;
      Vector3d move = p.step * ((Mean1Ring(*mesh, adj, v) - x) + p.lambda * h * h * dg_dn * normal);
      const double cap = p.max_move_fraction * edge;
      if (move.norm() > cap) {
        move *= cap / move.norm();
        ++stats.clamped_moves;
      }
      bool accepted = false;
      for (int attempt = 0; attempt < 2 && !accepted; ++attempt) {
        mesh->vertices_m.row(v) = (x + move).transpose();
        accepted = true;
        for (int k = adj.face_start[v]; k < adj.face_start[v + 1] && accepted; ++k) {
          const Vector3d n_new = FaceNormal(*mesh, adj.faces[k]);
          const Vector3d& n_old = old_normals[k - adj.face_start[v]];
          accepted = n_new.dot(n_old) > min_cos * n_new.norm() * n_old.norm() && n_new.norm() > 1e-6 * n_old.norm();
        }
        if (!accepted) move *= 0.5;
        else if (attempt == 1) ++stats.halved_moves;
      }
      if (!accepted) {
        mesh->vertices_m.row(v) = x.transpose();
        ++stats.rejected_moves;
        continue;
      }
      ++stats.moves;
      moved += move.norm();
    }
    stats.last_mean_move_m = moved / nv;
    ++stats.iterations;
  }
  stats.energy_final = Energy(*mesh, adj, field, scale, p.lambda, h);
  if (stats_out) *stats_out = stats;
  return true;
}

}  // namespace coilsim::segmentation
