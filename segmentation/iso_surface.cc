#include "segmentation/iso_surface.h"

#include <algorithm>
#include <cmath>

#include <vtkFloatArray.h>
#include <vtkFlyingEdges3D.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>

#include "segmentation/mesh_io.h"

namespace coilsim::segmentation {

bool ExtractIsoSurface(const Volume& volume, const IsoSurfaceOptions& options, TriMesh* out, std::string* error) {
  *out = TriMesh();
  const auto fail = [&](const std::string& why) {
    if (error) *error = "marching cubes: " + why;
    return false;
  };
  if (volume.values.empty() || volume.values.size() != volume.VoxelCount()) return fail("the volume is empty");
  if (!std::isfinite(options.level)) return fail("the level must be finite");
  const int pad = options.close_at_border ? 1 : 0;
  const Eigen::Vector3i dims = volume.size + Eigen::Vector3i::Constant(2 * pad);
  vtkNew<vtkImageData> image;
  image->SetDimensions(dims[0], dims[1], dims[2]);
  image->SetOrigin(-pad, -pad, -pad);
  image->SetSpacing(1.0, 1.0, 1.0);
  vtkNew<vtkFloatArray> scalars;
  scalars->SetNumberOfTuples(static_cast<vtkIdType>(dims[0]) * dims[1] * dims[2]);
  float* dst = scalars->GetPointer(0);
  if (pad) {
    // One voxel-size step beyond the level on the outside.
    const auto [lo, hi] = std::minmax_element(volume.values.begin(), volume.values.end());
    const double range = std::max(1e-6, static_cast<double>(*hi - *lo));
    const float outside = static_cast<float>(options.inside_above ? std::min<double>(*lo, options.level - range)
                                                                  : std::max<double>(*hi, options.level + range));
    std::fill(dst, dst + scalars->GetNumberOfTuples(), outside);
  }
  for (int k = 0; k < volume.size[2]; ++k) {
    for (int j = 0; j < volume.size[1]; ++j) {
      const float* src = &volume.values[volume.Linear(0, j, k)];
      std::copy(src, src + volume.size[0],
                dst + (static_cast<std::size_t>(k + pad) * dims[1] + (j + pad)) * dims[0] + pad);
    }
  }
  image->GetPointData()->SetScalars(scalars);

  vtkNew<vtkFlyingEdges3D> contour;
  contour->SetInputData(image);
  contour->SetValue(0, options.level);
  contour->ComputeNormalsOff();
  contour->ComputeGradientsOff();
  contour->ComputeScalarsOff();
  contour->Update();
  vtkPolyData* surface = contour->GetOutput();
  if (surface->GetNumberOfPolys() == 0) return fail("no surface at level " + std::to_string(options.level));

  // Index frame -> world frame, in place (double precision for the mapping).
  vtkPoints* points = surface->GetPoints();
  const Eigen::Matrix3d linear = volume.IndexToWorldLinear();
  vtkNew<vtkPoints> world;
  world->SetDataTypeToDouble();
  world->SetNumberOfPoints(points->GetNumberOfPoints());
  for (vtkIdType i = 0; i < points->GetNumberOfPoints(); ++i) {
    double p[3];
    points->GetPoint(i, p);
    const Eigen::Vector3d w = volume.origin_m + linear * Eigen::Vector3d(p[0], p[1], p[2]);
    world->SetPoint(i, w.data());
  }
  surface->SetPoints(world);
  std::string why;
  if (!PolyDataToTriMesh(surface, 1.0, out, &why)) return fail(why);
  // vtkFlyingEdges3D orders each triangle so that its normal points towards
  // decreasing values (the gradient points inward for inside_above): that is
  // outward for inside_above in the index frame. The map to W keeps this
  // unless it mirrors (det < 0); a level-set (inside below) is the reverse.
  const bool mirrored = linear.determinant() < 0.0;
  if (mirrored == options.inside_above) {
    for (Eigen::Index f = 0; f < out->triangles.rows(); ++f) std::swap(out->triangles(f, 1), out->triangles(f, 2));
  }
  return true;
}

}  // namespace coilsim::segmentation
