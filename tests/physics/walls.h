#pragma once
// Walls and coils for the physics tests: a bumpy icosphere and a coil inside a wall.
#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "physics/sim.h"
#include "physics/wall.h"

namespace coilsim::physics::test_walls {

// A closed sphere of radius r (m), an icosahedron subdivided `levels` times,
// its vertices radially jittered by up to `bump` (relative) so that the mesh
// is not a perfect sphere; triangles CCW seen from outside.
inline WallMesh BumpySphere(double r, int levels, double bump, unsigned seed) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  WallMesh m;
  m.vertices_m = {Vec3(-1, t, 0), Vec3(1, t, 0),  Vec3(-1, -t, 0), Vec3(1, -t, 0), Vec3(0, -1, t), Vec3(0, 1, t),
                  Vec3(0, -1, -t), Vec3(0, 1, -t), Vec3(t, 0, -1), Vec3(t, 0, 1),  Vec3(-t, 0, -1), Vec3(-t, 0, 1)};
  m.triangles = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
                 {11, 10, 2}, {10, 7, 6}, {7, 1, 8},   {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
                 {3, 8, 9},  {4, 9, 5},  {2, 4, 11},  {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (Vec3& v : m.vertices_m) v.normalize();
  for (int l = 0; l < levels; ++l) {
    std::vector<Eigen::Vector3i> next;
    std::map<std::pair<int, int>, int> middle;
    auto mid = [&](int a, int b) {
      const auto key = std::make_pair(std::min(a, b), std::max(a, b));
      auto it = middle.find(key);
      if (it != middle.end()) return it->second;
      m.vertices_m.push_back((m.vertices_m[a] + m.vertices_m[b]).normalized());
      return middle[key] = static_cast<int>(m.vertices_m.size()) - 1;
    };
    for (const Eigen::Vector3i& f : m.triangles) {
      const int ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
      next.push_back({f[0], ab, ca});
      next.push_back({f[1], bc, ab});
      next.push_back({f[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    m.triangles = next;
  }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-bump, bump);
  for (Vec3& v : m.vertices_m) v *= r * (1.0 + u(rng));
  return m;
}

// A model of one coil (straight or with a rest shape) inside the wall
// `mesh` (default compliance, contacts on); a failure names what failed.
inline SimModel CoilInWall(RestShapeKind kind, double length_m, int elements, double loop_diameter_m, const WallMesh& mesh) {
  SimModel model;
  CoilSpec spec;
  spec.shape.kind = kind;
  spec.shape.length_m = length_m;
  spec.shape.loop_diameter_m = loop_diameter_m;
  spec.shape.element_count = elements;
  spec.primary_diameter_m = 0.254e-3;
  CoilModel coil;
  std::string error;
  EXPECT_TRUE(BuildCoilModel(spec, &coil, &error)) << error;
  model.coils.push_back(coil);
  model.time_step_s = 1e-3;
  model.wall = WallModel::Build(mesh, WallCompliance{}, &error);
  EXPECT_TRUE(model.wall) << error;
  return model;
}

}  // namespace coilsim::physics::test_walls
