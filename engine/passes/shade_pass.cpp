#include "passes/shade_pass.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "passes/scene_gpu.h"

#include "shared.h"
#include "vk/barriers.h"
#include "vk/check.h"
#include "vk/commands.h"

namespace prism {

SphereLod sphereLodFor(const Scene& scene, const Object& o, double time, uint32_t height, bool finest) {
  const std::vector<SphereLod>& lods = scene.geometry.sphereLods;
  if (lods.empty()) return {PRISM_SPHERE_SEGMENTS, o.geometry};
  const glm::mat4 model = objectTransform(o, time);
  const float radius = glm::length(glm::vec3(model[0]));
  const Camera& camera = scene.camera;
  const float nearest = glm::length(glm::vec3(model[3]) - camera.position) - radius;  // along the view ray
  if (finest || !(nearest > 0.0f)) return lods.front();
  const float pixelsPerUnit = camera.orthographic ? 0.5f * float(height) / camera.ymag
                                                  : 0.5f * float(height) / (nearest * std::tan(glm::radians(0.5f * camera.fovY)));
  for (size_t k = lods.size(); k-- > 1;) {
    const double a = PRISM_SPHERE_FACE_ANGLE(lods[k].segments);  // (as shade.vert circumscribes)
    if (double(radius) * (1.0 / std::cos(a) - 1.0) * double(pixelsPerUnit) <= PRISM_SPHERE_LOD_PIXELS) return lods[k];
  }
  return lods.front();
}

const char* name(ShadingOptions::Fresnel v) { return v == ShadingOptions::Fresnel::Exact ? "exact" : "schlick"; }
const char* name(ShadingOptions::Mode v) {
  return v == ShadingOptions::Mode::Mix ? "mix" : v == ShadingOptions::Mode::Reflection ? "reflection" : "refraction";
}
const char* name(ShadingOptions::Correction v) {
  return v == ShadingOptions::Correction::None    ? "none"
         : v == ShadingOptions::Correction::Box   ? "box"
         : v == ShadingOptions::Correction::March ? "march"
                                                  : "trace";
}
const char* name(ShadingOptions::Lookup v) { return v == ShadingOptions::Lookup::Cube ? "cube" : "spheremap"; }
const char* name(ShadingOptions::ShadowTechnique v) {
  return v == ShadingOptions::ShadowTechnique::Auto ? "auto" : v == ShadingOptions::ShadowTechnique::Rays ? "rays" : "map";
}
// The objects' triangles are the scene's (SceneGpu uploads them): nothing to upload here.
ShadePass::ShadePass(const Context& ctx, uint32_t width, uint32_t height)
    : ctx_(ctx),
      nearest_(createSampler(ctx, {VK_FILTER_NEAREST, VK_SAMPLER_MIPMAP_MODE_NEAREST})),
      sky_(createGraphicsProgram(ctx, loadShader(ctx, "sky.vert"), loadShader(ctx, "sky.frag"),
                                 // Drawn last at the far plane (reversed-Z: 0), only where no object wrote
                                 // depth: the depth test culls the pixels under objects before shading.
                                 {{kHdrFormat}, kDepthFormat, true, false, VK_COMPARE_OP_GREATER_OR_EQUAL, VK_CULL_MODE_NONE}, 0)),
      vertex_(loadShader(ctx, "shade.vert")),
      fragment_(loadShader(ctx, "shade.frag")),
      fragmentMap_(loadShader(ctx, "shade_map.frag")),
      fragmentUniform_(loadShader(ctx, "shade_uniform.frag")),
      fragmentMapUniform_(loadShader(ctx, "shade_map_uniform.frag")) {
  ImageDesc hd;
  hd.format = kHdrFormat;
  hd.width = width;
  hd.height = height;
  hd.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT;
  hdr_ = createImage(ctx, hd);
  ImageDesc dd;
  dd.format = kDepthFormat;
  dd.width = width;
  dd.height = height;
  dd.usage = VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT;
  dd.aspect = VK_IMAGE_ASPECT_DEPTH_BIT;
  depth_ = createImage(ctx, dd);
}

void shadowReceivers(const Scene& scene, double time, std::vector<uint8_t>& receives, std::vector<glm::vec4>& balls) {
  const size_t n = scene.objects.size();
  receives.assign(n, 0);
  balls.resize(n);
  for (size_t i = 0; i < n; ++i) {
    const Object& o = scene.objects[i];
    if (o.type == Object::Type::Sphere) {  // exact
      const glm::mat4 model = objectTransform(o, time);
      balls[i] = glm::vec4(glm::vec3(model[3]), glm::length(glm::vec3(model[0])));
      continue;
    }
    const auto b = objectBounds(scene, o, time);
    balls[i] = glm::vec4(0.5f * (b[0] + b[1]), 0.5f * glm::length(b[1] - b[0]));
  }
  // The distance from p to the points a + t d, t in [0, tMax].
  auto distance = [](glm::vec3 p, glm::vec3 a, glm::vec3 d, float tMax) {
    const float t = std::clamp(glm::dot(p - a, d) / std::max(glm::dot(d, d), 1e-30f), 0.0f, tMax);
    return glm::length(p - (a + t * d));
  };
  for (size_t i = 0; i < n; ++i) {
    const Object::Type type = scene.objects[i].type;
    const bool selfShadows = type == Object::Type::Mesh || type == Object::Type::Torus;
    for (size_t j = 0; j < n && !receives[i]; ++j) {
      if (j == i) {
        receives[i] = selfShadows;
        continue;
      }
      const float reach = (balls[i].w + balls[j].w) * 1.001f + 1e-5f;  // (a margin for rounding)
      const glm::vec3 ci(balls[i]), cj(balls[j]);
      for (const Light& l : scene.lights) {
        const bool directional = l.type == Light::Type::Directional;
        bool near;
        if (directional && type == Object::Type::Sphere) {
          // A sphere's lit half (N . L > 0: the others trace no shadow ray) swept towards the light:
          // the half-cylinder of its radius from the plane through its centre.
          const glm::vec3 L = -glm::normalize(l.direction);
          const float s = glm::dot(cj - ci, L), radial = std::max(glm::length(cj - ci - s * L) - balls[i].w, 0.0f);
          near = (s >= 0.0f ? radial : std::sqrt(s * s + radial * radial)) < balls[j].w * 1.001f + 1e-5f;
        } else {
          near = (directional ? distance(cj, ci, -glm::normalize(l.direction), 3e38f) : distance(cj, ci, l.position - ci, 1.0f)) < reach;
        }
        if (near) {
          receives[i] = 1;
          break;
        }
      }
    }
  }
}

uint32_t ShadePass::variant(const Object& o, const Material& m, const ShadingOptions& options, bool inside, bool shadowed) {
  uint32_t v = 0;
  bool refracts = m.transmission > 0.0f || options.mode == ShadingOptions::Mode::Refraction;
  if (refracts && options.mode != ShadingOptions::Mode::Reflection) v |= PRISM_VARIANT_TRANSMISSION;
  if ((v & PRISM_VARIANT_TRANSMISSION) && options.dispersion && m.dispersion > 0.0f) v |= PRISM_VARIANT_DISPERSION;
  if (o.type == Object::Type::Sphere) v |= PRISM_VARIANT_SPHERE;
  if (options.fresnel == ShadingOptions::Fresnel::Schlick) v |= PRISM_VARIANT_SCHLICK;
  if (options.lookup == ShadingOptions::Lookup::SphereMap) v |= PRISM_VARIANT_SPHERE_MAP;
  // Trace correction where the object's lobes can be narrow enough to show it (on lavapipe a
  // pipeline pays for the traced lookup's code at every pixel, taken or not): a rougher material
  // reads the probe along its own directions.
  ShadingOptions::Correction correction = options.correction;
  if (correction == ShadingOptions::Correction::Trace && m.roughness >= PRISM_TRACE_MAX_ROUGHNESS && m.metallicRoughnessTexture.image < 0)
    correction = ShadingOptions::Correction::None;
  v |= uint32_t(correction) << PRISM_VARIANT_CORRECTION_SHIFT;
  v |= uint32_t(options.mode) << PRISM_VARIANT_MODE_SHIFT;
  for (const TextureRef* t : m.textures())
    if (t->image >= 0) v |= PRISM_VARIANT_TEXTURED;
  if (o.vertexColors) v |= PRISM_VARIANT_TEXTURED;
  if (m.alphaMode == Material::AlphaMode::Mask) v |= PRISM_VARIANT_ALPHA_MASK;
  if (m.alphaMode == Material::AlphaMode::Blend) v |= PRISM_VARIANT_BLEND;
  if (m.doubleSided) v |= PRISM_VARIANT_DOUBLE_SIDED;
  const bool map = options.shadowTechnique == ShadingOptions::ShadowTechnique::Map;
  if (options.shadows && (shadowed || map)) v |= PRISM_VARIANT_SHADOWS;  // (the maps' lookup is cheap: not culled)
  if (options.shadows && map) v |= PRISM_VARIANT_SHADOW_MAP;
  if (m.hasSpecular()) v |= PRISM_VARIANT_SPECULAR;
  if (inside) v |= PRISM_VARIANT_INSIDE;
  return v;
}

namespace {
// A pipeline per (variant, the object's own shape): paths inside an object trace only its shape.
uint64_t variantKey(uint32_t variant, const Object& o) { return uint64_t(variant) << 8 | gpuShapeType(o.type); }
}  // namespace

void ShadePass::findReceivers(const Scene& scene, const ShadingOptions& options, double time) {
  const bool rays = options.shadows && !scene.lights.empty() && options.shadowTechnique != ShadingOptions::ShadowTechnique::Map;
  if (rays && options.cullShadowRays) shadowReceivers(scene, time, receives_, balls_);
  else receives_.assign(scene.objects.size(), 1);
}

void ShadePass::prepare(const Scene& scene, const ShadingOptions& options, int inside, double time) {
  // Shadow rays meet every shape of the scene, and read what the blockers cover (the scene's
  // features, worked out only when a pipeline is to be made: prepare runs every frame).
  // Shadow maps need none of that: the maps are rendered apart (ShadowMapPass).
  const bool map = options.shadowTechnique == ShadingOptions::ShadowTechnique::Map;
  const bool lit = options.shadows && !scene.lights.empty();
  const bool shadows = lit && !map;
  findReceivers(scene, options, time);
  // The variants are made for the scene's object count (the uniform block's size): a scene of
  // another count (a renderer keeps its scene's) makes them anew.
  if (scene.objects.size() != objectCount_) {
    variants_.clear();
    objectCount_ = scene.objects.size();
  }
  const bool uniform = options.uniformObjects && objectsFitUniformBlock(ctx_, objectCount_);
  std::optional<TraceFeatures> sceneFeatures;
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const Object& o = scene.objects[i];
    uint32_t v = variant(o, scene.materials.at(o.material), options, int(i) == inside, receives_[i] != 0);
    const bool shadowed = lit && (v & PRISM_VARIANT_SHADOWS) != 0;  // (lit: some light to cast them)
    const uint32_t shadowConstant = !shadowed ? PRISM_SHADOWS_OFF : map ? PRISM_SHADOWS_MAP : PRISM_SHADOWS_RAYS;
    uint64_t key = variantKey(v, o);
    if (variants_.count(key)) continue;
    if (!sceneFeatures) sceneFeatures = traceFeatures(scene, false, shadows);  // (the scene's: shared by its variants)
    const TraceFeatures& features = *sceneFeatures;
    // Blended objects test depth against what is opaque but write none (they are drawn after it,
    // far to near); double-sided ones are not culled; the one the camera is inside shows its inner
    // faces (its outer ones cull).
    const VkCullModeFlags cull = (v & PRISM_VARIANT_INSIDE)        ? VK_CULL_MODE_FRONT_BIT
                                 : (v & PRISM_VARIANT_DOUBLE_SIDED) ? VK_CULL_MODE_NONE
                                                                    : VK_CULL_MODE_BACK_BIT;
    const bool blend = (v & PRISM_VARIANT_BLEND) != 0;
    // Trace correction meets every shape too, and shades what the probe cannot see (textures,
    // coverage and specular as the scene has them).
    const bool traced = ((v >> PRISM_VARIANT_CORRECTION_SHIFT) & 3u) == PRISM_CORRECTION_TRACE;
    const bool rays = (shadows && shadowed) || traced;
    GraphicsState state{{kHdrFormat},
                        kDepthFormat,
                        true,
                        !blend,
                        VK_COMPARE_OP_GREATER,
                        cull,
                        blend,
                        {v, (1u << gpuShapeType(o.type)) | (rays ? features.shapes : 0u),
                         ((v & PRISM_VARIANT_TEXTURED) || (rays && features.surfaceData && (traced || features.coverage))) ? 1u : 0u,
                         rays && features.coverage ? 1u : 0u, shadowConstant,
                         (v & PRISM_VARIANT_SPECULAR) || (rays && features.specular) ? 1u : 0u, 0u, features.topLevel ? 1u : 0u,
                         uniform ? uint32_t(objectCount_) : 1u}};
    const bool maps = (v & PRISM_VARIANT_SHADOW_MAP) != 0;
    const Shader& fragment = uniform ? (maps ? fragmentMapUniform_ : fragmentUniform_) : (maps ? fragmentMap_ : fragment_);
    variants_.emplace(key, createGraphicsProgram(ctx_, vertex_, fragment, state, sizeof(gpu::DrawPush)));
  }
}

void ShadePass::record(VkCommandBuffer cmd, const Scene& scene, double time, std::span<const Bind> sceneBinds,
                       const ProbeLighting& probe, const ShadingOptions& options, int inside, std::span<const Bind> shadowMaps) {
  binds_.assign(sceneBinds.begin(), sceneBinds.end());  // (keeps its capacity: no per-frame allocation)
  findReceivers(scene, options, time);  // (as prepare found them at this time)
  binds_.insert(binds_.end(), shadowMaps.begin(), shadowMaps.end());
  // Last frame the tone mapper read the HDR target and the depth was written: both are cleared now.
  ImageState hdrBefore{kHdrReadyState.stage, VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED};
  ImageState depthBefore{state::depthAttachment.stage, state::depthAttachment.access, VK_IMAGE_LAYOUT_UNDEFINED};
  pipelineBarrier(cmd, {},
                  {imageBarrier(hdr_.image, hdrBefore, state::colorAttachment),
                   imageBarrier(depth_.image, depthBefore, state::depthAttachment, {}, VK_IMAGE_ASPECT_DEPTH_BIT)});

  const uint32_t w = hdr_.desc.width, h = hdr_.desc.height;
  VkRenderingAttachmentInfo color{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  color.imageView = hdr_.view;
  color.imageLayout = VK_IMAGE_LAYOUT_COLOR_ATTACHMENT_OPTIMAL;
  color.loadOp = VK_ATTACHMENT_LOAD_OP_DONT_CARE;  // the objects and then the sky cover every pixel
  color.storeOp = VK_ATTACHMENT_STORE_OP_STORE;
  VkRenderingAttachmentInfo depth{VK_STRUCTURE_TYPE_RENDERING_ATTACHMENT_INFO};
  depth.imageView = depth_.view;
  depth.imageLayout = VK_IMAGE_LAYOUT_DEPTH_ATTACHMENT_OPTIMAL;
  depth.loadOp = VK_ATTACHMENT_LOAD_OP_CLEAR;
  depth.storeOp = VK_ATTACHMENT_STORE_OP_DONT_CARE;
  depth.clearValue.depthStencil = {0.0f, 0};  // reversed-Z: 0 is far
  VkRenderingInfo ri{VK_STRUCTURE_TYPE_RENDERING_INFO};
  ri.renderArea = {{0, 0}, {w, h}};
  ri.layerCount = 1;
  ri.colorAttachmentCount = 1;
  ri.pColorAttachments = &color;
  ri.pDepthAttachment = &depth;
  vkCmdBeginRendering(cmd, &ri);
  VkViewport viewport{0.0f, 0.0f, float(w), float(h), 0.0f, 1.0f};
  VkRect2D scissor{{0, 0}, {w, h}};
  vkCmdSetViewport(cmd, 0, 1, &viewport);
  vkCmdSetScissor(cmd, 0, 1, &scissor);

  // Each object draws its shape's triangle range (shade.vert pulls the indices): the same
  // triangles and the same objectTransform the probe's ray tracing uses, with its variant. Opaque
  // (and masked) objects first, then the sky, then blended ones from far to near (by their bounds'
  // centres: glTF's BLEND is "over" what lies behind, and the order is per object, not per pixel).
  std::vector<uint32_t>& opaque = opaque_;
  std::vector<uint32_t>& blended = blended_;
  std::vector<float>& distance = distance_;
  opaque.clear();
  blended.clear();
  distance.assign(scene.objects.size(), 0.0f);
  for (uint32_t i = 0; i < uint32_t(scene.objects.size()); ++i)
    (scene.materials.at(scene.objects[i].material).alphaMode == Material::AlphaMode::Blend ? blended : opaque).push_back(i);
  for (uint32_t i : blended) {
    const auto b = objectBounds(scene, scene.objects[i], time);
    distance[i] = glm::length(0.5f * (b[0] + b[1]) - scene.camera.position);
  }
  std::sort(blended.begin(), blended.end(),  // (ties by index: the same order every frame)
            [&](uint32_t a, uint32_t b) { return distance[a] != distance[b] ? distance[a] > distance[b] : a < b; });
  const Program* bound = nullptr;
  auto draw = [&](uint32_t i) {
    const Object& o = scene.objects[i];
    const uint32_t v = variant(o, scene.materials.at(o.material), options, int(i) == inside, receives_.at(i) != 0);
    auto it = variants_.find(variantKey(v, o));
    if (it == variants_.end()) throw Error("shading pass: variant not prepared (call prepare)");
    const bool sphere = o.type == Object::Type::Sphere;
    const SphereLod lod = sphere ? sphereLodFor(scene, o, time, h, (v & PRISM_VARIANT_TEXTURED) != 0u) : SphereLod{0u, o.geometry};
    if (bound != &it->second) {
      bound = &it->second;
      bindProgram(ctx_, cmd, *bound,
                  {Bind::sampled(PRISM_BIND_PROBE, probe.prefiltered, probe.sampler),
                   Bind::buf(PRISM_BIND_SH, probe.irradianceSH),
                   Bind::sampled(PRISM_BIND_PROBE_DISTANCE, probe.radiance, nearest_),
                   Bind::sampled(PRISM_BIND_SPHERE_MAP, probe.sphereMap, probe.sphereSampler)},
                  binds_);
    }
    pushConstants(cmd, *bound,
                  gpu::DrawPush{objectTransform(o, time), o.material, lod.segments, lod.range.firstVertex, i});
    vkCmdDraw(cmd, 3 * lod.range.triangleCount, 1, 3 * lod.range.firstTriangle, 0);
  };
  for (uint32_t i : opaque) draw(i);
  // The sky: every pixel no opaque object covers (the depth is still the cleared far plane there).
  bindProgram(ctx_, cmd, sky_, {}, sceneBinds);
  vkCmdDraw(cmd, 3, 1, 0, 0);
  bound = nullptr;
  for (uint32_t i : blended) draw(i);
  vkCmdEndRendering(cmd);
  pipelineBarrier(cmd, {}, {imageBarrier(hdr_.image, state::colorAttachment, kHdrReadyState)});
}

}  // namespace prism
