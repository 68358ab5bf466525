#pragma once
// Segmentation of an angiography volume into the aneurysm wall (paper section
// 2, "Patient-Specific Aneurysm Model"): the stages in order, each a free
// function of its own header, and RunPipeline, a flat list of their calls.
//
//   read            volume_io.h      ReadVolume (origin, spacing, direction; LPS, m)
//   crop            region.h         Crop (optional index box)
//   threshold       region.h         SelectRegion (user threshold or Otsu; 6-connected part at the seed or the largest)
//   marching-cubes  iso_surface.h    ExtractIsoSurface of RegionImage at the threshold (closed at the border)
//   active-surface  active_surface.h ExternalField + RefineSurface
//   sac             sac.h            IsolateSac at the neck plane; morphology
//
// This library reads no clock: callers that time the stages (the command
// line, the benchmark) do so in the stage callback.
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "segmentation/active_surface.h"
#include "segmentation/mesh.h"
#include "segmentation/mesh_check.h"
#include "segmentation/region.h"
#include "segmentation/sac.h"
#include "segmentation/volume.h"

namespace coilsim::segmentation {

struct StageInfo {
  const char* name;
  const char* description;
};

// The stages of the pipeline, in order.
const std::vector<StageInfo>& PipelineStages();

struct PipelineParams {
  std::optional<CropBox> crop;                  // voxels, applied first
  std::optional<double> threshold;              // intensity; Otsu when absent
  std::optional<Eigen::Vector3d> seed_m;        // m, W; the largest component when absent
  bool refine = true;                           // run the active surface
  ActiveSurfaceParams active;
  std::optional<NeckPlane> neck;                // no sac isolation when absent
  double sac_radius_m = 10e-3;                  // m, the sac ball of IsolateSac (0: no ball)
};

struct PipelineResult {
  RegionStats region;
  TriMesh initial_wall;          // marching cubes, m
  TriMesh wall;                  // refined (or the initial one when refine is off), m
  MeshReport wall_report;
  ActiveSurfaceStats active;
  bool has_sac = false;
  SacResult sac;
};

// Runs the stages after reading. `on_stage` (optional) is called with each
// stage's name when it has finished. False (with the stage's message) when a
// stage fails; `out` then holds what the earlier stages produced.
bool RunPipeline(const Volume& volume, const PipelineParams& params, PipelineResult* out, std::string* error,
                 const std::function<void(const char* stage)>& on_stage = {});

}  // namespace coilsim::segmentation
