#include "passes/prefilter_pass.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "ggx.h"
#include "io/paths.h"
#include "reference/kernel_fit.h"
#include "reference/prefilter_reference.h"
#include "vk/check.h"
#include "vk/transfer.h"

namespace prism {

const char* methodName(PrefilterMethod m) {
  return m == PrefilterMethod::Kernel ? "kernel" : m == PrefilterMethod::Quadrature ? "quadrature" : "importance";
}

PrefilterMethod parseMethod(const std::string& name) {
  if (name == "importance") return PrefilterMethod::Importance;
  if (name == "kernel") return PrefilterMethod::Kernel;
  if (name == "quadrature") return PrefilterMethod::Quadrature;
  throw Error("unknown prefilter method '" + name + "' (known: importance, kernel, quadrature)");
}

namespace {
uint32_t methodConstant(PrefilterMethod m) {
  return m == PrefilterMethod::Kernel       ? PRISM_PREFILTER_KERNEL
         : m == PrefilterMethod::Quadrature ? PRISM_PREFILTER_QUADRATURE
                                            : PRISM_PREFILTER_IMPORTANCE;
}
}  // namespace

float levelRoughness(uint32_t level, uint32_t levels) { return levels <= 1 ? 0.0f : float(level) / float(levels - 1); }

PrefilterPass::PrefilterPass(const Context& ctx, CommandRunner& runner, const PrefilterSettings& settings)
    : ctx_(ctx),
      settings_(settings),
      emptyList_(createBuffer(ctx, sizeof(gpu::BrightHeader) + sizeof(gpu::GpuBright), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                              MemoryUse::Upload)),
      mirrorProgram_(createComputeProgram(ctx, loadShader(ctx, "prefilter.comp"), sizeof(gpu::PrefilterPush),
                                          {PRISM_PREFILTER_GROUP, PRISM_PREFILTER_GROUP, 1}, {PRISM_PREFILTER_MIRROR})),
      program_(methodProgram(0, false)),
      budget_(ctx) {
  if (settings.method == PrefilterMethod::Quadrature)
    for (uint32_t block : {2u, 4u})
      blockPrograms_.push_back(createComputeProgram(ctx, loadShader(ctx, "prefilter.comp"), sizeof(gpu::PrefilterPush),
                                                    {PRISM_PREFILTER_GROUP, PRISM_PREFILTER_GROUP, 1}, {PRISM_PREFILTER_QUADRATURE, block}));
  if (settings_.levels == 0) settings_.levels = mipCount(settings_.size);
  if (!settings_.computedLevels.empty() && settings_.computedLevels.size() != settings_.levels)
    throw Error("PrefilterSettings::computedLevels must have one entry per level");
  if (settings_.levels > mipCount(settings_.size))
    throw Error("prefilter level count " + std::to_string(settings_.levels) + " is out of range 1.." +
                std::to_string(mipCount(settings_.size)) + " for size " + std::to_string(settings_.size));
  if (settings_.method == PrefilterMethod::Importance && (settings_.samples == 0 || settings_.samples > 65536))
    throw Error("prefilter sample count must be in 1..65536");
  if (settings_.firstLevelSamples > 65536) throw Error("prefilter first-level sample count must be in 0..65536");
  if (!(settings_.sampleGrowth >= 1.0f && settings_.sampleGrowth <= 16.0f))  // (NaN fails too)
    throw Error("prefilter sample growth must be a finite number in 1..16");
  for (float k : {settings_.kappa, settings_.sharpKappa, settings_.farKappa, settings_.sharpFarKappa})
    if (!(k > 0.0f && k <= 1.0f)) throw Error("prefilter quadrature kappa must be in (0, 1]");
  std::memset(emptyList_.mapped, 0, sizeof(gpu::BrightHeader) + sizeof(gpu::GpuBright));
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

  // Importance samples as tables where a lane filters a texel (the others make theirs as they go).
  emptyTable_ = createBuffer(ctx, sizeof(glm::vec4), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, MemoryUse::Upload);
  std::memset(emptyTable_.mapped, 0, sizeof(glm::vec4));
  tableSamples_.assign(settings_.levels, 0u);
  for (uint32_t level = 1; level < settings_.levels; ++level) {
    if (!tableFits(level) || perGroup(level) || !computes(level)) continue;
    const uint32_t n = uint32_t(sampleTable(level, settings_.size, mipCount(settings_.size), kLodBias).size());
    if (n == 0) continue;
    tableSamples_[level] = n;
    if (!tablePrograms_.count(n))
      tablePrograms_.emplace(n, methodProgram(n, false));
  }

  // Levels never computed still need the layout the shading pass's descriptor names.
  if (!settings_.computedLevels.empty()) {
    VkCommandBuffer cmd = runner.begin();
    for (uint32_t level = 0; level < settings_.levels; ++level)
      if (!computes(level)) pipelineBarrier(cmd, {}, {imageBarrier(cube_.image, state::undefined, kReadyState, {level, 1})});
    runner.submitAndWait();
  }
}

Program PrefilterPass::methodProgram(uint32_t tableSamples, bool spread) const {
  // prefilter.comp's constants: 0 the method, 1 the quadrature's block (1), 2 the sample table's
  // length (0: none), 3 the subgroup's runs, 4 the bright list's spread (kBrightSpread).
  return createComputeProgram(ctx_, loadShader(ctx_, "prefilter.comp"), sizeof(gpu::PrefilterPush),
                              {PRISM_PREFILTER_GROUP, PRISM_PREFILTER_GROUP, 1},
                              {methodConstant(settings_.method), 1u, tableSamples, settings_.subgroupRuns ? ctx_.subgroupSize() : 0u,
                               spread ? 1u : 0u});
}

uint32_t PrefilterPass::samplesAtLevel(uint32_t level) const {
  if (level == 0) return 1;
  if (level == 1 && settings_.firstLevelSamples > 0) return settings_.firstLevelSamples;
  double n = double(settings_.samples) * std::pow(double(settings_.sampleGrowth), double(level - 1));
  return uint32_t(std::clamp(n, 1.0, 65536.0));
}

bool PrefilterPass::perGroup(uint32_t level) const {
  // A group per texel when a lane per texel would leave the device idle: fewer texels than a
  // group has lanes (3 x 3 a face and below) and enough samples to split (the same sums, in
  // another order). With the sample tables a lane per texel is the faster down to 4 x 4 a face
  // (measured on lavapipe: docs/BENCHMARKS.md, "Importance samples from a table").
  // Without a table (tables off, or one over the device's uniform range) the old bound holds:
  // fewer texels than 8 x the group's lanes.
  constexpr uint32_t lanes = PRISM_PREFILTER_GROUP * PRISM_PREFILTER_GROUP;
  const uint32_t n = std::max(1u, settings_.size >> level);
  if (settings_.method != PrefilterMethod::Importance || level == 0 || samplesAtLevel(level) < 4 * lanes) return false;
  return 6 * n * n < (tableFits(level) ? lanes : 8 * lanes);
}

bool PrefilterPass::tableFits(uint32_t level) const {
  // (At most every sample of the level is above the horizon.)
  return settings_.sampleTables && settings_.method == PrefilterMethod::Importance && level > 0 &&
         uint64_t(samplesAtLevel(level)) * sizeof(glm::vec4) <= ctx_.limits().maxUniformBufferRange;
}

std::vector<glm::vec4> PrefilterPass::sampleTable(uint32_t level, uint32_t sourceSize, uint32_t sourceLevels, float bias) const {
  // As importanceSum (prefilter.comp) takes them: ggx.h's prefilterSample, shared.
  const uint32_t count = samplesAtLevel(level);
  const float r = levelRoughness(level, levels());
  const float a = std::max(r * r, 1e-4f);
  std::vector<glm::vec4> table;
  table.reserve(count);
  for (uint32_t i = 0; i < count; ++i) {
    const glm::vec4 s = gpu::prefilterSample(i, count, a, float(sourceSize), bias, float(sourceLevels) - 1.0f);
    if (s.z > 0.0f) table.push_back(s);
  }
  return table;
}

float PrefilterPass::kappaAtLevel(uint32_t level) const {
  const float r = levelRoughness(level, levels());
  return r * r < 0.05f ? std::max(settings_.kappa, settings_.sharpKappa) : settings_.kappa;
}

float PrefilterPass::farKappaAtLevel(uint32_t level) const {
  const float r = levelRoughness(level, levels());
  return std::max(kappaAtLevel(level), r * r < 0.05f ? settings_.sharpFarKappa : settings_.farKappa);
}

uint32_t PrefilterPass::quadratureBlock(uint32_t level) const {
  const uint32_t n = std::max(1u, settings_.size >> level);
  // Larger blocks share more of the walk but leave fewer lanes: 4 x 4 from 32 texels a side, 2 x 2
  // from 8 (measured on lavapipe at 128: docs/BENCHMARKS.md); a block of 8 x 8 spills.
  return n >= 32u ? 4u : n >= 8u ? 2u : 1u;
}

uint32_t PrefilterPass::quadratureFinestMip(uint32_t sourceSize) const {
  // prefilter.comp refines a cell of face size n (radius at most cubeTexelRadius(1, n)) only where
  // that radius exceeds kappa x ggxLobeWidth(alpha): its children, a mip finer, are the finest it
  // reads.
  uint32_t finest = mipCount(sourceSize) - 1;
  for (uint32_t level = 1; level < levels(); ++level) {
    if (!computes(level)) continue;
    const float r = levelRoughness(level, levels());
    const float limit = kappaAtLevel(level) * gpu::ggxLobeWidth(std::max(r * r, 1e-4f));
    uint32_t m = 0;  // the finest mip whose cells can be refined
    while (m + 1 < mipCount(sourceSize) && gpu::cubeTexelRadius(1.0f, sourceSize >> m) <= limit) ++m;
    finest = std::min(finest, m > 0 ? m - 1 : 0u);
  }
  return finest;
}

std::vector<float> PrefilterPass::roughnessPerLevel() const {
  std::vector<float> r;
  for (uint32_t l = 0; l < levels(); ++l) r.push_back(levelRoughness(l, levels()));
  return r;
}

uint32_t PrefilterPass::invocationsOutOfBudget(CommandRunner& runner) const { return budget_.read(runner); }

CubeMips PrefilterPass::read(CommandRunner& runner) const {
  CubeMips mips;
  mips.grid = settings_.grid;
  for (uint32_t level = 0; level < levels(); ++level) mips.levels.push_back(readbackCube(ctx_, runner, cube_, kReadyState, level));
  return mips;
}

void PrefilterPass::recordLevels(VkCommandBuffer cmd, const Image& source, VkSampler sampler, uint32_t firstLevel,
                                 uint32_t levelCount, const BrightSplit* split, const CubeMoments* moments, FaceRange faces) {
  if (levelCount == 0) return;
  if (firstLevel + levelCount > levels()) throw Error("PrefilterPass::recordLevels: levels out of range");
  if (faces.count == 0 || faces.first + faces.count > 6) throw Error("PrefilterPass::recordLevels: faces out of range");
  recordedWhole_.resize(levels(), false);
  if (!faces.whole())
    for (uint32_t level = firstLevel; level < firstLevel + levelCount; ++level)
      if (!recordedWhole_[level])
        throw Error("PrefilterPass::recordLevels: a slice of level " + std::to_string(level) + "'s faces before the whole level");
  const bool quadrature = settings_.method == PrefilterMethod::Quadrature;
  const bool filtered = firstLevel + levelCount > 1;  // a level above the mirror
  if (quadrature && filtered && (!moments || moments->size() != source.desc.width || moments->levels() != source.desc.mipLevels))
    throw Error("PrefilterPass::recordLevels: quadrature needs the source's moments");
  if (quadrature && filtered && moments->firstMip() > quadratureFinestMip(source.desc.width))
    throw Error("PrefilterPass::recordLevels: the moments' cells start coarser than the quadrature reads");
  if (quadrature && split) throw Error("PrefilterPass::recordLevels: quadrature reads the whole source, not a split");
  const uint32_t sourceSize = source.desc.width, sourceLevels = source.desc.mipLevels;
  constexpr ImageState kShaderWrite = state::computeWrite;
  // Each call leaves its levels ready to sample: last frame's reads of them finish first, their old
  // contents are discarded (kept, where a slice of the faces is written), and they are handed back
  // to the readers at the end.
  const ImageState previous = faces.whole() ? ImageState{kReadyState.stage, VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED} : kReadyState;
  // The budget's count: every dispatch adds to it, after the one before.
  const VkBufferMemoryBarrier2 budget = budget_.between();
  pipelineBarrier(cmd, {budget}, {imageBarrier(cube_.image, previous, kShaderWrite, {firstLevel, levelCount})});
  for (uint32_t level = firstLevel; level < firstLevel + levelCount; ++level) {
    if (level > firstLevel) pipelineBarrier(cmd, {budget}, {});
    // Above the mirror level, with the split: the residual (and the list, integrated exactly).
    const bool residual = split && level > 0;
    const bool cells = quadrature && level > 0;
    const uint32_t n = std::max(1u, settings_.size >> level);
    // The mirror level copies the source level of its own size texel for texel where there is one
    // (texelFetch of that level as layers: one tap, not a filtered cube lookup).
    uint32_t same = 0;
    while (same + 1 < sourceLevels && (sourceSize >> same) > n) ++same;
    const bool fetch = level == 0 && (sourceSize >> same) == n && settings_.grid == PRISM_GRID_CENTRES;
    const uint32_t block = cells ? quadratureBlock(level) : 1u;
    const uint32_t tableLength = level > 0 ? tableSamples_.at(level) : 0u;
    const bool spread = residual && split->block > 1 && settings_.method != PrefilterMethod::Quadrature;
    if (spread && !spreadPrograms_.count(tableLength))
      spreadPrograms_.emplace(tableLength, methodProgram(tableLength, true));
    const Program& program = level == 0       ? mirrorProgram_
                             : block == 2u    ? blockPrograms_.at(0)
                             : block == 4u    ? blockPrograms_.at(1)
                             : spread          ? spreadPrograms_.at(tableLength)
                             : tableLength > 0 ? tablePrograms_.at(tableLength)
                                               : program_;
    const uint32_t readLevels = residual ? split->residual->desc.mipLevels : sourceLevels;
    VkBuffer table = emptyTable_.buffer;
    if (tableLength > 0) {
      const float bias = residual ? kSplitLodBias : kLodBias;
      const auto key = std::make_tuple(level, sourceSize, readLevels, bias);
      auto it = tables_.find(key);
      if (it == tables_.end()) {  // (once per source size: kept for the pass's life, as a frame in flight may read it)
        const std::vector<glm::vec4> samples = sampleTable(level, sourceSize, readLevels, bias);
        if (samples.size() != tableLength) throw Error("PrefilterPass: a sample table's length changed with its source");
        Buffer b = createBuffer(ctx_, samples.size() * sizeof(glm::vec4), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, MemoryUse::Upload);
        std::memcpy(b.mapped, samples.data(), samples.size() * sizeof(glm::vec4));
        it = tables_.emplace(key, std::move(b)).first;
      }
      table = it->second.buffer;
    }
    bindProgram(ctx_, cmd, program,
                {Bind::sampled(PRISM_BIND_SOURCE, residual ? split->residual->view.get() : source.view.get(), sampler),
                 cells ? Bind::sampled(PRISM_BIND_SOURCE_VIEW, moments->powerLayers(), moments->sampler())
                       : Bind::sampled(PRISM_BIND_SOURCE_VIEW, source.mipViews.at(same), sampler_),
                 // (Read by quadrature only; any 2D array view where it is not.)
                 cells ? Bind::sampled(PRISM_BIND_MOMENTS, moments->cellLayers(), moments->sampler())
                       : Bind::sampled(PRISM_BIND_MOMENTS, source.mipViews.at(same), sampler_),
                 Bind::buf(PRISM_BIND_KERNEL, taps_.buffer), Bind::buf(PRISM_BIND_BRIGHT, residual ? split->list : emptyList_.buffer),
                 Bind::storage(PRISM_BIND_TARGET, cube_.mipViews[level]), Bind::buf(PRISM_BIND_SAMPLE_TABLE, table),
                 budget_.bind()});
    const uint32_t count = settings_.method == PrefilterMethod::Kernel ? levelTaps_[level].second : samplesAtLevel(level);
    const bool perGroup = this->perGroup(level);
    gpu::PrefilterPush push{};
    push.size = n;
    push.count = count;
    push.firstTap = levelTaps_[level].first;
    push.roughness = levelRoughness(level, levels());
    push.sourceSize = sourceSize;
    push.sourceLevels = readLevels;
    push.perGroup = perGroup ? 1u : 0u;
    push.inverseLobeWeight = residual || cells ? float(inverseLobeWeight_[level]) : 0.0f;
    push.kappa = kappaAtLevel(level);
    push.finestMip = cells ? moments->firstMip() : 0u;
    push.farKappa = farKappaAtLevel(level);
    push.mirrorFetch = fetch ? 1u : 0u;
    push.lodBias = residual ? kSplitLodBias : kLodBias;
    push.grid = settings_.grid;
    push.two = 2u;
    push.firstFace = faces.first;
    pushConstants(cmd, program, push);
    if (perGroup) vkCmdDispatch(cmd, n, n, faces.count);
    else {
      const uint32_t lanesPerSide = groupCount(n, block);
      vkCmdDispatch(cmd, groupCount(lanesPerSide, PRISM_PREFILTER_GROUP), groupCount(lanesPerSide, PRISM_PREFILTER_GROUP), faces.count);
    }
    if (faces.whole()) recordedWhole_[level] = true;
  }
  pipelineBarrier(cmd, {}, {imageBarrier(cube_.image, kShaderWrite, kReadyState, {firstLevel, levelCount})});
}

}  // namespace prism
