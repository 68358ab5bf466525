#pragma once
// Initial surface: marching cubes (Lorensen & Cline 1987, paper ref. [10]) of
// a volume at a level, through VTK's vtkFlyingEdges3D (same case table as
// vtkMarchingCubes, so the same triangles), in physical space.
//
// The contour runs in the voxel index frame V (origin 0, spacing 1) and every
// point is then mapped with p_W = origin + direction diag(spacing) ijk, which
// is exact for the linear interpolation along grid edges and honours any
// direction matrix (vtkFlyingEdges3D 9.1 ignores the image's direction).
#include <string>

#include "segmentation/mesh.h"
#include "segmentation/volume.h"

namespace coilsim::segmentation {

struct IsoSurfaceOptions {
  double level = 0.0;          // intensity of the iso-surface
  bool inside_above = true;    // the solid is where I > level (angiography); false: I < level (level sets)
  // Pad the grid with one layer of "outside" samples so that a region
  // touching the volume border still gives a closed surface. Off: the
  // surface stops at the border (as VMTK's marching cubes does).
  bool close_at_border = true;
};

// `out` is oriented as mesh.h says (normals out of the solid); vertices are
// shared between triangles (one per cut grid edge). False (with a message) for an empty volume or
// when no surface is found.
bool ExtractIsoSurface(const Volume& volume, const IsoSurfaceOptions& options, TriMesh* out, std::string* error);

}  // namespace coilsim::segmentation
