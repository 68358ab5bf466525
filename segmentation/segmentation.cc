#include "segmentation/segmentation.h"

namespace coilsim::segmentation {

const std::vector<StageInfo>& PipelineStages() {
  static const std::vector<StageInfo> stages = {
      {"read", "read the volume with its physical geometry (origin, spacing, direction)"},
      {"threshold", "region of interest: user threshold or Otsu, connected component at a seed"},
      {"marching-cubes", "initial triangulated surface of the region"},
      {"active-surface", "refine: minimise sum |v - mean(neighbours)| - lambda |grad I(v)|"},
      {"sac", "cut the sac at the neck plane; wall mesh, closed sac, morphology"},
  };
  return stages;
}

}  // namespace coilsim::segmentation
