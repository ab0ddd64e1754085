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
                             uint32_t height, uint32_t samples, const TraceFeatures& features, uint32_t slices)
    : ctx_(ctx),
      program_(createComputeProgram(ctx, loadShader(ctx, "reference.comp"), sizeof(gpu::ReferencePush),
                                    {PRISM_REFERENCE_GROUP, PRISM_REFERENCE_GROUP, 1}, features.constants())),
      grids_(features.shadowGrids),
      samples_(std::max(1u, samples)),
      slices_(0),
      budget_(ctx) {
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
  useSlices(slices);
}

void ReferencePass::moreSlices() {
  if (slices_ >= samples_)
    throw Error("reference: a pixel's paths with one gather ray of each strategy run out of the device's loop budget (" +
                ctx_.deviceName() + " ends a shader invocation's loops after 65 535 iterations in all); the scene is too deep for the reference here");
  useSlices(2 * slices_);
}

void ReferencePass::useSlices(uint32_t slices) {
  // As record() divides the rays: equal shares of perSlice, the last one shorter.
  const uint32_t wish = std::clamp(slices, 1u, samples_), perSlice = (samples_ + wish - 1) / wish;
  slices_ = (samples_ + perSlice - 1) / perSlice;
  const VkDeviceSize pixels = VkDeviceSize(hdr_.desc.width) * hdr_.desc.height;
  const VkDeviceSize bytes = (slices_ > 1 ? pixels * PRISM_REFERENCE_GATHERS : 1) * sizeof(gpu::GpuGatherSums);
  if (bytes > ctx_.limits().maxStorageBufferRange)
    throw Error("reference: " + std::to_string(hdr_.desc.width) + "x" + std::to_string(hdr_.desc.height) +
                " needs its gathers in slices, whose sums (" + std::to_string(bytes >> 20) + " MiB) exceed the device's largest storage buffer (" +
                std::to_string(ctx_.limits().maxStorageBufferRange >> 20) + " MiB): render it smaller");
  if (!sums_.buffer || sums_.size < bytes)
    sums_ = createBuffer(ctx_, bytes, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::Device);
}

bool ReferencePass::budgetSpent(CommandRunner& runner) const { return budget_.read(runner) > 0; }

std::vector<uint8_t> ReferencePass::objectMask(const ImageData& referenceHdr, uint32_t object) {
  std::vector<uint8_t> mask(size_t(referenceHdr.width) * referenceHdr.height);
  for (size_t k = 0; k < mask.size(); ++k)
    mask[k] = referenceHdr.pixels[k * referenceHdr.channels + referenceHdr.channels - 1] == float(object + 1);
  return mask;
}

void ReferencePass::record(VkCommandBuffer cmd, std::span<const Bind> scene, uint32_t seed) {
  constexpr VkPipelineStageFlags2 cs = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
  constexpr VkAccessFlags2 read = VK_ACCESS_2_SHADER_STORAGE_READ_BIT, write = VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;
  ImageState before{kHdrReadyState.stage, VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED};
  budget_.recordReset(cmd);  // this frame's count (renderFrame renders it again where it is not 0)
  // Last frame's slices done with the sums before this frame's first writes them.
  pipelineBarrier(cmd, {bufferBarrier(sums_.buffer, cs, read | write, cs, read | write)}, {imageBarrier(hdr_.image, before, state::computeWrite)});
  bindProgram(ctx_, cmd, program_,
              {Bind::storage(PRISM_BIND_REFERENCE, hdr_.view), Bind::buf(PRISM_BIND_ENV_SAMPLES, envTable_.buffer),
               Bind::buf(PRISM_BIND_REFERENCE_SUMS, sums_.buffer), budget_.bind()},
              scene);
  const uint32_t w = hdr_.desc.width, h = hdr_.desc.height;
  const uint32_t perSlice = (samples_ + slices_ - 1) / slices_;
  for (uint32_t first = 0; first < samples_; first += perSlice) {
    if (first > 0)  // the slice before wrote the sums this one adds to
      pipelineBarrier(cmd, {bufferBarrier(sums_.buffer, cs, read | write, cs, read | write), budget_.between()}, {});
    pushConstants(cmd, program_, gpu::ReferencePush{w, h, samples_, seed, envTableSize_, first, perSlice, 2u});
    vkCmdDispatch(cmd, groupCount(w, PRISM_REFERENCE_GROUP), groupCount(h, PRISM_REFERENCE_GROUP), 1);
  }
  pipelineBarrier(cmd, {}, {imageBarrier(hdr_.image, state::computeWrite, kHdrReadyState)});
}

}  // namespace prism
