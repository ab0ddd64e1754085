// The hand-over between the passes that write HDR radiance into a storage image (ShadePass,
// ReferencePass) and the tone mapper that reads it (TonemapPass): the state the image is left in.
#pragma once
#include "vk/barriers.h"

namespace prism {

inline constexpr ImageState kHdrReadyState{VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_READ_BIT,
                                           VK_IMAGE_LAYOUT_GENERAL};

}  // namespace prism
