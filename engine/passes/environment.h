// The distant environment on the GPU: an RGBA32F cube with its box mip chain, sampled along a
// direction at the LOD of the reader's footprint (so that a small, bright sun is averaged, not
// point-sampled).
#pragma once
#include <array>

#include "io/cube_sampling.h"
#include "scene/scene.h"
#include "vk/barriers.h"
#include "vk/commands.h"
#include "vk/resources.h"

namespace prism {

struct EnvironmentMap {
  // Where the cube is after loading: sampled by compute and fragment shaders.
  static constexpr ImageState kReadyState{VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                                          VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
  Image cube;
  UniqueSampler sampler;
  std::array<glm::vec3, 9> irradianceSH{};  // E(n) as SH (shaders/shared.h GpuSH), before intensity
  size_t nonFinite = 0;
};

// Loads the scene's environment (a file, six faces, or a constant colour), uploads it and builds
// its mips. Reports sanitized texels once on stderr.
EnvironmentMap loadEnvironment(const Context& ctx, CommandRunner& runner, const Environment& env);
// Uploads a host cube (sanitized already) and builds its mips.
EnvironmentMap uploadEnvironment(const Context& ctx, CommandRunner& runner, const CubeImage& cube);

}  // namespace prism
