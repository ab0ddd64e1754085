#include "passes/reference_pass.h"

#include <algorithm>

#include "passes/environment_sampler.h"
#include "shared.h"
#include "vk/transfer.h"

namespace prism {

namespace {
// The finest level of the environment with at most this many texels per face is what its sampling
// table draws from (6 x 256^2 entries, 6 MiB; a 69 000 sun of a 1k lat-long keeps its own texels).
constexpr uint32_t kTableFaceSize = 256;
}  // namespace

ReferencePass::ReferencePass(const Context& ctx, CommandRunner& runner, const EnvironmentMap& env, uint32_t width,
                             uint32_t height, uint32_t samples, const TraceFeatures& features)
    : ctx_(ctx),
      program_(createComputeProgram(ctx, loadShader(ctx, "reference.comp"), sizeof(gpu::ReferencePush),
                                    {PRISM_REFERENCE_GROUP, PRISM_REFERENCE_GROUP, 1}, features.constants())),
      samples_(std::max(1u, samples)) {
  uint32_t level = 0;
  while ((env.cube.desc.width >> level) > kTableFaceSize) ++level;
  const CubeImage cube = readbackCube(ctx, runner, env.cube, EnvironmentMap::kReadyState, level);
  const std::vector<gpu::GpuEnvSample> table = environmentSamplingTable(cube);
  envTableSize_ = table.empty() ? 0 : cube.size;
  envTable_ = uploadStorageBuffer(ctx, runner, std::as_bytes(std::span(table)),
                                  std::max<VkDeviceSize>(sizeof(gpu::GpuEnvSample), table.size() * sizeof(gpu::GpuEnvSample)));
  ImageDesc d;
  d.format = VK_FORMAT_R16G16B16A16_SFLOAT;
  d.width = width;
  d.height = height;
  d.usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  hdr_ = createImage(ctx, d);
}

std::vector<uint8_t> ReferencePass::objectMask(const ImageData& referenceHdr, uint32_t object) {
  std::vector<uint8_t> mask(size_t(referenceHdr.width) * referenceHdr.height);
  for (size_t k = 0; k < mask.size(); ++k)
    mask[k] = referenceHdr.pixels[k * referenceHdr.channels + referenceHdr.channels - 1] == float(object + 1);
  return mask;
}

void ReferencePass::record(VkCommandBuffer cmd, std::span<const Bind> scene, uint32_t seed) {
  ImageState before{kHdrReadyState.stage, VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED};
  pipelineBarrier(cmd, {}, {imageBarrier(hdr_.image, before, state::computeWrite)});
  bindProgram(ctx_, cmd, program_, {Bind::storage(PRISM_BIND_REFERENCE, hdr_.view), Bind::buf(PRISM_BIND_ENV_SAMPLES, envTable_.buffer)},
              scene);
  uint32_t w = hdr_.desc.width, h = hdr_.desc.height;
  pushConstants(cmd, program_, gpu::ReferencePush{w, h, samples_, seed, envTableSize_});
  vkCmdDispatch(cmd, groupCount(w, PRISM_REFERENCE_GROUP), groupCount(h, PRISM_REFERENCE_GROUP), 1);
  pipelineBarrier(cmd, {}, {imageBarrier(hdr_.image, state::computeWrite, kHdrReadyState)});
}

}  // namespace prism
