#include "frame/clock_check.h"

#include <chrono>
#include <cstdio>
#include <map>
#include <mutex>
#include <string>

#include "shared.h"
#include "vk/barriers.h"
#include "vk/commands.h"
#include "vk/pipeline.h"
#include "vk/resources.h"

namespace prism {
namespace {

// One render pass (a clear of a small colour target) recorded before the measured dispatch.
void recordRenderPass(VkCommandBuffer cmd, const Image& target) {
  pipelineBarrier(cmd, {}, {imageBarrier(target.image, state::undefined, state::colorAttachment)});
  VkRenderingAttachmentInfo color{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  color.imageView = target.view;
  color.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  color.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
  ri.renderArea = {{0, 0}, {target.desc.width, target.desc.height}};
  ri.layerCount = 1;
  ri.colorAttachmentCount = 1;
  ri.pColorAttachments = &color;
  vkCmdBeginRendering(cmd, &ri);
  vkCmdEndRendering(cmd);
}

ClockCheck run(const Context& ctx) {
  CommandRunner runner(ctx);
  TimestampQueries queries(ctx, 2);
  Program program = createComputeProgram(ctx, loadShader(ctx, "clock_probe.comp"), sizeof(gpu::ClockPush), {PRISM_TEST_GROUP, 1, 1});
  const uint32_t lanes = 1u << 13, iterations = 1u << 12;
  Buffer out = createBuffer(ctx, lanes * sizeof(float), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::Device);
  ImageDesc d;
  d.width = d.height = 16;
  d.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT;
  Image target = createImage(ctx, d);
  ClockCheck best;
  for (int attempt = 0; attempt < 2; ++attempt) {  // the first pays the pipeline's first use
    queries.reset();
    VkCommandBuffer cmd = runner.begin();
    recordRenderPass(cmd, target);
    queries.write(cmd, VK_PIPELINE_STAGE_2_TOP_OF_PIPE_BIT, 0);
    bindProgram(ctx, cmd, program, {Bind::buf(PRISM_BIND_TARGET, out.buffer)});
    pushConstants(cmd, program, gpu::ClockPush{iterations, lanes});
    vkCmdDispatch(cmd, groupCount(lanes, PRISM_TEST_GROUP), 1, 1);
    queries.write(cmd, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, 1);
    auto t0 = std::chrono::steady_clock::now();
    runner.submitAndWait();
    double host = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    uint64_t ticks[2];
    queries.read(ticks);
    best.hostMs = host;
    best.timestampMs = queries.ticksToMs(ticks[1] - ticks[0]);
  }
  best.timestampsTrusted = best.timestampMs >= 0.5 * best.hostMs;
  return best;
}

}  // namespace

const ClockCheck& checkClocks(const Context& ctx) {
  // Keyed by what the device is (its name, IDs, driver version and pipeline-cache UUID), not by
  // the Context's address: a new context at a freed one's address may be another device.
  const VkPhysicalDeviceProperties& p = ctx.properties();
  std::string key(p.deviceName);
  key += '/' + std::to_string(p.vendorID) + '/' + std::to_string(p.deviceID) + '/' + std::to_string(p.driverVersion) + '/';
  key.append(reinterpret_cast<const char*>(p.pipelineCacheUUID), VK_UUID_SIZE);
  static std::mutex mutex;
  static std::map<std::string, ClockCheck> cache;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(key);
  if (it == cache.end()) it = cache.emplace(key, run(ctx)).first;
  return it->second;
}

std::string describe(const ClockCheck& c) {
  char line[200];
  std::snprintf(line, sizeof line, "a compute dispatch after a render pass: timestamps %.3f ms, host clock %.3f ms (%s)",
                c.timestampMs, c.hostMs, c.timestampsTrusted ? "timestamps trusted" : "timestamps do not measure it");
  return line;
}

}  // namespace prism
