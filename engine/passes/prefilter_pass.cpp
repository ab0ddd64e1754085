#include "passes/prefilter_pass.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "io/paths.h"
#include "reference/kernel_fit.h"
#include "reference/prefilter_reference.h"
#include "vk/check.h"
#include "vk/transfer.h"

namespace prism {

const char* methodName(PrefilterMethod m) { return m == PrefilterMethod::Kernel ? "kernel" : "importance"; }

PrefilterMethod parseMethod(const std::string& name) {
  if (name == "importance") return PrefilterMethod::Importance;
  if (name == "kernel") return PrefilterMethod::Kernel;
  throw Error("unknown prefilter method '" + name + "' (known: importance, kernel)");
}

uint32_t autoBrightTexels(uint32_t sourceSize) {
  const uint64_t n = uint64_t(sourceSize) * sourceSize / 128;
  return uint32_t(std::clamp<uint64_t>(n, 128, PRISM_BRIGHT_CAPACITY));
}

uint32_t brightTexelsFor(uint32_t texels, uint32_t sourceSize) {
  return texels == PrefilterSettings::kBrightAuto ? autoBrightTexels(sourceSize) : texels;
}

float levelRoughness(uint32_t level, uint32_t levels) { return levels <= 1 ? 0.0f : float(level) / float(levels - 1); }

namespace {

constexpr ImageState kShaderWrite = state::computeWrite;

Program makeLutProgram(const Context& ctx) {
  return createComputeProgram(ctx, loadShader(ctx, "brdf_lut.comp"), sizeof(gpu::LutPush),
                              {PRISM_LUT_GROUP, PRISM_LUT_GROUP, 1});
}

}  // namespace

PrefilterPass::PrefilterPass(const Context& ctx, CommandRunner& runner, const PrefilterSettings& settings)
    : ctx_(ctx),
      settings_(settings),
      sh_(createBuffer(ctx, sizeof(gpu::GpuSH), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::Readback)),
      prefilter_(createComputeProgram(ctx, loadShader(ctx, "prefilter.comp"), sizeof(gpu::PrefilterPush),
                                      {PRISM_PREFILTER_GROUP, PRISM_PREFILTER_GROUP, 1})),
      project_(createComputeProgram(ctx, loadShader(ctx, "sh_project.comp"), sizeof(gpu::ShPush), {PRISM_SH_GROUP, 1, 1})),
      split_(createComputeProgram(ctx, loadShader(ctx, "bright_split.comp"), sizeof(gpu::BrightPush), {PRISM_BRIGHT_GROUP, 1, 1})),
      bright_(createBuffer(ctx, sizeof(gpu::BrightHeader) + PRISM_BRIGHT_CAPACITY * sizeof(gpu::GpuBright),
                           VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_SRC_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT,
                           MemoryUse::Device)),
      residualMips_(ctx) {
  if (settings_.brightTexels > PRISM_BRIGHT_CAPACITY && settings_.brightTexels != PrefilterSettings::kBrightAuto)
    throw Error("PrefilterSettings::brightTexels " + std::to_string(settings_.brightTexels) + " is above " +
                std::to_string(PRISM_BRIGHT_CAPACITY));
  if (settings_.levels == 0) settings_.levels = mipCount(settings_.size);
  if (!settings_.computedLevels.empty() && settings_.computedLevels.size() != settings_.levels)
    throw Error("PrefilterSettings::computedLevels must have one entry per level");
  if (settings_.levels > mipCount(settings_.size))
    throw Error("prefilter level count " + std::to_string(settings_.levels) + " is out of range 1.." +
                std::to_string(mipCount(settings_.size)) + " for size " + std::to_string(settings_.size));
  if (settings_.method == PrefilterMethod::Importance && (settings_.samples == 0 || settings_.samples > 65536))
    throw Error("prefilter sample count must be in 1..65536");
  ImageDesc d;
  d.format = VK_FORMAT_R16G16B16A16_SFLOAT;
  d.width = d.height = settings_.size;
  d.mipLevels = settings_.levels;
  d.cube = true;
  d.usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  cube_ = createImage(ctx, d);
  sampler_ = createSampler(ctx, {});
  for (uint32_t level = 0; level < settings_.levels; ++level) {
    const float r = levelRoughness(level, settings_.levels);
    inverseLobeWeight_.push_back(r > 0.0f ? 1.0 / reference::ggxLobeWeightIntegral(r) : 0.0);
  }

  // Fixed-kernel taps: filled by the kernel table when that method is chosen; one dummy tap
  // otherwise (storage buffers are never empty).
  std::vector<gpu::GpuTap> taps(1, gpu::GpuTap{glm::vec4(0, 0, 1, 0), glm::vec4(1, 0, 0, 0)});
  levelTaps_.assign(settings_.levels, {0u, 1u});
  if (settings_.method == PrefilterMethod::Kernel) {
    std::filesystem::path file = settings_.kernelTable.empty() ? defaultKernelTablePath() : settings_.kernelTable;
    reference::KernelTable table = reference::readKernelTable(file);
    auto it = table.levels.find(settings_.levels);
    if (it == table.levels.end() || it->second.size() + 1 != settings_.levels)
      throw Error(file.string() + ": no kernels for a chain of " + std::to_string(settings_.levels) +
                  " levels (rerun prism fit-kernel with that level count)");
    for (uint32_t level = 1; level < settings_.levels; ++level) {
      const reference::KernelLevel& k = it->second[level - 1];
      if (std::abs(k.roughness - levelRoughness(level, settings_.levels)) > 1e-5f)
        throw Error(file.string() + ": kernel roughness does not match level " + std::to_string(level));
      levelTaps_[level] = {uint32_t(taps.size()), uint32_t(k.taps.size())};
      for (const auto& t : k.taps) taps.push_back({glm::vec4(t.dir, t.lodOffset), glm::vec4(t.weight, 0, 0, 0)});
    }
  }
  taps_ = createBuffer(ctx, taps.size() * sizeof(gpu::GpuTap), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::Upload);
  std::memcpy(taps_.mapped, taps.data(), taps.size() * sizeof(gpu::GpuTap));

  // The split's stand-in for the mirror level (see recordSplit), in GENERAL from the start.
  ImageDesc sd;
  sd.format = VK_FORMAT_R16G16B16A16_SFLOAT;
  sd.width = sd.height = 1;
  sd.cube = true;
  sd.usage = VK_IMAGE_USAGE_STORAGE_BIT;
  mirrorStandIn_ = createImage(ctx, sd);

  // The BRDF table, once.
  ImageDesc ld;
  ld.format = VK_FORMAT_R32G32_SFLOAT;
  ld.width = ld.height = kLutSize;
  ld.usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  lut_ = createImage(ctx, ld);
  lutSampler_ = createSampler(ctx, {VK_FILTER_LINEAR, VK_SAMPLER_MIPMAP_MODE_NEAREST});
  Program lutProgram = makeLutProgram(ctx);
  VkCommandBuffer cmd = runner.begin();
  pipelineBarrier(cmd, {}, {imageBarrier(lut_.image, state::undefined, kShaderWrite)});
  bindProgram(ctx, cmd, lutProgram, {Bind::storage(PRISM_BIND_TARGET, lut_.view)});
  pushConstants(cmd, lutProgram, gpu::LutPush{glm::uvec4(kLutSize, 1024u, 0u, 0u)});
  vkCmdDispatch(cmd, groupCount(kLutSize, PRISM_LUT_GROUP), groupCount(kLutSize, PRISM_LUT_GROUP), 1);
  vkCmdFillBuffer(cmd, bright_.buffer, 0, sizeof(gpu::BrightHeader), 0u);  // an empty list until a split runs
  pipelineBarrier(cmd,
                  {bufferBarrier(bright_.buffer, VK_PIPELINE_STAGE_2_CLEAR_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT,
                                 VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                                 VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT)},
                  {imageBarrier(lut_.image, kShaderWrite, kReadyState), imageBarrier(mirrorStandIn_.image, state::undefined, kShaderWrite)});
  // Levels never computed still need the layout the shading pass's descriptor names.
  for (uint32_t level = 0; level < settings_.levels; ++level)
    if (!settings_.computedLevels.empty() && !settings_.computedLevels.at(level))
      pipelineBarrier(cmd, {}, {imageBarrier(cube_.image, state::undefined, kReadyState, {level, 1})});
  runner.submitAndWait();
  std::memset(sh_.mapped, 0, sizeof(gpu::GpuSH));  // zero irradiance until (unless) it is computed
}

uint32_t PrefilterPass::samplesAtLevel(uint32_t level) const {
  if (level == 0) return 1;
  double n = double(settings_.samples) * std::pow(double(settings_.sampleGrowth), double(level - 1));
  return uint32_t(std::clamp(n, 1.0, 65536.0));
}

std::vector<float> PrefilterPass::roughnessPerLevel() const {
  std::vector<float> r;
  for (uint32_t l = 0; l < levels(); ++l) r.push_back(levelRoughness(l, levels()));
  return r;
}

void PrefilterPass::recordSplit(VkCommandBuffer cmd, const Image& source) {
  if (!usesSplit()) return;
  const uint32_t sourceSize = source.desc.width;
  if (!residual_.image) {
    ImageDesc d;
    d.format = VK_FORMAT_R32G32B32A32_SFLOAT;
    d.width = d.height = sourceSize;
    d.mipLevels = mipCount(sourceSize);
    d.cube = true;
    d.usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;  // (tests read it back)
    residual_ = createImage(ctx_, d);
  } else if (residual_.desc.width != sourceSize) {
    throw Error("PrefilterPass::recordSplit: the source's face size changed from " + std::to_string(residual_.desc.width) +
                " to " + std::to_string(sourceSize) + " (one pass filters one source size)");
  }
  const uint32_t groups = splitGroups(sourceSize);
  if (!splitCounts_.buffer)
    splitCounts_ = createBuffer(ctx_, (groups * PRISM_BRIGHT_LEVELS + groups) * sizeof(uint32_t), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                MemoryUse::Device);
  // Last time's reads of the residual, of the list and counts (compute) and of the mirror level
  // (shading, compute) finish before they are rewritten.
  const ImageState discard{kReadyState.stage, VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED};
  const bool mirror = splitWritesMirror(sourceSize);
  constexpr VkPipelineStageFlags2 cs = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
  constexpr VkAccessFlags2 read = VK_ACCESS_2_SHADER_STORAGE_READ_BIT, write = VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;
  const VkBufferMemoryBarrier2 list = bufferBarrier(bright_.buffer, cs, VK_ACCESS_2_NONE, cs, write),
                                counts = bufferBarrier(splitCounts_.buffer, cs, VK_ACCESS_2_NONE, cs, write);
  if (mirror)
    pipelineBarrier(cmd, {list, counts}, {imageBarrier(residual_.image, discard, kShaderWrite), imageBarrier(cube_.image, discard, kShaderWrite, {0, 1})});
  else
    pipelineBarrier(cmd, {list, counts}, {imageBarrier(residual_.image, discard, kShaderWrite)});
  // Without the mirror write the binding still needs an rgba16f storage image in GENERAL: a 1 x 1
  // stand-in that is never written.
  bindProgram(ctx_, cmd, split_,
              {Bind::sampled(PRISM_BIND_SOURCE, source.mipViews.at(0), sampler_), Bind::sampled(PRISM_BIND_SOURCE_VIEW, source.view, sampler_),
               Bind::storage(PRISM_BIND_TARGET, residual_.mipViews[0]), Bind::buf(PRISM_BIND_BRIGHT, bright_.buffer),
               Bind::storage(PRISM_BIND_MIRROR, mirror ? cube_.mipViews[0].get() : mirrorStandIn_.mipViews[0].get()),
               Bind::buf(PRISM_BIND_BRIGHT_COUNTS, splitCounts_.buffer)});
  const glm::uvec4 size(sourceSize, brightTexelsFor(settings_.brightTexels, sourceSize), source.desc.mipLevels, mirror ? 1u : 0u);
  // Count per group, select (one group), write per group; each phase reads what the one before wrote.
  pushConstants(cmd, split_, gpu::BrightPush{size, glm::uvec4(PRISM_BRIGHT_COUNT, groups, 0u, 0u)});
  vkCmdDispatch(cmd, groups, 1, 1);
  pipelineBarrier(cmd, {bufferBarrier(splitCounts_.buffer, cs, write, cs, read | write)}, {});
  pushConstants(cmd, split_, gpu::BrightPush{size, glm::uvec4(PRISM_BRIGHT_SELECT, groups, 0u, 0u)});
  vkCmdDispatch(cmd, 1, 1, 1);
  pipelineBarrier(cmd, {bufferBarrier(splitCounts_.buffer, cs, write, cs, read), bufferBarrier(bright_.buffer, cs, write, cs, read | write)}, {});
  pushConstants(cmd, split_, gpu::BrightPush{size, glm::uvec4(PRISM_BRIGHT_WRITE, groups, 0u, 0u)});
  vkCmdDispatch(cmd, groups, 1, 1);
  const VkBufferMemoryBarrier2 listReady = bufferBarrier(bright_.buffer, cs, write, cs, read);
  if (mirror) pipelineBarrier(cmd, {listReady}, {imageBarrier(cube_.image, kShaderWrite, kReadyState, {0, 1})});
  else pipelineBarrier(cmd, {listReady}, {});
  residualMips_.record(cmd, residual_, kSourceReadyState);
  splitRecorded_ = true;
}

uint32_t PrefilterPass::splitGroups(uint32_t sourceSize) {
  return groupCount(6 * sourceSize * sourceSize, PRISM_BRIGHT_GROUP * PRISM_BRIGHT_TEXELS_PER_LANE);
}

bool PrefilterPass::usesSplit() const {
  if (settings_.brightTexels == 0) return false;
  for (uint32_t level = 1; level < settings_.levels; ++level)
    if (settings_.computedLevels.empty() || settings_.computedLevels[level]) return true;
  return false;
}

bool PrefilterPass::splitWritesMirror(uint32_t sourceSize) const {
  return usesSplit() && sourceSize == settings_.size &&
         (settings_.computedLevels.empty() || settings_.computedLevels[0]);
}

gpu::BrightHeader PrefilterPass::readBrightHeader(CommandRunner& runner) const {
  const std::vector<std::byte> bytes = readbackBuffer(ctx_, runner, bright_.buffer, sizeof(gpu::BrightHeader),
                                                      VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
  gpu::BrightHeader h;
  std::memcpy(&h, bytes.data(), sizeof h);
  return h;
}

std::vector<gpu::GpuBright> PrefilterPass::readBrightEntries(CommandRunner& runner) const {
  const uint32_t n = std::min(readBrightHeader(runner).info.x, uint32_t(PRISM_BRIGHT_CAPACITY));
  std::vector<gpu::GpuBright> entries(n);
  if (n == 0) return entries;
  const std::vector<std::byte> bytes =
      readbackBuffer(ctx_, runner, bright_.buffer, sizeof(gpu::BrightHeader) + n * sizeof(gpu::GpuBright),
                     VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
  std::memcpy(entries.data(), bytes.data() + sizeof(gpu::BrightHeader), n * sizeof(gpu::GpuBright));
  return entries;
}

void PrefilterPass::recordLevels(VkCommandBuffer cmd, const Image& source, VkSampler sampler, uint32_t firstLevel,
                                 uint32_t levelCount) {
  const uint32_t sourceSize = source.desc.width, sourceLevels = source.desc.mipLevels;
  const bool split = usesSplit() && firstLevel + levelCount > 1;
  if (split && !splitRecorded_)
    throw Error("PrefilterPass: recordSplit must run on the source before recordLevels (the bright split is on)");
  if (firstLevel == 0 && splitRecorded_ && splitWritesMirror(sourceSize)) {  // the last split wrote level 0
    ++firstLevel;
    --levelCount;
    if (levelCount == 0) return;
  }
  // Each call leaves its levels ready to sample: last frame's reads of them finish first, their old
  // contents are discarded, and they are handed back to the readers at the end.
  ImageState previous{kReadyState.stage, VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED};
  pipelineBarrier(cmd, {}, {imageBarrier(cube_.image, previous, kShaderWrite, {firstLevel, levelCount})});
  for (uint32_t level = firstLevel; level < firstLevel + levelCount; ++level) {
    // Above the mirror level, with the split: the residual (and the list, integrated exactly).
    const bool residual = split && level > 0;
    uint32_t n = std::max(1u, settings_.size >> level);
    // The mirror level copies the source level of its own size texel for texel where there is one
    // (texelFetch of that level as layers: one tap, not a filtered cube lookup).
    uint32_t same = 0;
    while (same + 1 < sourceLevels && (sourceSize >> same) > n) ++same;
    const bool fetch = level == 0 && (sourceSize >> same) == n;
    bindProgram(ctx_, cmd, prefilter_,
                {Bind::sampled(PRISM_BIND_SOURCE, residual ? residual_.view.get() : source.view.get(), sampler),
                 Bind::sampled(PRISM_BIND_SOURCE_VIEW, source.mipViews.at(same), sampler_),
                 Bind::buf(PRISM_BIND_KERNEL, taps_.buffer), Bind::buf(PRISM_BIND_BRIGHT, bright_.buffer),
                 Bind::storage(PRISM_BIND_TARGET, cube_.mipViews[level])});
    const uint32_t readLevels = residual ? residual_.desc.mipLevels : sourceLevels;
    uint32_t method = level == 0 ? PRISM_PREFILTER_MIRROR
                      : settings_.method == PrefilterMethod::Kernel ? PRISM_PREFILTER_KERNEL
                                                                    : PRISM_PREFILTER_IMPORTANCE;
    uint32_t count = settings_.method == PrefilterMethod::Kernel ? levelTaps_[level].second : samplesAtLevel(level);
    // A group per texel when a lane per texel would leave the device idle: fewer texels than
    // lanes x 8 and enough samples to split (the same sums, in another order). Measured on lavapipe:
    // at 16 x 16 x 6 texels one lane per texel is faster (6.5 vs 8.6 ms), at 8 x 8 x 6 and below the group.
    constexpr uint32_t lanes = PRISM_PREFILTER_GROUP * PRISM_PREFILTER_GROUP;
    bool perGroup = method == PRISM_PREFILTER_IMPORTANCE && 6 * n * n < 8 * lanes && count >= 4 * lanes;
    gpu::PrefilterPush push{glm::uvec4(n, method, count, levelTaps_[level].first),
                            glm::vec4(levelRoughness(level, levels()), float(sourceSize), float(readLevels),
                                      perGroup ? 1.0f : 0.0f),
                            glm::vec4(residual ? float(inverseLobeWeight_[level]) : 0.0f, fetch ? 1.0f : 0.0f,
                                      residual ? kSplitLodBias : kLodBias, 0.0f)};
    pushConstants(cmd, prefilter_, push);
    if (perGroup) vkCmdDispatch(cmd, n, n, 6);
    else vkCmdDispatch(cmd, groupCount(n, PRISM_PREFILTER_GROUP), groupCount(n, PRISM_PREFILTER_GROUP), 6);
  }
  pipelineBarrier(cmd, {}, {imageBarrier(cube_.image, kShaderWrite, kReadyState, {firstLevel, levelCount})});
}

void PrefilterPass::recordIrradiance(VkCommandBuffer cmd, const Image& image, VkSampler sampler) {
  const VkImageView source = image.view;
  const uint32_t sourceSize = image.desc.width, sourceLevels = image.desc.mipLevels;
  // Band-2 SH needs little resolution: project the first mip of at most 32 x 32 texels per face.
  uint32_t mip = 0;
  while ((sourceSize >> mip) > 32 && mip + 1 < sourceLevels) ++mip;
  pipelineBarrier(cmd,
                  {bufferBarrier(sh_.buffer, VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_HOST_BIT,
                                 VK_ACCESS_2_NONE, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                                 VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT)},
                  {});
  bindProgram(ctx_, cmd, project_, {Bind::sampled(PRISM_BIND_SOURCE, source, sampler), Bind::buf(PRISM_BIND_SH, sh_.buffer)});
  pushConstants(cmd, project_, gpu::ShPush{glm::uvec4(std::max(1u, sourceSize >> mip), mip, 0u, 0u)});
  vkCmdDispatch(cmd, 1, 1, 1);
  pipelineBarrier(cmd,
                  {bufferBarrier(sh_.buffer, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                                 VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT | VK_PIPELINE_STAGE_2_HOST_BIT,
                                 VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_HOST_READ_BIT)},
                  {});
}

gpu::GpuSH PrefilterPass::readIrradianceSH() const {
  gpu::GpuSH sh;
  std::memcpy(&sh, sh_.mapped, sizeof sh);
  return sh;
}

}  // namespace prism
