#pragma once
// Segmentation of an angiography volume into the aneurysm wall (paper section 2,
// "Patient-Specific Aneurysm Model"). The pipeline arrives with the
// Segmentation issue; until then this library only names its stages so that
// coilsim-segment can describe them.
#include <string>
#include <vector>

namespace coilsim::segmentation {

struct StageInfo {
  const char* name;
  const char* description;
};

// The stages of the pipeline, in order.
const std::vector<StageInfo>& PipelineStages();

}  // namespace coilsim::segmentation
