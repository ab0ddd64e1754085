// The lights' shadow maps, for the shading pass's PRISM_SHADOWS_MAP (the measured alternative to
// shadow rays, docs/BENCHMARKS.md): every light's views (shadowViews) as the layers of one D32 2D
// array, rendered from the scene's triangles each frame before the shading pass.
#pragma once
#include <array>
#include <span>
#include <vector>

#include "passes/shade_pass.h"
#include "scene/scene.h"
#include "shared.h"
#include "vk/barriers.h"
#include "vk/pipeline.h"
#include "vk/resources.h"

namespace prism {

class SceneGpu;

// Whether an object casts a shadow into the maps: opaque ones only (a map holds one depth per
// texel, so what glass transmits and what BLEND leaves uncovered cannot pass; they cast nothing,
// the shadow rays' tint and partial coverage are lost). MASK casts as if opaque.
bool castsShadowMap(const Scene& scene, const Object& object);
// Whether shadow maps give the scene's shadows as shadow rays do (up to their resolution): every
// object opaque, none transmitting, blended or masked.
bool shadowMapsSuffice(const Scene& scene);
// `options`' shadow technique with Auto resolved for `scene` (maps where they suffice, else rays;
// rays, which then trace nothing, for a scene without lights).
ShadingOptions::ShadowTechnique resolveShadowTechnique(const Scene& scene, const ShadingOptions& options);
// The shadow maps' size for an image of width x height: the smallest power of two at least half its
// larger side, 256..4096 (1024 at 1280 x 720: measured, docs/BENCHMARKS.md, within 0.06-0.3 % of the
// rays' pixels there; a map's pass costs its texels, so a small image gets a small map), at most `limit`.
uint32_t autoShadowMapSize(uint32_t width, uint32_t height, uint32_t limit);
// `options` as a renderer of width x height runs them: the technique resolved (Auto) and the map
// size (0) derived.
ShadingOptions resolveShadows(const Scene& scene, ShadingOptions options, uint32_t width, uint32_t height, uint32_t limit);

// The views of the scene's lights at `time`, in the lights' order, for maps of size x size texels
// (the first view of a light says how many it has, GpuShadowView.info.z):
// - directional: one orthographic view along the light, square, over the casters' footprint (objects
//   whose bounds are over 8 times the median caster's, such as a ground, cast where the footprint
//   of the others reaches but do not widen it), its depth over every caster;
// - spot within 60 degrees: one perspective view of the outer cone; wider spots and point lights:
//   six 90-degree views (a cube, faces by the major axis), each widened by two texels so the
//   bilinear comparison at a face's edge stays inside it. Depth from just before the nearest
//   caster's bounds (at least 1/10 000 of the farthest caster's distance) to just past the farthest.
std::vector<gpu::GpuShadowView> shadowViews(const Scene& scene, double time, uint32_t size);
// The same into `scratch.views`, reusing the scratch's storage (per frame: no allocation once sized).
struct ShadowViewScratch {
  using Box = std::array<glm::vec3, 2>;  // world bounds {min, max}
  std::vector<Box> all;  // every caster's bounds
  std::vector<float> extent, sorted;
  std::vector<Box> fit;  // the directional footprint's
  std::vector<gpu::GpuShadowView> views;
};
void shadowViews(const Scene& scene, double time, uint32_t size, ShadowViewScratch& scratch);

class ShadowMapPass {
 public:
  // Maps of size x size texels (at most the device's 2D limit), a layer per view of the scene's lights.
  ShadowMapPass(const Context& ctx, const Scene& scene, uint32_t size);

  // Writes the lights' views at `time` (host-visible: call between frames, as SceneGpu::update).
  void update(const Scene& scene, double time);
  // Renders every caster (castsShadowMap, asked each frame) into every view, then leaves the maps in kReadyState.
  // `sceneGpu`: the scene's buffers (its bindings, and its index buffer: the draws are indexed).
  void record(VkCommandBuffer cmd, const Scene& scene, double time, const SceneGpu& sceneGpu);
  // What shade_map.frag reads: the maps (comparison sampler) and the views.
  std::array<Bind, 2> binds() const;

  uint32_t size() const { return size_; }
  uint32_t viewCount() const { return viewCount_; }
  uint64_t bytes() const { return uint64_t(size_) * size_ * 4u * viewCount_; }
  static constexpr VkFormat kFormat = VK_FORMAT_D32_SFLOAT;
  static constexpr ImageState kReadyState{VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT,
                                         VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};

 private:
  const Context& ctx_;
  uint32_t size_, viewCount_;
  Image maps_;
  std::vector<UniqueImageView> layerViews_;  // one per view: the depth attachment it is rendered into
  Buffer views_;                             // GpuShadowView[viewCount_], host-visible
  UniqueSampler compare_;
  ShadowViewScratch scratch_;
  Program program_;
};

}  // namespace prism
