// The sky of a still camera, kept between frames (ShadingOptions::keepStillSky). What the shading
// pass's sky draws at a pixel (sky.frag) depends on the camera's view and projection, the
// environment, its intensity and, with the tone map fused, the exposure: not on the objects, the
// probe or the time. Where those are the frame before's, the sky is drawn once over the whole image
// into an image of its own; each frame after that starts from a copy of it, and the sky's draw is
// left out: on llvmpipe a copy of the image costs a fraction of a cube sample a pixel
// (docs/BENCHMARKS.md, "The sky of a still camera"). The objects then draw over it as before: the
// same image to the bit (the sky's value at a pixel is the same whatever covers its neighbours).
#pragma once
#include <cstdint>
#include <functional>
#include <span>

#include <glm/glm.hpp>

#include "shared.h"
#include "vk/barriers.h"
#include "vk/context.h"
#include "vk/pipeline.h"
#include "vk/resources.h"

namespace prism {

// What the sky is drawn from: the frame's uniforms that sky.frag reads (its inverse view-projection,
// the environment's intensity and, where the tone map is fused, the exposure) and the environment's
// view in the scene's bindings. Equal where their bits are (a -0 is not a +0, a NaN equals itself).
struct SkyInputs {
  glm::mat4 invViewProj{0.0f};
  float intensity = 0.0f, exposure = 0.0f;
  VkImageView environment = VK_NULL_HANDLE;
  bool operator==(const SkyInputs& o) const;
};
// `display`: the shading pass writes the display image (the exposure is read), else HDR radiance.
SkyInputs skyInputs(const gpu::FrameUniforms& frame, std::span<const Bind> sceneBinds, bool display);

class SkyCache {
 public:
  // `format`, `width` x `height`: the shading pass's target (the cache's image is made at the first Fill).
  SkyCache(const Context& ctx, VkFormat format, uint32_t width, uint32_t height);

  // What a frame does of the sky: Draw it where no opaque object is (the cache left alone), Fill the
  // cache and start from it, or start from a Copy of the cache.
  enum class Step { Draw, Fill, Copy };
  // This frame's step for its sky `inputs` (remembered for the next frame's): Copy where the cache
  // holds these inputs' sky, Fill where they are the last frame's (a still camera) and it does not,
  // else Draw. `keep` false: Draw, and the cache is forgotten.
  Step plan(const SkyInputs& inputs, bool keep);

  // Fill: begins a render pass over the cache's image (with `depth`, cleared to the far plane, from
  // `depthBefore`; left in state::depthAttachment), records `drawSky` in it (the sky's full-screen
  // draw) and leaves the image for copyTo.
  void fill(VkCommandBuffer cmd, const Image& depth, ImageState depthBefore, const std::function<void(VkCommandBuffer)>& drawSky);
  // Copy (and after fill): the cached sky into `target` (from `targetBefore`, whose contents are
  // dropped), left in state::colorAttachment for a render pass that loads it.
  void copyTo(VkCommandBuffer cmd, const Image& target, ImageState targetBefore);

  uint64_t fills() const { return fills_; }    // frames so far that filled the cache
  uint64_t copies() const { return copies_; }  // frames so far that started from it

 private:
  const Context& ctx_;
  ImageDesc desc_;
  Image image_;  // made at the first fill
  SkyInputs last_{}, cached_{};
  bool lastValid_ = false, cachedValid_ = false;
  uint64_t fills_ = 0;
  uint64_t copies_ = 0;
};

}  // namespace prism
