#include "passes/probe_pass.h"

#include "passes/scene_gpu.h"
#include "shared.h"
#include "vk/barriers.h"
#include "vk/check.h"
#include "vk/transfer.h"

#include <cstring>

namespace prism {

namespace {
// Level 0 where the first dispatch may read what it holds (PRISM_PROBE_CLASSIFY) as well as write.
constexpr ImageState kStorageReadWrite{VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                                       VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_IMAGE_LAYOUT_GENERAL};
Program probeProgram(const Context& ctx, const Shader& shader, const TraceFeatures& features, uint32_t phase) {
  std::vector<uint32_t> constants = features.constants();
  constants[0] = phase;  // (probe_render.glsl's kProbePhase)
  return createComputeProgram(ctx, shader, sizeof(gpu::ProbePush), {PRISM_PROBE_GROUP, PRISM_PROBE_GROUP, 1}, constants);
}
// Rows of PRISM_PROBE_GROUP texels in the six faces of an n² cube.
uint64_t rowCount(uint32_t n) {
  const uint64_t groups = (n + PRISM_PROBE_GROUP - 1) / PRISM_PROBE_GROUP;
  return 6u * groups * groups * PRISM_PROBE_GROUP;
}
}  // namespace

ProbePass::ProbePass(const Context& ctx, uint32_t faceSize, uint32_t levels, const TraceFeatures& features, Phases phases)
    : ctx_(ctx),
      // One dispatch where the rays walk the top level (measured: its trace costs most of the shading's
      // share, docs/BENCHMARKS.md); with the tiles' objects, or a loop, the rays first.
      phases_(phases != Phases::Auto ? phases : features.topLevel && !features.probeTiles ? Phases::OnePass : Phases::TraceThenShadeHits),
      tiles_(features.probeTiles),
      grids_(features.shadowGrids),
      opaqueHits_(features.opaqueShadowHits()),
      mips_(ctx) {
  const Shader shader = loadShader(ctx, sceneFitsUniformBlocks(ctx, features) ? "probe_render_uniform.comp" : "probe_render.comp");
  const bool split = phases_ == Phases::TraceThenShadeHits;
  render_ = probeProgram(ctx, shader, features, split ? PRISM_PROBE_TRACE : PRISM_PROBE_ONE_PASS);
  if (split) shadeRows_ = probeProgram(ctx, shader, features, PRISM_PROBE_SHADE_ROWS);
  // Where only some things moved: the rows whose texels may show them, from what each holds.
  if (split) classify_ = probeProgram(ctx, shader, features, PRISM_PROBE_CLASSIFY);
  // (the head, the list, a flag a row; with OnePass only bound: the shader declares it)
  rows_ = createBuffer(ctx, split ? 16 + 8 * rowCount(faceSize) : 32,
                       VK_BUFFER_USAGE_STORAGE_BUFFER_BIT | VK_BUFFER_USAGE_INDIRECT_BUFFER_BIT | VK_BUFFER_USAGE_TRANSFER_DST_BIT |
                           VK_BUFFER_USAGE_TRANSFER_SRC_BIT,
                       MemoryUse::Device);
  changes_ = createBuffer(ctx, sizeof(gpu::ProbeChanges), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, MemoryUse::Upload);
  std::memset(changes_.mapped, 0, sizeof(gpu::ProbeChanges));
  if (faceSize > ctx.limits().maxImageDimensionCube)
    throw Error("probe size " + std::to_string(faceSize) + " exceeds the device's maxImageDimensionCube (" +
                std::to_string(ctx.limits().maxImageDimensionCube) + ")");
  if (levels == 0 || levels > mipCount(faceSize))
    throw Error("probe level count " + std::to_string(levels) + " is out of range 1.." + std::to_string(mipCount(faceSize)));
  ImageDesc desc;
  desc.format = VK_FORMAT_R32G32B32A32_SFLOAT;  // see probe_render.comp
  desc.width = desc.height = faceSize;
  desc.mipLevels = levels;
  desc.cube = true;
  desc.usage = VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  cube_ = createImage(ctx, desc);
  sampler_ = createSampler(ctx, {});
}

void ProbePass::recordRender(VkCommandBuffer cmd, std::span<const Bind> scene, std::optional<std::span<const glm::vec4>> changed) {
  if (changed && changed->size() > PRISM_PROBE_CHANGES)
    throw Error("ProbePass::recordRender: " + std::to_string(changed->size()) + " changed bounds, at most " +
                std::to_string(PRISM_PROBE_CHANGES));
  const bool keep = changed && keepsTexels();
  if (keep) {
    // (No render is in flight: the frame before this one has been waited for.)
    std::memcpy(changes_.mapped, changed->data(), changed->size_bytes());
    // Level 0 keeps its texels (its storage layout from the read one); the previous frame's
    // fragment and compute reads finish before the rewrite. The other levels are rebuilt.
    pipelineBarrier(cmd, {}, {imageBarrier(cube_.image, kReadyState, kStorageReadWrite, {0, 1})});
    if (levels() > 1) {
      const ImageState discard{kReadyState.stage, VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED};
      pipelineBarrier(cmd, {}, {imageBarrier(cube_.image, discard, state::computeWrite, {1, levels() - 1})});
    }
  } else {
    // The previous frame's fragment reads must finish before the rewrite; the old contents are
    // discarded (UNDEFINED), all levels are rewritten this frame.
    ImageState previous{kReadyState.stage, VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED};
    pipelineBarrier(cmd, {}, {imageBarrier(cube_.image, previous, state::computeWrite)});
  }
  dispatch(cmd, scene, 0, 6, keep ? uint32_t(changed->size()) : PRISM_PROBE_ALL_CHANGED);
  renderedWhole_ = true;
}

void ProbePass::dispatch(VkCommandBuffer cmd, std::span<const Bind> scene, uint32_t firstFace, uint32_t faceCount, uint32_t changes) {
  const uint32_t n = faceSize();
  const gpu::ProbePush push{n, firstFace, faceCount, changes};
  const Bind target = Bind::storage(PRISM_BIND_TARGET, cube_.mipViews[0]), rows = Bind::buf(PRISM_BIND_PROBE_ROWS, rows_.buffer),
             moved = Bind::buf(PRISM_BIND_PROBE_CHANGES, changes_.buffer);
  if (phases_ == Phases::OnePass) {
    bindProgram(ctx_, cmd, render_, {target, rows, moved}, scene);
    pushConstants(cmd, render_, push);
    vkCmdDispatch(cmd, groupCount(n, PRISM_PROBE_GROUP), groupCount(n, PRISM_PROBE_GROUP), faceCount);
    return;
  }
  constexpr VkPipelineStageFlags2 compute = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
  constexpr VkAccessFlags2 readWrite = VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT;
  // The list starts empty, its second dispatch at no group (y = z = 1); the last render's rows were
  // read by its second dispatch (shader and indirect reads).
  pipelineBarrier(cmd, {bufferBarrier(rows_.buffer, compute | VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT, VK_ACCESS_2_NONE,
                                      VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT)}, {});
  const uint32_t head[4] = {0u, 1u, 1u, 0u};
  vkCmdUpdateBuffer(cmd, rows_.buffer, 0, sizeof head, head);
  vkCmdFillBuffer(cmd, rows_.buffer, 16 + 4 * rowCount(n), 4 * rowCount(n), 0u);  // no row listed yet
  pipelineBarrier(cmd, {bufferBarrier(rows_.buffer, VK_PIPELINE_STAGE_2_COPY_BIT, VK_ACCESS_2_TRANSFER_WRITE_BIT, compute, readWrite)}, {});
  // Every texel's ray, its misses written and its rows with a hit listed; or, where only some
  // things moved, the rows with a texel that may show them, from what each texel holds (its hit
  // distance), the others kept.
  const Program& first = changes == PRISM_PROBE_ALL_CHANGED ? render_ : classify_;
  bindProgram(ctx_, cmd, first, {target, rows, moved}, scene);
  pushConstants(cmd, first, push);
  vkCmdDispatch(cmd, groupCount(n, PRISM_PROBE_GROUP), groupCount(n, PRISM_PROBE_GROUP), faceCount);
  // The rows' texels are written (again) by the second dispatch (their misses too: the same values),
  // after the first's writes or reads.
  pipelineBarrier(cmd,
                  {bufferBarrier(rows_.buffer, compute, readWrite, compute | VK_PIPELINE_STAGE_2_DRAW_INDIRECT_BIT,
                                 VK_ACCESS_2_SHADER_STORAGE_READ_BIT | VK_ACCESS_2_INDIRECT_COMMAND_READ_BIT)},
                  {imageBarrier(cube_.image, kStorageReadWrite, state::computeWrite, {0, 1})});
  bindProgram(ctx_, cmd, shadeRows_, {target, rows, moved}, scene);
  pushConstants(cmd, shadeRows_, push);
  vkCmdDispatchIndirect(cmd, rows_.buffer, 0);
}

void ProbePass::recordSlice(VkCommandBuffer cmd, std::span<const Bind> scene, uint32_t firstFace, uint32_t faceCount,
                            bool complete) {
  if (firstFace + faceCount > 6 || faceCount == 0) throw Error("probe slice out of range");
  // Level 0 goes to the storage layout whole (its view is bound whole) and keeps its texels: the
  // other faces hold older slices of this cycle or the previous cycle's.
  pipelineBarrier(cmd, {}, {imageBarrier(cube_.image, kReadyState, state::computeWrite, {0, 1})});
  dispatch(cmd, scene, firstFace, faceCount);
  renderedWhole_ = false;  // (its faces now show different times)
  if (!complete) {
    pipelineBarrier(cmd, {}, {imageBarrier(cube_.image, state::computeWrite, kReadyState, {0, 1})});
    return;
  }
  // The cycle is complete: the other levels (rebuilt from level 0 by recordMips) are discarded.
  ImageState discard{kReadyState.stage, VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED};
  if (levels() > 1) pipelineBarrier(cmd, {}, {imageBarrier(cube_.image, discard, state::computeWrite, {1, levels() - 1})});
}

uint32_t ProbePass::shadedRows(CommandRunner& runner) const {
  if (phases_ == Phases::OnePass) return 0;
  const std::vector<std::byte> head = readbackBuffer(ctx_, runner, rows_.buffer, 16, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                                                     VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT);
  uint32_t rows = 0;
  std::memcpy(&rows, head.data() + 12, sizeof rows);
  return rows;
}

uint32_t ProbePass::rows() const { return uint32_t(rowCount(faceSize())); }
void ProbePass::recordMips(VkCommandBuffer cmd) { mips_.record(cmd, cube_, kReadyState); }

}  // namespace prism
