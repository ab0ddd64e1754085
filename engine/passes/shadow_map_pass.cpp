#include "passes/shadow_map_pass.h"

#include "passes/scene_gpu.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/gtc/matrix_transform.hpp>

#include "vk/check.h"

namespace prism {

bool castsShadowMap(const Scene& scene, const Object& object) {
  const Material& m = scene.materials.at(object.material);
  return m.alphaMode != Material::AlphaMode::Blend && !(m.transmission > 0.0f && m.metallic < 1.0f);
}

bool shadowMapsSuffice(const Scene& scene) {
  return std::all_of(scene.objects.begin(), scene.objects.end(), [&](const Object& o) {
    return castsShadowMap(scene, o) && scene.materials.at(o.material).alphaMode == Material::AlphaMode::Opaque;
  });
}

ShadingOptions::ShadowTechnique resolveShadowTechnique(const Scene& scene, const ShadingOptions& options) {
  using T = ShadingOptions::ShadowTechnique;
  if (scene.lights.empty()) return T::Rays;  // nothing to map: no rays are traced either
  if (options.shadowTechnique != T::Auto) return options.shadowTechnique;
  return shadowMapsSuffice(scene) ? T::Map : T::Rays;
}

uint32_t autoShadowMapSize(uint32_t width, uint32_t height, uint32_t limit) {
  const uint32_t half = std::max(width, height) / 2;
  uint32_t size = 256;
  while (size < half && size < 4096) size *= 2;
  return std::min(size, limit);
}

ShadingOptions resolveShadows(const Scene& scene, ShadingOptions options, uint32_t width, uint32_t height, uint32_t limit) {
  options.shadowTechnique = resolveShadowTechnique(scene, options);
  if (options.shadowMapSize == 0) options.shadowMapSize = autoShadowMapSize(width, height, limit);
  return options;
}

namespace {

using Box = ShadowViewScratch::Box;

void forCorners(const Box& b, auto&& f) {
  for (int i = 0; i < 8; ++i) f(glm::vec3(i & 1 ? b[1].x : b[0].x, i & 2 ? b[1].y : b[0].y, i & 4 ? b[1].z : b[0].z));
}

glm::vec3 upFor(const glm::vec3& forward) {
  return std::abs(forward.y) > 0.99f ? glm::vec3(1.0f, 0.0f, 0.0f) : glm::vec3(0.0f, 1.0f, 0.0f);
}

// The directional light's one view: orthographic along `dir` over the footprint of `fit`, its
// depth over every caster in `all`.
gpu::GpuShadowView directionalView(glm::vec3 dir, const std::vector<Box>& fit, const std::vector<Box>& all, uint32_t size) {
  dir = glm::normalize(dir);
  const glm::mat4 view = glm::lookAt(glm::vec3(0.0f), dir, upFor(dir));
  glm::vec2 lo(std::numeric_limits<float>::max()), hi(-std::numeric_limits<float>::max());
  float zNear = std::numeric_limits<float>::max(), zFar = -std::numeric_limits<float>::max();
  for (const Box& b : fit)
    forCorners(b, [&](glm::vec3 c) {
      glm::vec3 v = glm::vec3(view * glm::vec4(c, 1.0f));
      lo = glm::min(lo, glm::vec2(v));
      hi = glm::max(hi, glm::vec2(v));
    });
  for (const Box& b : all)
    forCorners(b, [&](glm::vec3 c) {
      float depth = -(view * glm::vec4(c, 1.0f)).z;
      zNear = std::min(zNear, depth);
      zFar = std::max(zFar, depth);
    });
  // Square texels, the footprint's larger side plus two texels of margin; depth a little wider.
  glm::vec2 mid = 0.5f * (lo + hi);
  float half = 0.5f * std::max(hi.x - lo.x, hi.y - lo.y) * (1.0f + 4.0f / float(size)) + 1e-4f;
  float pad = 1e-3f * (zFar - zNear) + 1e-4f;
  glm::mat4 proj = glm::orthoRH_ZO(mid.x - half, mid.x + half, mid.y - half, mid.y + half, zNear - pad, zFar + pad);
  return {proj * view, glm::vec4(2.0f * half / float(size), 0.0f, 1.0f, 0.0f)};
}

gpu::GpuShadowView perspectiveView(glm::vec3 pos, glm::vec3 forward, glm::vec3 up, float tanHalf, float zNear, float zFar,
                                   uint32_t size, uint32_t count) {
  glm::mat4 view = glm::lookAt(pos, pos + forward, up);
  glm::mat4 proj = glm::perspectiveRH_ZO(2.0f * std::atan(tanHalf), 1.0f, zNear, zFar);
  return {proj * view, glm::vec4(2.0f * tanHalf / float(size), 1.0f, float(count), 0.0f)};
}

}  // namespace

std::vector<gpu::GpuShadowView> shadowViews(const Scene& scene, double time, uint32_t size) {
  ShadowViewScratch scratch;
  shadowViews(scene, time, size, scratch);
  return scratch.views;
}

void shadowViews(const Scene& scene, double time, uint32_t size, ShadowViewScratch& scratch) {
  auto& [all, extent, sorted, fit, views] = scratch;  // (cleared, keeping their capacity)
  all.clear();
  extent.clear();
  fit.clear();
  views.clear();
  for (const Object& o : scene.objects)
    if (castsShadowMap(scene, o)) all.push_back(objectBounds(scene, o, time));
  if (all.empty()) all.push_back({glm::vec3(-1.0f), glm::vec3(1.0f)});  // nothing casts: any view will do
  // The footprint: casters up to 8 times the median caster's extent (a ground does not widen it).
  for (const Box& b : all) {
    glm::vec3 e = b[1] - b[0];
    extent.push_back(std::max(e.x, std::max(e.y, e.z)));
  }
  sorted.assign(extent.begin(), extent.end());  // the lower median: of a sphere on a ground, the sphere's
  std::nth_element(sorted.begin(), sorted.begin() + (sorted.size() - 1) / 2, sorted.end());
  const float median = sorted[(sorted.size() - 1) / 2];
  for (size_t i = 0; i < all.size(); ++i)
    if (extent[i] <= 8.0f * median) fit.push_back(all[i]);

  for (const Light& l : scene.lights) {
    if (l.type == Light::Type::Directional) {
      views.push_back(directionalView(l.direction, fit, all, size));
      continue;
    }
    // Depth from just before the nearest caster's bounds (a standard-Z map's precision is set by the
    // near plane; 1/10 000 of the far one where the light is inside a caster's bounds) to past the farthest.
    float zFar = 0.0f, nearest = std::numeric_limits<float>::max();
    for (const Box& b : all) {
      forCorners(b, [&](glm::vec3 c) { zFar = std::max(zFar, glm::length(c - l.position)); });
      nearest = std::min(nearest, glm::length(glm::max(glm::max(b[0] - l.position, l.position - b[1]), glm::vec3(0.0f))));
    }
    zFar = zFar * 1.01f + 1e-3f;
    const float zNear = std::clamp(0.9f * nearest, std::max(zFar * 1e-4f, 1e-4f), 0.5f * zFar);
    const float margin = 1.0f + 4.0f / float(size);  // two texels each side
    if (l.type == Light::Type::Spot && std::cos(l.outerConeAngle) >= PRISM_SPOT_SINGLE_VIEW_COS) {
      glm::vec3 forward = glm::normalize(l.direction);
      views.push_back(perspectiveView(l.position, forward, upFor(forward), std::tan(l.outerConeAngle) * margin, zNear, zFar, size, 1));
      continue;
    }
    // The cube: +x, -x, +y, -y, +z, -z (the shader picks by the major axis of p - the light).
    const glm::vec3 axes[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
    for (const glm::vec3& a : axes) views.push_back(perspectiveView(l.position, a, upFor(a), margin, zNear, zFar, size, 6));
  }
}

ShadowMapPass::ShadowMapPass(const Context& ctx, const Scene& scene, uint32_t size)
    : ctx_(ctx),
      size_(size),
      viewCount_(uint32_t(std::max<size_t>(shadowViews(scene, 0.0, std::max(size, 1u)).size(), 1))),
      maps_([&] {
        ImageDesc d;
        d.format = kFormat;
        d.width = d.height = size;
        d.arrayLayers = viewCount_;
        d.usage = VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT | VK_IMAGE_USAGE_SAMPLED_BIT;
        d.aspect = VK_IMAGE_ASPECT_DEPTH_BIT;
        return createImage(ctx, d);  // (checks the size against the device's limit, naming it)
      }()),
      views_(createBuffer(ctx, sizeof(gpu::GpuShadowView) * viewCount_, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::Upload)),
      compare_(createSampler(ctx, [&] {
        SamplerDesc s;
        s.mipmap = VK_SAMPLER_MIPMAP_MODE_NEAREST;
        s.compare = true;
        // Bilinear comparison where the device filters the format (optional for depth formats).
        VkFormatProperties props;
        vkGetPhysicalDeviceFormatProperties(ctx.physicalDevice(), kFormat, &props);
        if (!(props.optimalTilingFeatures & VK_FORMAT_FEATURE_SAMPLED_IMAGE_FILTER_LINEAR_BIT)) s.filter = VK_FILTER_NEAREST;
        return s;
      }())),
      program_(createGraphicsProgram(ctx, loadShader(ctx, "shadow.vert"), loadShader(ctx, "shadow.frag"),
                                     // Standard depth (0 near), both faces: open meshes cast too.
                                     {{}, kFormat, true, true, VK_COMPARE_OP_LESS, VK_CULL_MODE_NONE}, sizeof(gpu::ShadowPush))) {
  for (uint32_t v = 0; v < viewCount_; ++v) layerViews_.push_back(createImageView(ctx, maps_, VK_IMAGE_VIEW_TYPE_2D, 0, v, 1));
  update(scene, 0.0);
}

void ShadowMapPass::update(const Scene& scene, double time) {
  shadowViews(scene, time, size_, scratch_);  // (no allocation after the first frame)
  std::vector<gpu::GpuShadowView>& views = scratch_.views;
  views.resize(viewCount_, gpu::GpuShadowView{glm::mat4(1.0f), glm::vec4(1.0f, 0.0f, 1.0f, 0.0f)});
  std::copy(views.begin(), views.end(), static_cast<gpu::GpuShadowView*>(views_.mapped));
}

void ShadowMapPass::record(VkCommandBuffer cmd, const Scene& scene, double time, const SceneGpu& sceneGpu) {
  // Last frame the shading pass sampled the maps: they are cleared now.
  const ImageState before{kReadyState.stage, VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED};
  pipelineBarrier(cmd, {}, {imageBarrier(maps_.image, before, state::depthAttachment, {}, VK_IMAGE_ASPECT_DEPTH_BIT)});
  vkCmdBindIndexBuffer(cmd, sceneGpu.indices(), 0, VK_INDEX_TYPE_UINT32);  // (the draws are indexed, as the shading pass's)
  VkViewport viewport{0.0f, 0.0f, float(size_), float(size_), 0.0f, 1.0f};
  VkRect2D scissor{{0, 0}, {size_, size_}};
  for (uint32_t v = 0; v < viewCount_; ++v) {
    VkRenderingAttachmentInfo depth{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
    depth.imageView = layerViews_[v];
    depth.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
    depth.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
    depth.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
    depth.clearValue.depthStencil = {1.0f, 0};  // far: nothing casts
    VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
    ri.renderArea = scissor;
    ri.layerCount = 1;
    ri.pDepthAttachment = &depth;
    vkCmdBeginRendering(cmd, &ri);
    vkCmdSetViewport(cmd, 0, 1, &viewport);
    vkCmdSetScissor(cmd, 0, 1, &scissor);
    bindProgram(ctx_, cmd, program_, {Bind::buf(PRISM_BIND_SHADOW_VIEWS, views_.buffer)}, sceneGpu.binds());
    for (const Object& o : scene.objects) {
      if (!castsShadowMap(scene, o)) continue;  // (per frame: a material may change between frames)
      pushConstants(cmd, program_, gpu::ShadowPush{objectTransform(o, time), v});
      vkCmdDrawIndexed(cmd, 3 * o.geometry.triangleCount, 1, 3 * o.geometry.firstTriangle, int32_t(o.geometry.firstVertex), 0);
    }
    vkCmdEndRendering(cmd);
  }
  pipelineBarrier(cmd, {}, {imageBarrier(maps_.image, state::depthAttachment, kReadyState, {}, VK_IMAGE_ASPECT_DEPTH_BIT)});
}

std::array<Bind, 2> ShadowMapPass::binds() const {
  return {Bind::sampled(PRISM_BIND_SHADOW_MAP, maps_.view, compare_), Bind::buf(PRISM_BIND_SHADOW_VIEWS, views_.buffer)};
}

}  // namespace prism
