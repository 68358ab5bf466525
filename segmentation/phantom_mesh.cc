#include "segmentation/phantom_mesh.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <utility>
#include <vector>

#include <Eigen/Geometry>
#include <vtkFloatArray.h>
#include <vtkFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkQuadricDecimation.h>

#include "segmentation/mesh_check.h"
#include "segmentation/mesh_io.h"
#include "segmentation/phantom_shape.h"

namespace coilsim::segmentation {
namespace {

using Eigen::Vector3d;

// The regular icosahedron with vertices (0, +-1, +-phi) and its cyclic
// permutations (circumradius sqrt(1 + phi^2)), faces found as the vertex
// triples at mutual distance 2 (the edge length) and ordered so that their
// normals point away from the centre.
void Icosahedron(std::vector<Vector3d>* vertices, std::vector<Eigen::Vector3i>* faces) {
  const double phi = 0.5 * (1.0 + std::sqrt(5.0));
  vertices->clear();
  for (double s1 : {-1.0, 1.0}) {
    for (double s2 : {-1.0, 1.0}) {
      vertices->emplace_back(0.0, s1, s2 * phi);
      vertices->emplace_back(s1, s2 * phi, 0.0);
      vertices->emplace_back(s2 * phi, 0.0, s1);
    }
  }
  const auto is_edge = [&](int i, int j) { return std::abs(((*vertices)[i] - (*vertices)[j]).norm() - 2.0) < 1e-9; };
  faces->clear();
  const int n = static_cast<int>(vertices->size());
  for (int i = 0; i < n; ++i) {
    for (int j = i + 1; j < n; ++j) {
      for (int k = j + 1; k < n; ++k) {
        if (!is_edge(i, j) || !is_edge(j, k) || !is_edge(i, k)) continue;
        const Vector3d& a = (*vertices)[i];
        const Vector3d& b = (*vertices)[j];
        const Vector3d& c = (*vertices)[k];
        const bool outward = (b - a).cross(c - a).dot(a + b + c) > 0.0;
        faces->emplace_back(i, outward ? j : k, outward ? k : j);
      }
    }
  }
}

// One 1-to-4 split of every triangle; edge midpoints are shared through `midpoint`.
void Subdivide(std::vector<Vector3d>* vertices, std::vector<Eigen::Vector3i>* faces) {
  std::map<std::pair<int, int>, int> midpoint;
  const auto mid = [&](int i, int j) {
    const std::pair<int, int> key(std::min(i, j), std::max(i, j));
    const auto found = midpoint.find(key);
    if (found != midpoint.end()) return found->second;
    vertices->push_back(0.5 * ((*vertices)[i] + (*vertices)[j]));
    const int index = static_cast<int>(vertices->size()) - 1;
    midpoint.emplace(key, index);
    return index;
  };
  std::vector<Eigen::Vector3i> finer;
  finer.reserve(4 * faces->size());
  for (const Eigen::Vector3i& f : *faces) {
    const int ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
    finer.emplace_back(f[0], ab, ca);
    finer.emplace_back(f[1], bc, ab);
    finer.emplace_back(f[2], ca, bc);
    finer.emplace_back(ab, bc, ca);
  }
  faces->swap(finer);
}

bool Positive(double x) { return std::isfinite(x) && x > 0.0; }

// The icosahedron subdivided `subdivisions` times, every vertex projected onto
// the unit sphere (directions from the centre), faces oriented outwards.
void UnitIcosphere(int subdivisions, std::vector<Vector3d>* directions, std::vector<Eigen::Vector3i>* faces) {
  Icosahedron(directions, faces);
  for (int s = 0; s < subdivisions; ++s) Subdivide(directions, faces);
  for (Vector3d& v : *directions) v.normalize();
}

// The unit icosphere under x -> center_m + semi_axes_m .* x (a positive
// diagonal scaling keeps the faces' orientation).
TriMesh ScaledIcosphere(const Vector3d& semi_axes_m, const Vector3d& center_m, int subdivisions) {
  std::vector<Vector3d> directions;
  std::vector<Eigen::Vector3i> faces;
  UnitIcosphere(subdivisions, &directions, &faces);
  TriMesh mesh;
  mesh.vertices_m.resize(static_cast<Eigen::Index>(directions.size()), 3);
  for (size_t i = 0; i < directions.size(); ++i) {
    mesh.vertices_m.row(static_cast<Eigen::Index>(i)) = (center_m + semi_axes_m.cwiseProduct(directions[i])).transpose();
  }
  mesh.triangles.resize(static_cast<Eigen::Index>(faces.size()), 3);
  for (size_t f = 0; f < faces.size(); ++f) mesh.triangles.row(static_cast<Eigen::Index>(f)) = faces[f].transpose();
  return mesh;
}

}  // namespace

TriMesh MakeSphereSac(double inner_diameter_m, const Eigen::Vector3d& center_m, int subdivisions) {
  if (!Positive(inner_diameter_m) || !center_m.allFinite() || subdivisions < 0 || subdivisions > 8) return TriMesh();
  return ScaledIcosphere(Vector3d::Constant(0.5 * inner_diameter_m), center_m, subdivisions);
}

TriMesh MakeEllipsoidSac(const Eigen::Vector3d& inner_axes_m, const Eigen::Vector3d& center_m, int subdivisions) {
  if (!Positive(inner_axes_m.x()) || !Positive(inner_axes_m.y()) || !Positive(inner_axes_m.z()) ||
      !center_m.allFinite() || subdivisions < 0 || subdivisions > 8) {
    return TriMesh();
  }
  return ScaledIcosphere(0.5 * inner_axes_m, center_m, subdivisions);
}

SidewallPhantom MakeSidewallAneurysm(const SidewallParams& p) {
  SidewallPhantom out;
  if (!Positive(p.vessel_radius_m) || !Positive(p.vessel_length_m) || !Positive(p.sac_diameter_m) ||
      !Positive(p.neck_diameter_m) || !Positive(p.grid_step_m) || !std::isfinite(p.blend_width_m) ||
      p.blend_width_m < 0.0 || p.target_triangle_count < 0) {
    out.error = "sidewall phantom: sizes must be positive and finite (blend width >= 0, triangle count >= 0)";
    return out;
  }
  // The construction in mm (unit scale for the VTK filters); m at the end.
  const double r = 1e3 * p.vessel_radius_m;
  const double half_length = 0.5e3 * p.vessel_length_m;
  const double rs = 0.5e3 * p.sac_diameter_m;
  const double a = 0.5e3 * p.neck_diameter_m;
  const double k = 1e3 * p.blend_width_m;
  const double h = 1e3 * p.grid_step_m;
  if (a >= rs) {
    out.error = "sidewall phantom: the neck diameter must be smaller than the sac diameter";
    return out;
  }
  const double c = r + std::sqrt(rs * rs - a * a);
  // Neck curve on the cylinder (y, z) = r (sin t, cos t): x^2 = rs^2 - r^2 - c^2 + 2 c r cos t,
  // for |t| <= t_max, cos t_max = (r^2 + c^2 - rs^2) / (2 c r).
  const double cos_t_max = (r * r + c * c - rs * rs) / (2.0 * c * r);
  if (cos_t_max <= -1.0) {
    out.error = "sidewall phantom: the sac reaches below the vessel and would swallow its cross-section";
    return out;
  }
  if (half_length < rs + r) {
    out.error = "sidewall phantom: the vessel must be longer than sac diameter + vessel diameter, so that the "
                "caps stay away from the sac";
    return out;
  }
  if (h > 0.25 * r) {
    out.error = "sidewall phantom: the grid step must be at most a quarter of the vessel radius";
    return out;
  }

  // Neck plane: by the x -> -x and y -> -y symmetry of the neck curve its
  // least-squares plane is z = const (the other two spreads are much larger
  // for any neck this construction accepts); the constant is the arc-length
  // mean of z along the curve.
  {
    const double t_max = std::acos(std::min(1.0, cos_t_max));
    const int samples = 4000;
    double length = 0.0, z_sum = 0.0;
    Vector3d previous;
    for (int i = 0; i <= samples; ++i) {
      const double t = -t_max + 2.0 * t_max * i / samples;
      const double x2 = rs * rs - r * r - c * c + 2.0 * c * r * std::cos(t);
      const Vector3d q(std::sqrt(std::max(x2, 0.0)), r * std::sin(t), r * std::cos(t));
      if (i > 0) {
        const double ds = (q - previous).norm();
        length += ds;
        z_sum += ds * 0.5 * (q.z() + previous.z());
      }
      previous = q;
    }
    out.neck.point_m = Vector3d(0.0, 0.0, 1e-3 * z_sum / length);
    out.neck.normal = Vector3d::UnitZ();
    out.neck_width_across_m = 2e-3 * r * std::sin(t_max);
  }
  out.sac_center_m = Vector3d(0.0, 0.0, 1e-3 * c);
  out.sac_radius_m = 1e-3 * rs;

  // Sample the implicit function (mm) on the grid.
  const double margin = 3.0 * h + 0.25 * k;
  const Vector3d lo(-half_length - margin, -std::max(r, rs) - margin, -r - margin);
  const Vector3d hi(half_length + margin, std::max(r, rs) + margin, c + rs + margin);
  const Eigen::Vector3i dims = ((hi - lo) / h).array().ceil().cast<int>() + 1;
  const double point_count = static_cast<double>(dims[0]) * dims[1] * dims[2];
  if (point_count > 2e8) {
    out.error = "sidewall phantom: the grid step is too fine (more than 2e8 grid points)";
    return out;
  }
  vtkNew<vtkImageData> image;
  image->SetDimensions(dims[0], dims[1], dims[2]);
  image->SetSpacing(h, h, h);
  image->SetOrigin(lo.x(), lo.y(), lo.z());
  vtkNew<vtkFloatArray> distance;
  distance->SetName("distance_mm");
  distance->SetNumberOfTuples(static_cast<vtkIdType>(point_count));
  const Vector3d sac_center(0.0, 0.0, c);
  vtkIdType id = 0;
  for (int iz = 0; iz < dims[2]; ++iz) {
    for (int iy = 0; iy < dims[1]; ++iy) {
      for (int ix = 0; ix < dims[0]; ++ix, ++id) {
        const Vector3d q = lo + h * Vector3d(ix, iy, iz);
        const double d = SmoothMin(CappedCylinderDistance(q, r, half_length), (q - sac_center).norm() - rs, k);
        distance->SetValue(id, static_cast<float>(d));
      }
    }
  }
  image->GetPointData()->SetScalars(distance);

  vtkNew<vtkFlyingEdges3D> contour;
  contour->SetInputData(image);
  contour->SetValue(0, 0.0);
  contour->ComputeNormalsOff();
  contour->ComputeGradientsOff();
  contour->ComputeScalarsOff();
  contour->Update();
  vtkPolyData* surface = contour->GetOutput();

  vtkNew<vtkQuadricDecimation> decimate;
  const vtkIdType contour_triangles = surface->GetNumberOfPolys();
  if (p.target_triangle_count > 0 && contour_triangles > p.target_triangle_count) {
    decimate->SetInputData(surface);
    decimate->SetTargetReduction(1.0 - static_cast<double>(p.target_triangle_count) / contour_triangles);
    decimate->VolumePreservationOn();
    decimate->Update();
    surface = decimate->GetOutput();
  }

  std::string why;
  if (!PolyDataToTriMesh(surface, 1e-3, &out.mesh, &why)) {
    out.error = "sidewall phantom: the extracted surface is unusable: " + why;
    out.mesh = TriMesh();
    return out;
  }
  MeshReport report = CheckMesh(out.mesh);
  if (report.signed_volume_m3 < 0.0) {
    FlipOrientation(&out.mesh);
    report = CheckMesh(out.mesh);
  }
  if (!report.IsClosedOutwardWall()) {
    out.error = "sidewall phantom: the surface is not a closed, manifold, consistently oriented wall (" +
                std::to_string(report.boundary_edge_count) + " boundary, " +
                std::to_string(report.non_manifold_edge_count) + " non-manifold, " +
                std::to_string(report.inconsistent_edge_count) + " inconsistent edges); try another grid step";
    out.mesh = TriMesh();
    return out;
  }
  return out;
}

}  // namespace coilsim::segmentation
