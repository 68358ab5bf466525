#pragma once
// The fluoroscopic (2D) view of a deployment: a parallel projection along a
// C-arm beam direction, rasterised on a square-pixel image grid. Gives the 2D
// CESR (projected sac area covered by the projected coil / projected sac
// area, paper section 4) and the attenuation inputs of a simulated
// fluoroscopic image (chord length through the lumen and through the coil).
// Pure geometry, no I/O: the image is written by segmentation/image_io.h.
//
// C-arm convention (docs/metrics.md): W is read as the patient frame LPS
// (x towards the patient's left, y posterior, z head). At LAO = CRA = 0 the
// beam runs from the source behind the patient to the detector in front
// (beam = -y, anterior-posterior view), the image's right is the patient's
// left (+x) and its top the head (+z). LAO a turns the detector towards the
// patient's left, CRA b tilts it towards the head:
//   beam = (sin a cos b, -cos a cos b, sin b);  RAO = -LAO, CAU = -CRA.
// Image up = +z made orthogonal to the beam (-y when the beam is along z),
// image right = up x beam.
#include <cstdint>
#include <vector>

#include "physics/metrics.h"

namespace coilsim::physics {

struct ViewFrame {
  Vec3 beam = -Vec3::UnitY();   // 1, unit, source -> detector
  Vec3 right = Vec3::UnitX();   // 1, unit, image right
  Vec3 up = Vec3::UnitZ();      // 1, unit, image up
};

ViewFrame ViewFromCArm(double lao_rad, double cra_rad);
// A view along `beam` (any length > 0) with image up as close to `up_hint` as possible.
ViewFrame ViewFromDirection(const Vec3& beam, const Vec3& up_hint);

// Pixel (i, j): column i from the left, row j from the top; its centre is at
// right = u0 + (i + 1/2) p, up = v_top - (j + 1/2) p in the view frame.
struct ImageGrid {
  double u0_m = 0.0;     // m, left edge along `right`
  double v_top_m = 0.0;  // m, top edge along `up`
  double pixel_m = 20e-6;  // m, p
  int width = 0, height = 0;  // pixels
  size_t size() const { return static_cast<size_t>(width) * height; }
};

// A grid covering the projected sac wall with `margin_m` on each side.
ImageGrid GridAroundSac(const SacGeometry& sac, const ViewFrame& view, double pixel_m, double margin_m);

struct FluoroProjection {
  ImageGrid grid;
  std::vector<uint8_t> sac_mask;   // 1 where a pixel centre is inside the projected sac wall
  std::vector<uint8_t> coil_mask;  // 1 where it is within d / 2 of a projected coil segment
  double sac_area_m2 = 0.0;        // m^2, projected sac area (pixel count x p^2)
  double cesr_2d = 0.0;            // 1, |sac and coil| / |sac|
};

// The whole coil counts, as on the fluoroscope (also parts outside the sac
// that project onto it); skipped elements do not.
FluoroProjection ProjectView(const SacGeometry& sac, const std::vector<CoilCurve>& coils, const ViewFrame& view,
                             const ImageGrid& grid);

// Chord length (m) of the pixel's ray through the lumen of a closed wall mesh:
// the sum over the triangles covering the pixel of sign(n_out . beam) x depth.
std::vector<float> LumenThickness(const WallMesh& wall, const ViewFrame& view, const ImageGrid& grid);

// Chord length (m) of the pixel's ray through the coil wire, per pixel the
// largest over the segments of 2 sqrt(r^2 - rho^2) (rho: distance from the
// projected axis; a wire across the beam; overlaps of loops not summed).
std::vector<float> CoilThickness(const std::vector<CoilCurve>& coils, const ViewFrame& view, const ImageGrid& grid);

}  // namespace coilsim::physics
