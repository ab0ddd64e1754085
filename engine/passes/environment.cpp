#include "passes/environment.h"

#include <cstdio>

#include "io/environment_io.h"
#include "passes/mip_chain.h"
#include "reference/prefilter_reference.h"
#include "vk/barriers.h"
#include "vk/check.h"
#include "vk/transfer.h"

namespace prism {

EnvironmentMap loadEnvironment(const Context& ctx, CommandRunner& runner, const Environment& env) {
  EnvironmentCube source;
  if (!env.file.empty()) {
    source = loadEnvironmentFile(env.file);
  } else if (!env.faces[0].empty()) {
    source = loadEnvironmentFaces(env.faces);
  } else {
    source.cube = makeCube(1);
    for (ImageData& face : source.cube.faces) face.pixels = {env.color.r, env.color.g, env.color.b, 1.0f};
  }
  // What the messages name: the lat-long or cube file, or the six faces' folder.
  const std::string what = !env.file.empty()        ? env.file.string()
                           : !env.faces[0].empty() ? env.faces[0].parent_path().string() + " (environment.faces)"
                                                   : std::string("environment.color");
  if (source.nonFinite || source.negative)
    std::fprintf(stderr, "prism: warning: %s: %zu non-finite and %zu negative texels were set to 0\n", what.c_str(),
                 source.nonFinite, source.negative);

  if (source.cube.size > ctx.limits().maxImageDimensionCube)
    throw Error(what + ": environment face size " + std::to_string(source.cube.size) +
                " exceeds the device's maxImageDimensionCube");
  EnvironmentMap e = uploadEnvironment(ctx, runner, source.cube);
  e.nonFinite = source.nonFinite;
  return e;
}

EnvironmentMap uploadEnvironment(const Context& ctx, CommandRunner& runner, const CubeImage& cube) {
  EnvironmentMap e;
  reference::Environment hostTexels = reference::fromCube(cube);
  reference::SH9 sh = reference::irradianceSH9(reference::projectRadianceSH9(hostTexels));
  for (size_t k = 0; k < 9; ++k) e.irradianceSH[k] = glm::vec3(sh[k]);
  const uint32_t n = cube.size;
  ImageDesc desc;
  desc.format = VK_FORMAT_R32G32B32A32_SFLOAT;
  desc.width = desc.height = n;
  desc.mipLevels = mipCount(n);
  desc.cube = true;
  desc.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT |
               VK_IMAGE_USAGE_TRANSFER_SRC_BIT;  // (read back for the reference's sampling table)
  e.cube = createImage(ctx, desc);
  std::vector<float> texels;
  texels.reserve(size_t(n) * n * 24);
  for (const ImageData& face : cube.faces) texels.insert(texels.end(), face.pixels.begin(), face.pixels.end());
  uploadImage(ctx, runner, e.cube, std::as_bytes(std::span(texels)), state::computeWrite);

  MipChain mips(ctx);
  VkCommandBuffer cmd = runner.begin();
  mips.record(cmd, e.cube, EnvironmentMap::kReadyState);
  runner.submitAndWait();
  e.sampler = createSampler(ctx, {});
  return e;
}

}  // namespace prism
