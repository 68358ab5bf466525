#include "physics/wall.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <tuple>
#include <unordered_map>
#include <utility>
#include <vector>

namespace coilsim::physics {

WallModel::~WallModel() = default;

std::shared_ptr<const WallModel> WallModel::Build(const WallMesh& mesh, const WallCompliance& compliance,
                                                  std::string* error) {
  if (mesh.triangles.empty() || mesh.vertices_m.size() < 3) {
    *error = "the wall mesh has no triangles";
    return nullptr;
  }
  if (!(compliance.elasticity_pa > 0.0) || !std::isfinite(compliance.elasticity_pa) ||
      !(compliance.falloff_m > 0.0) || !std::isfinite(compliance.falloff_m)) {
    *error = "the wall elasticity and fall-off must be positive";
    return nullptr;
  }
  const int nv = static_cast<int>(mesh.vertices_m.size());
  for (const Vec3& v : mesh.vertices_m) {
    if (!v.allFinite()) {
      *error = "the wall mesh has a non-finite vertex";
      return nullptr;
    }
  }
  std::shared_ptr<WallModel> wall(new WallModel());
  wall->mesh_ = mesh;
  wall->compliance_ = compliance;
  wall->normals_.reserve(mesh.triangles.size());
  for (size_t f = 0; f < mesh.triangles.size(); ++f) {
    const Eigen::Vector3i& t = mesh.triangles[f];
    if (t.minCoeff() < 0 || t.maxCoeff() >= nv) {
      *error = "wall triangle " + std::to_string(f) + " has a vertex index out of range";
      return nullptr;
    }
    const Vec3 n = (mesh.vertices_m[t[1]] - mesh.vertices_m[t[0]]).cross(mesh.vertices_m[t[2]] - mesh.vertices_m[t[0]]);
    if (!(n.norm() > 0.0)) {
      *error = "wall triangle " + std::to_string(f) + " is degenerate (zero area)";
      return nullptr;
    }
    wall->normals_.push_back(n.normalized());
  }
  // Pseudo-normals of edges and vertices (angle-weighted; an edge's two
  // faces both weigh pi).
  const int nf = static_cast<int>(mesh.triangles.size());
  wall->vertex_normals_.assign(nv, Vec3::Zero());
  wall->triangle_edges_.assign(nf, Eigen::Vector3i::Constant(-1));
  std::unordered_map<uint64_t, int> edge_index;
  edge_index.reserve(3 * mesh.triangles.size() / 2 + 1);
  for (int f = 0; f < nf; ++f) {
    const Eigen::Vector3i& t = mesh.triangles[f];
    const Vec3& n = wall->normals_[f];
    for (int i = 0; i < 3; ++i) {
      const Vec3& x = mesh.vertices_m[t[i]];
      const Vec3 e1 = (mesh.vertices_m[t[(i + 1) % 3]] - x).normalized();
      const Vec3 e2 = (mesh.vertices_m[t[(i + 2) % 3]] - x).normalized();
      wall->vertex_normals_[t[i]] += std::acos(std::clamp(e1.dot(e2), -1.0, 1.0)) * n;
      const uint64_t lo = std::min(t[i], t[(i + 1) % 3]), hi = std::max(t[i], t[(i + 1) % 3]);
      const auto [it, added] = edge_index.emplace((hi << 32) | lo, static_cast<int>(wall->edge_normals_.size()));
      if (added) wall->edge_normals_.push_back(Vec3::Zero());
      wall->edge_normals_[it->second] += n;
      wall->triangle_edges_[f][i] = it->second;
    }
  }
  for (Vec3& n : wall->edge_normals_) n = n.norm() > 0.0 ? Vec3(n.normalized()) : n;
  for (Vec3& n : wall->vertex_normals_) n = n.norm() > 0.0 ? Vec3(n.normalized()) : n;
  wall->grid_.Build(wall->mesh_, wall->normals_);
  return wall;
}

const Vec3& WallModel::FeatureNormal(int triangle, TriangleFeature feature) const {
  const int k = static_cast<int>(feature);
  if (k >= 4) return vertex_normals_[mesh_.triangles[triangle][k - 4]];
  if (k >= 1) return edge_normals_[triangle_edges_[triangle][k - 1]];
  return normals_[triangle];
}

struct WallQuery::Impl {
  std::vector<uint32_t> stamp;
  uint32_t stamp_value = 0;
  std::vector<std::pair<double, int>> ordered;  // (bound, triangle), for the sort
};

WallQuery::WallQuery() : impl_(std::make_unique<Impl>()) {}
WallQuery::~WallQuery() = default;
WallQuery::WallQuery(WallQuery&&) noexcept = default;
WallQuery& WallQuery::operator=(WallQuery&&) noexcept = default;

void WallQuery::Reserve(size_t count) { impl_->ordered.reserve(count); }

void WallQuery::CandidateTriangles(const WallModel& wall, const Vec3& p, const Vec3& q, double radius_m,
                                   int max_count, std::vector<int>* out, std::vector<double>* bounds_m) {
  const size_t first = out->size();
  const size_t first_bound = bounds_m != nullptr ? bounds_m->size() : 0;
  wall.grid().Query(p, q, radius_m, max_count, &impl_->stamp, &impl_->stamp_value, out, bounds_m);
  if (bounds_m == nullptr) return;
  // In ascending order of bound (ties by index: the order is reproducible),
  // so that NearestWall stops at the first bound beyond its nearest distance.
  // The scratch grows to the longest list once, then is reused.
  SortByBound(out->data() + first, bounds_m->data() + first_bound, out->size() - first, &impl_->ordered);
}

void WallQuery::SortByBound(int* triangles, double* bounds_m, size_t count,
                            std::vector<std::pair<double, int>>* scratch) {
  std::vector<std::pair<double, int>>& ordered = *scratch;
  ordered.clear();
  for (size_t i = 0; i < count; ++i) ordered.emplace_back(bounds_m[i], triangles[i]);
  std::sort(ordered.begin(), ordered.end());
  for (size_t i = 0; i < count; ++i) std::tie(bounds_m[i], triangles[i]) = ordered[i];
}

double WindingNumber(const WallMesh& mesh, const Vec3& p) {
  double total = 0.0;
  for (const Eigen::Vector3i& t : mesh.triangles) {
    const Vec3 a = mesh.vertices_m[t[0]] - p, b = mesh.vertices_m[t[1]] - p, c = mesh.vertices_m[t[2]] - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    const double numerator = a.dot(b.cross(c));
    const double denominator = la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb;
    total += 2.0 * std::atan2(numerator, denominator);
  }
  // Triangles counter-clockwise seen from outside subtend positive solid
  // angles at a point inside.
  return total / (4.0 * M_PI);
}

}  // namespace coilsim::physics
