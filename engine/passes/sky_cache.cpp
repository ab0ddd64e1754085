#include "passes/sky_cache.h"

#include <bit>
#include <cstring>

#include "vk/barriers.h"
#include "vk/commands.h"

namespace prism {

bool SkyInputs::operator==(const SkyInputs& o) const {
  return std::memcmp(&invViewProj, &o.invViewProj, sizeof invViewProj) == 0 &&
         std::bit_cast<uint32_t>(intensity) == std::bit_cast<uint32_t>(o.intensity) &&
         std::bit_cast<uint32_t>(exposure) == std::bit_cast<uint32_t>(o.exposure) && environment == o.environment;
}

SkyInputs skyInputs(const gpu::FrameUniforms& frame, std::span<const Bind> sceneBinds, bool display) {
  SkyInputs in;
  in.invViewProj = frame.invViewProj;
  in.intensity = frame.env.x;
  in.exposure = display ? frame.display.x : 0.0f;  // (HDR radiance does not depend on it)
  for (const Bind& b : sceneBinds)
    if (b.binding == PRISM_BIND_ENV) in.environment = b.view;
  return in;
}

SkyCache::SkyCache(const Context& ctx, VkFormat format, uint32_t width, uint32_t height) : ctx_(ctx) {
  desc_.format = format;
  desc_.width = width;
  desc_.height = height;
  desc_.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
}

SkyCache::Step SkyCache::plan(const SkyInputs& inputs, bool keep) {
  const bool still = lastValid_ && inputs == last_;
  last_ = inputs;
  lastValid_ = true;
  if (!keep) {
    cachedValid_ = false;
    return Step::Draw;
  }
  if (cachedValid_ && inputs == cached_) return Step::Copy;
  if (!still) return Step::Draw;  // (a moving camera: the sky only where no object is, as without the cache)
  cached_ = inputs;
  cachedValid_ = true;
  return Step::Fill;
}

void SkyCache::fill(VkCommandBuffer cmd, const Image& depth, ImageState depthBefore, const std::function<void(VkCommandBuffer)>& drawSky) {
  if (!image_.image) image_ = createImage(ctx_, desc_);
  ++fills_;
  // Last read by a copy (or never used): its contents are dropped.
  const ImageState cacheBefore{state::transferSrc.stage, VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED};
  pipelineBarrier(cmd, {},
                  {imageBarrier(image_.image, cacheBefore, state::colorAttachment),
                   imageBarrier(depth.image, depthBefore, state::depthAttachment, {}, VK_IMAGE_ASPECT_DEPTH_BIT)});
  // (Reversed-Z: the depth cleared to 0, the far plane, where the sky's depth test passes; it
  // covers every pixel.)
  beginColorDepthRendering(cmd, image_.view, VK_ATTACHMENT_LOAD_OP_DONT_CARE, depth.view, 0.0f, desc_.width, desc_.height);
  drawSky(cmd);
  vkCmdEndRendering(cmd);
  pipelineBarrier(cmd, {}, {imageBarrier(image_.image, state::colorAttachment, state::transferSrc)});
}

void SkyCache::copyTo(VkCommandBuffer cmd, const Image& target, ImageState targetBefore) {
  ++copies_;
  // (The cache is in state::transferSrc since its fill's barrier, this frame's or an earlier one's.)
  pipelineBarrier(cmd, {}, {imageBarrier(target.image, targetBefore, state::transferDst)});
  VkImageCopy region{};
  region.srcSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.dstSubresource = {VK_IMAGE_ASPECT_COLOR_BIT, 0, 0, 1};
  region.extent = {desc_.width, desc_.height, 1};
  vkCmdCopyImage(cmd, image_.image, VK_IMAGE_LAYOUT_TRANSFER_SRC_OPTIMAL, target.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, 1, &region);
  pipelineBarrier(cmd, {}, {imageBarrier(target.image, state::transferDst, state::colorAttachment)});
}

}  // namespace prism
