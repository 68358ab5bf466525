#include "server/wall_builder.h"

#include "segmentation/mesh_check.h"
#include "segmentation/mesh_io.h"
#include "segmentation/phantom_mesh.h"

namespace coilsim::server {
namespace {

physics::WallMesh ToWallMesh(const segmentation::TriMesh& mesh) {
  physics::WallMesh out;
  out.vertices_m.reserve(mesh.vertices_m.rows());
  for (Eigen::Index i = 0; i < mesh.vertices_m.rows(); ++i) out.vertices_m.emplace_back(mesh.vertices_m.row(i).transpose());
  out.triangles.reserve(mesh.triangles.rows());
  for (Eigen::Index f = 0; f < mesh.triangles.rows(); ++f) out.triangles.emplace_back(mesh.triangles.row(f).transpose());
  return out;
}

}  // namespace

bool BuildWall(bool neck_given, Case* c, std::string* error) {
  segmentation::TriMesh mesh;
  switch (c->wall.kind) {
    case WallKind::kNone:
      c->wall_mesh = physics::WallMesh{};
      c->model.wall = nullptr;
      return true;
    case WallKind::kSphere:
      if (!(c->wall.inner_diameter_m > 0.0)) {
        *error = "case.wall.inner_diameter_mm must be positive";
        return false;
      }
      mesh = segmentation::MakeSphereSac(c->wall.inner_diameter_m, c->wall.center_m, c->wall.subdivisions);
      break;
    case WallKind::kEllipsoid:
      mesh = segmentation::MakeEllipsoidSac(c->wall.inner_axes_m, c->wall.center_m, c->wall.subdivisions);
      if (mesh.triangles.rows() == 0) {
        *error = "case.wall: the ellipsoid needs positive, finite inner_axes_mm, a finite center_mm and "
                 "subdivisions 1..7";
        return false;
      }
      break;
    case WallKind::kSidewall: {
      segmentation::SidewallParams p;
      p.vessel_radius_m = c->wall.vessel_radius_m;
      p.vessel_length_m = c->wall.vessel_length_m;
      p.sac_diameter_m = c->wall.sac_diameter_m;
      p.neck_diameter_m = c->wall.neck_diameter_m;
      segmentation::SidewallPhantom phantom = segmentation::MakeSidewallAneurysm(p);
      if (!phantom.ok()) {
        *error = "sidewall phantom: " + phantom.error;
        return false;
      }
      mesh = std::move(phantom.mesh);
      if (!neck_given) {
        c->neck.point_m = phantom.neck.point_m;
        c->neck.normal = phantom.neck.normal;
      }
      break;
    }
    case WallKind::kMesh:
      if (!segmentation::ReadMesh(c->wall.mesh_path, c->wall.mesh_unit_m, &mesh, error)) return false;
      break;
  }
  const segmentation::MeshReport report = segmentation::CheckMesh(mesh);
  if (!report.closed || !report.edge_manifold || !report.consistently_oriented) {
    *error = "the wall mesh must be closed, edge-manifold and consistently oriented (a lumen surface)";
    return false;
  }
  if (report.signed_volume_m3 < 0.0) segmentation::FlipOrientation(&mesh);  // normals out of the lumen
  c->wall_mesh = ToWallMesh(mesh);
  c->model.wall = physics::WallModel::Build(c->wall_mesh, c->wall.compliance, error);
  return c->model.wall != nullptr;
}

}  // namespace coilsim::server
