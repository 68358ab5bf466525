#include "physics/wall_grid.h"

#include <algorithm>
#include <cmath>

#include "physics/wall.h"

namespace coilsim::physics {
void WallGrid::Build(const WallMesh& mesh, const std::vector<Vec3>& face_normals) {
  const auto& v = mesh.vertices_m;
  const int nf = static_cast<int>(mesh.triangles.size());
  Vec3 lo = v[0], hi = v[0];
  double edge_sum = 0.0;
  sphere_center_m_.resize(nf);
  sphere_radius_m_.resize(nf);
  plane_normal_.resize(nf);
  plane_offset_m_.resize(nf);
  for (int f = 0; f < nf; ++f) {
    const Eigen::Vector3i& t = mesh.triangles[f];
    const Vec3 c = (v[t[0]] + v[t[1]] + v[t[2]]) / 3.0;
    sphere_center_m_[f] = c;
    sphere_radius_m_[f] = std::max({(v[t[0]] - c).norm(), (v[t[1]] - c).norm(), (v[t[2]] - c).norm()});
    plane_normal_[f] = face_normals[f];
    plane_offset_m_[f] = plane_normal_[f].dot(c);
    for (int i = 0; i < 3; ++i) {
      lo = lo.cwiseMin(v[t[i]]);
      hi = hi.cwiseMax(v[t[i]]);
      edge_sum += (v[t[(i + 1) % 3]] - v[t[i]]).norm();
    }
  }
  // Cells of about two mean edges (a few triangles each), larger when the
  // box would need more than kMaxCells.
  const Vec3 size = (hi - lo).cwiseMax(1e-9);
  double cell = std::max(2.0 * edge_sum / (3.0 * nf), 1e-9);
  const double min_cell = std::cbrt(size.prod() / static_cast<double>(kMaxCells));
  cell = std::max(cell, min_cell);
  for (;;) {
    dims_ = (size / cell).array().floor().cast<int>() + 1;
    if (int64_t{dims_[0]} * dims_[1] * dims_[2] <= kMaxCells) break;
    cell *= 1.1;
  }
  cell_m_ = cell;
  origin_m_ = lo;
  const int64_t cells = int64_t{dims_[0]} * dims_[1] * dims_[2];
  auto cell_range = [&](const Vec3& a, const Vec3& b, Eigen::Vector3i* c0, Eigen::Vector3i* c1) {
    *c0 = ((a - origin_m_) / cell_m_).array().floor().cast<int>().max(0).min(dims_.array() - 1);
    *c1 = ((b - origin_m_) / cell_m_).array().floor().cast<int>().max(0).min(dims_.array() - 1);
  };
  // Two passes: count, then fill.
  std::vector<int32_t> count(cells + 1, 0);
  for (int pass = 0; pass < 2; ++pass) {
    for (int f = 0; f < nf; ++f) {
      const Eigen::Vector3i& t = mesh.triangles[f];
      Eigen::Vector3i c0, c1;
      cell_range(v[t[0]].cwiseMin(v[t[1]]).cwiseMin(v[t[2]]), v[t[0]].cwiseMax(v[t[1]]).cwiseMax(v[t[2]]), &c0, &c1);
      for (int z = c0[2]; z <= c1[2]; ++z) {
        for (int y = c0[1]; y <= c1[1]; ++y) {
          for (int x = c0[0]; x <= c1[0]; ++x) {
            const int64_t c = (int64_t{z} * dims_[1] + y) * dims_[0] + x;
            if (pass == 0) {
              ++count[c + 1];
            } else {
              cell_triangles_[count[c]++] = f;
            }
          }
        }
      }
    }
    if (pass == 0) {
      for (int64_t c = 0; c < cells; ++c) count[c + 1] += count[c];
      cell_start_ = count;
      cell_triangles_.assign(count[cells], 0);
    }
  }
}

void WallGrid::Query(const Vec3& p, const Vec3& q, double reach_m, int max_count, std::vector<uint32_t>* stamp,
                     uint32_t* stamp_value, std::vector<int>* out, std::vector<double>* bounds_m) const {
  if (stamp->size() != sphere_center_m_.size()) {
    stamp->assign(sphere_center_m_.size(), 0);
    *stamp_value = 0;
  }
  if (++*stamp_value == 0) {  // wrapped: start the marks afresh
    std::fill(stamp->begin(), stamp->end(), 0);
    *stamp_value = 1;
  }
  const uint32_t mark = *stamp_value;
  const Vec3 lo = p.cwiseMin(q).array() - reach_m;
  const Vec3 hi = p.cwiseMax(q).array() + reach_m;
  const Eigen::Vector3i c0 = ((lo - origin_m_) / cell_m_).array().floor().cast<int>().max(0).min(dims_.array() - 1);
  const Eigen::Vector3i c1 = ((hi - origin_m_) / cell_m_).array().floor().cast<int>().max(0).min(dims_.array() - 1);
  // An empty overlap of the box with the grid's box still clamps to the
  // border cells; the sphere test below rejects their triangles.
  int found = 0;
  for (int z = c0[2]; z <= c1[2]; ++z) {
    for (int y = c0[1]; y <= c1[1]; ++y) {
      const int64_t row = (int64_t{z} * dims_[1] + y) * dims_[0];
      for (int x = c0[0]; x <= c1[0]; ++x) {
        const int64_t c = row + x;
        for (int32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
          const int32_t f = cell_triangles_[k];
          if ((*stamp)[f] == mark) continue;
          (*stamp)[f] = mark;
          const double limit = reach_m + sphere_radius_m_[f];
          const double center_d2 = SquaredDistanceToSegment(sphere_center_m_[f], p, q);
          if (center_d2 > limit * limit) continue;
          if (found >= max_count) return;
          out->push_back(f);
          if (bounds_m != nullptr) bounds_m->push_back(LowerBound(f, p, q, center_d2));
          ++found;
        }
      }
    }
  }
}

}  // namespace coilsim::physics
