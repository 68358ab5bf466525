#include "segmentation/segmentation.h"

#include "segmentation/iso_surface.h"

namespace coilsim::segmentation {

const std::vector<StageInfo>& PipelineStages() {
  static const std::vector<StageInfo> stages = {
      {"read", "read the volume with its physical geometry (origin, spacing, direction; LPS, mm in files)"},
      {"crop", "optional index box (--crop i0,j0,k0,i1,j1,k1), world positions kept"},
      {"threshold", "region of interest: I >= T (--threshold, else Otsu), the 6-connected part at --seed (else the "
                    "largest)"},
      {"marching-cubes", "initial triangulated surface of the region at T (VTK flying edges), closed at the border"},
      {"active-surface", "refine: minimise sum |v - mean(neighbours)| - lambda |grad I_s(v)| (--lambda, --step, "
                         "--iterations, --smoothing-voxels)"},
      {"sac", "cut the sac at the neck plane (--neck-point/--neck-normal or --neck-p1/p2/p3): sac wall, closed sac, "
              "neck contour, morphology"},
  };
  return stages;
}

bool RunPipeline(const Volume& input, const PipelineParams& params, PipelineResult* out, std::string* error,
                 const std::function<void(const char* stage)>& on_stage) {
  *out = PipelineResult();
  const auto done = [&](const char* stage) {
    if (on_stage) on_stage(stage);
  };
  Volume cropped;
  const Volume* volume = &input;
  if (params.crop) {
    if (!Crop(input, *params.crop, &cropped, error)) return false;
    volume = &cropped;
    done("crop");
  }
  std::vector<std::uint8_t> mask;
  if (!SelectRegion(*volume, params.threshold, params.seed_m, &mask, &out->region, error)) return false;
  done("threshold");
  IsoSurfaceOptions iso;
  iso.level = out->region.threshold;
  if (!ExtractIsoSurface(RegionImage(*volume, mask, iso.level), iso, &out->initial_wall, error)) return false;
  done("marching-cubes");
  out->wall = out->initial_wall;
  if (params.refine) {
    if (!RefineSurface(ExternalField(*volume, params.active.smoothing_sigma_voxels), params.active, &out->wall,
                       &out->active, error)) {
      return false;
    }
    done("active-surface");
  }
  out->wall_report = CheckMesh(out->wall);
  if (params.neck) {
    if (!IsolateSac(out->wall, *params.neck, params.sac_radius_m, &out->sac, error)) return false;
    out->has_sac = true;
    done("sac");
  }
  return true;
}

}  // namespace coilsim::segmentation
