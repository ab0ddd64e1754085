#include "passes/scene_gpu.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>

#include "io/image_io.h"
#include "passes/probe_tiles.h"
#include "passes/shadow_grids.h"
#include "scene/bvh.h"
#include "vk/check.h"
#include "vk/transfer.h"

namespace prism {

namespace {
constexpr VkBufferUsageFlags kStorage = VK_BUFFER_USAGE_STORAGE_BUFFER_BIT;
template <class T>
VkDeviceSize arrayBytes(size_t n) {
  return VkDeviceSize(sizeof(T) * std::max<size_t>(n, 1));  // never a zero-sized buffer
}
template <class T>
Buffer uploadStorage(const Context& ctx, CommandRunner& runner, const std::vector<T>& items) {
  return uploadStorageBuffer(ctx, runner, std::as_bytes(std::span(items)), arrayBytes<T>(items.size()));
}

// The triangles' vertex indices, three a triangle (SceneGpu::indices).
std::vector<uint32_t> triangleIndices(const std::vector<gpu::GpuTriangle>& triangles) {
  std::vector<uint32_t> out;
  out.reserve(3 * triangles.size());
  for (const gpu::GpuTriangle& t : triangles) out.insert(out.end(), {t.v.x, t.v.y, t.v.z});
  return out;
}

// The host copy into its mapped buffer (none where it is empty: a scene without materials).
template <class T>
void copyTo(const Buffer& buffer, const std::vector<T>& values) {
  if (!values.empty()) std::memcpy(buffer.mapped, values.data(), values.size() * sizeof(T));
}

// An object as the shaders see it at `time` (objectTransform, shared with the rasterizer).
gpu::GpuObject gpuObject(const Object& o, double time) {
  glm::mat4 model = objectTransform(o, time);
  gpu::GpuObject g;
  g.worldFromObject = model;
  g.objectFromWorld = glm::mat4(glm::inverse(glm::dmat4(model)));
  g.info = glm::uvec4(gpuShapeType(o.type), o.material, o.hero ? 1u : 0u, 0u);
  const GeometryRange& r = o.geometry;
  g.geometry = glm::uvec4(r.firstNode, r.firstTriangle, r.firstVertex, r.triangleCount);
  // Spheres are traced analytically in world space (their scale is uniform).
  g.params = glm::vec4(glm::vec3(model[3]), glm::length(glm::vec3(model[0])));
  return g;
}
// The top level over the objects' world boxes at `time` into the mapped buffers (2n - 1 nodes and
// n indices at most: leaves of one object).
void writeTlas(const Scene& scene, double time, const Buffer& nodes, const Buffer& objects) {
  if (!walksTopLevel(scene)) return;
  std::vector<std::array<glm::vec3, 2>> boxes;
  boxes.reserve(scene.objects.size());
  for (const Object& o : scene.objects) boxes.push_back(objectBounds(scene, o, time));
  const ObjectBvh bvh = buildObjectBvh(boxes);
  std::memcpy(nodes.mapped, bvh.nodes.data(), bvh.nodes.size() * sizeof(gpu::GpuBvhNode));
  std::memcpy(objects.mapped, bvh.objects.data(), bvh.objects.size() * sizeof(uint32_t));
}
// A host-visible buffer's first `words` uint words.
std::span<uint32_t> mappedWords(const Buffer& buffer, size_t words) { return {static_cast<uint32_t*>(buffer.mapped), words}; }

// Without a top level, the objects by shape (stable: by index within a shape) into the mapped index
// list, and each shape's end in it (FrameUniforms::shapeEnds): one loop a shape, with no code of
// the other shapes in it.
glm::uvec4 writeObjectsByShape(const Scene& scene, const Buffer& objects) {
  glm::uvec4 ends(0u);
  const std::vector<uint32_t> list = objectsByShape(scene, false, ends);
  std::copy(list.begin(), list.end(), static_cast<uint32_t*>(objects.mapped));  // (a scene may have no objects)
  return ends;
}
}  // namespace

uint32_t gpuShapeType(Object::Type type) {
  static const uint32_t kTypes[] = {PRISM_OBJECT_SPHERE, PRISM_OBJECT_BOX, PRISM_OBJECT_PLANE, PRISM_OBJECT_MESH,
                                    PRISM_OBJECT_MESH};  // a torus is traced as its mesh
  return kTypes[size_t(type)];
}

std::vector<uint32_t> objectsByShape(const Scene& scene, bool skipHero, glm::uvec4& ends) {
  std::vector<uint32_t> list;
  for (uint32_t type = PRISM_OBJECT_SPHERE; type <= PRISM_OBJECT_MESH; ++type) {
    for (uint32_t i = 0; i < scene.objects.size(); ++i)
      if (!(skipHero && scene.objects[i].hero) && gpuShapeType(scene.objects[i].type) == type) list.push_back(i);
    ends[type] = uint32_t(list.size());
  }
  return list;
}

bool walksTopLevel(const Scene& scene) { return scene.objects.size() > PRISM_FLAT_OBJECTS; }

uint32_t shapeMask(const Scene& scene, bool skipHero) {
  uint32_t mask = 0;
  for (const Object& o : scene.objects)
    if (!(skipHero && o.hero)) mask |= 1u << gpuShapeType(o.type);
  return mask;
}

TraceFeatures traceFeatures(const Scene& scene, bool skipHero, bool shadows) {
  bool specular = false, transmission = false;
  // Every material counts, on an object or not (a viewer edits them, and may give one to an
  // object), but for the probe's rays one that only the hero wears (they never meet the hero).
  std::vector<uint8_t> byHero(scene.materials.size(), 0), byOther(scene.materials.size(), 0);
  for (const Object& o : scene.objects) (o.hero ? byHero : byOther).at(o.material) = 1;
  for (size_t i = 0; i < scene.materials.size(); ++i) {
    const Material& m = scene.materials[i];
    specular = specular || m.hasSpecular();
    const bool unmet = skipHero && byHero[i] && !byOther[i];
    transmission = transmission || (m.transmission > 0.0f && !unmet);
  }
  return {shapeMask(scene, skipHero), sceneReadsSurfaceData(scene), sceneHasCoverage(scene), shadows && !scene.lights.empty(),
          specular, transmission, walksTopLevel(scene), uint32_t(scene.objects.size()), uint32_t(scene.lights.size()),
          uint32_t(scene.materials.size()), skipHero && probeUsesTiles(scene), lightKinds(scene),
          shadows && sceneUsesShadowGrids(scene)};
}

uint32_t lightKinds(const Scene& scene) {
  uint32_t kinds = 0;
  for (const Light& l : scene.lights)
    kinds |= 1u << (l.type == Light::Type::Directional ? PRISM_LIGHT_DIRECTIONAL : l.type == Light::Type::Spot ? PRISM_LIGHT_SPOT : PRISM_LIGHT_POINT);
  return kinds;
}

bool sceneFitsUniformBlocks(const Context& ctx, const TraceFeatures& features) {
  const uint64_t range = ctx.limits().maxUniformBufferRange;
  return features.objectCount > 0 && features.objectCount * sizeof(gpu::GpuObject) <= range &&
         uint64_t(std::max(features.lightCount, 1u)) * sizeof(gpu::GpuLight) <= range &&
         uint64_t(std::max(features.materialCount, 1u)) * sizeof(gpu::GpuMaterial) <= range;
}

SceneGpu::SceneGpu(const Context& ctx, CommandRunner& runner, const Scene& scene, uint32_t probeSize)
    : frame_(createBuffer(ctx, sizeof(gpu::FrameUniforms), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, MemoryUse::Upload)),
      // Also uniform buffers (and the probe's, below): the shading pass and the probe render read
      // them as one where they fit (sceneFitsUniformBlocks), as they read the materials and lights.
      objects_(createBuffer(ctx, arrayBytes<gpu::GpuObject>(scene.objects.size()), kStorage | VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                            MemoryUse::Upload)),
      materials_(createBuffer(ctx, arrayBytes<gpu::GpuMaterial>(scene.materials.size()), kStorage | VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                              MemoryUse::Upload)),
      materialTextures_(createBuffer(ctx, arrayBytes<gpu::GpuMaterialTextures>(scene.materials.size()), kStorage, MemoryUse::Upload)),
      lights_(createBuffer(ctx, arrayBytes<gpu::GpuLight>(scene.lights.size()), kStorage | VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                           MemoryUse::Upload)),
      envSH_(createBuffer(ctx, sizeof(gpu::GpuSH), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, MemoryUse::Upload)),
      probeFrame_(createBuffer(ctx, sizeof(gpu::FrameUniforms), VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT, MemoryUse::Upload)),
      probeObjects_(createBuffer(ctx, arrayBytes<gpu::GpuObject>(scene.objects.size()), kStorage | VK_BUFFER_USAGE_UNIFORM_BUFFER_BIT,
                                 MemoryUse::Upload)),
      vertices_(uploadStorage(ctx, runner, scene.geometry.vertices)),
      triangles_(uploadStorage(ctx, runner, scene.geometry.triangles)),
      indices_(uploadIndexBuffer(ctx, runner, triangleIndices(scene.geometry.triangles))),
      nodes_(uploadStorage(ctx, runner, scene.geometry.nodes)),
      tlas_(createBuffer(ctx, arrayBytes<gpu::GpuBvhNode>(2 * scene.objects.size()), kStorage, MemoryUse::Upload)),
      tlasObjects_(createBuffer(ctx, arrayBytes<uint32_t>(scene.objects.size()), kStorage, MemoryUse::Upload)),
      probeTlas_(createBuffer(ctx, arrayBytes<gpu::GpuBvhNode>(2 * scene.objects.size()), kStorage, MemoryUse::Upload)),
      probeTlasObjects_(createBuffer(ctx, arrayBytes<uint32_t>(scene.objects.size()), kStorage, MemoryUse::Upload)),
      grids_(sceneUsesShadowGrids(scene) ? std::make_optional<ShadowGrids>(scene) : std::nullopt),
      shadowGrids_(createBuffer(ctx, arrayBytes<uint32_t>(grids_ ? grids_->layout().words() : 1), kStorage, MemoryUse::Upload)),
      probeShadowGrids_(createBuffer(ctx, arrayBytes<uint32_t>(grids_ ? grids_->layout().words() : 1), kStorage, MemoryUse::Upload)),
      tiles_(probeUsesTiles(scene) ? std::make_optional<ProbeTiles>(scene, probeSize) : std::nullopt),
      probeTiles_(createBuffer(ctx, arrayBytes<uint32_t>(tiles_ ? tiles_->layout().words() : 1), kStorage, MemoryUse::Upload)),
      env_(loadEnvironment(ctx, runner, scene.environment)),
      textures_(ctx, runner, scene),
      brdf_(ctx, runner) {
  probeObjectData_.resize(scene.objects.size());
  materialData_.resize(scene.materials.size());
  materialTextureData_.resize(scene.materials.size());
  auto* lights = static_cast<gpu::GpuLight*>(lights_.mapped);
  for (size_t i = 0; i < scene.lights.size(); ++i) {
    const Light& l = scene.lights[i];
    const bool dir = l.type == Light::Type::Directional, spot = l.type == Light::Type::Spot;
    const float type = dir ? float(PRISM_LIGHT_DIRECTIONAL) : spot ? float(PRISM_LIGHT_SPOT) : float(PRISM_LIGHT_POINT);
    lights[i] = {glm::vec4(dir ? l.direction : l.position, type),
                 glm::vec4(l.color * l.intensity, spot ? std::cos(l.innerConeAngle) : 0.0f),
                 glm::vec4(glm::normalize(l.direction), spot ? std::cos(l.outerConeAngle) : 0.0f)};
  }
  auto* sh = static_cast<gpu::GpuSH*>(envSH_.mapped);
  for (size_t k = 0; k < 9; ++k) sh->coeffs[k] = glm::vec4(env_.irradianceSH[k] * scene.environment.intensity, 0.0f);
  binds_ = {Bind::buf(PRISM_BIND_ENV_SH, envSH_.buffer), Bind::buf(PRISM_BIND_FRAME, frame_.buffer), Bind::buf(PRISM_BIND_OBJECTS, objects_.buffer),
            Bind::buf(PRISM_BIND_MATERIALS, materials_.buffer), Bind::buf(PRISM_BIND_LIGHTS, lights_.buffer),
            Bind::sampled(PRISM_BIND_ENV, env_.cube.view, env_.sampler),
            Bind::buf(PRISM_BIND_VERTICES, vertices_.buffer), Bind::buf(PRISM_BIND_TRIANGLES, triangles_.buffer),
            Bind::buf(PRISM_BIND_BVH, nodes_.buffer), textures_.bind(true), textures_.bind(false),
            Bind::buf(PRISM_BIND_MATERIAL_TEXTURES, materialTextures_.buffer),
            Bind::sampled(PRISM_BIND_BRDF_LUT, brdf_.image().view, brdf_.sampler()),
            Bind::buf(PRISM_BIND_TLAS, tlas_.buffer), Bind::buf(PRISM_BIND_TLAS_OBJECTS, tlasObjects_.buffer),
            Bind::buf(PRISM_BIND_SHADOW_GRIDS, shadowGrids_.buffer)};
  std::copy(binds_.begin(), binds_.end(), probeBinds_.begin());
  probeBinds_[15] = Bind::buf(PRISM_BIND_SHADOW_GRIDS, probeShadowGrids_.buffer);  // (at the probe's time)
  probeBinds_[16] = Bind::buf(PRISM_BIND_PROBE_TILES, probeTiles_.buffer);
  probeBinds_[1] = Bind::buf(PRISM_BIND_FRAME, probeFrame_.buffer);
  probeBinds_[2] = Bind::buf(PRISM_BIND_OBJECTS, probeObjects_.buffer);
  if (walksTopLevel(scene)) {  // the probe's own top level, at the probe's time
    probeBinds_[13] = Bind::buf(PRISM_BIND_TLAS, probeTlas_.buffer);
    probeBinds_[14] = Bind::buf(PRISM_BIND_TLAS_OBJECTS, probeTlasObjects_.buffer);
  } else {  // one list by shape, written once, for the frame and the probe
    uniforms_.shapeEnds = writeObjectsByShape(scene, tlasObjects_);
  }
}

void SceneGpu::updateProbeState(const Scene& scene, double time) {
  for (size_t i = 0; i < scene.objects.size(); ++i) probeObjectData_[i] = gpuObject(scene.objects[i], time);
  copyTo(probeObjects_, probeObjectData_);
  writeTlas(scene, time, probeTlas_, probeTlasObjects_);
  gpu::FrameUniforms u = uniforms_;
  u.probe = glm::vec4(probePosition(scene, time), u.probe.w);
  if (grids_) grids_->write(scene, time, mappedWords(probeShadowGrids_, grids_->layout().words()));
  if (tiles_) tiles_->write(scene, time, glm::vec3(u.probe), mappedWords(probeTiles_, tiles_->layout().words()));
  u.env.y = float(time);
  u.counts.w = 0u;  // (the probe is never inside what it sees: the hero is left out of it)
  std::memcpy(probeFrame_.mapped, &u, sizeof(u));
  probeUniforms_ = u;
}

void SceneGpu::update(const Scene& scene, double time, const glm::mat4& view, const glm::mat4& proj,
                      const glm::vec3& eye, glm::vec2 image, uint32_t probeSize, uint32_t probeLevels, double probeTime, int inside) {
  // Materials are rewritten each frame too (an interactive viewer edits them; a few hundred bytes).
  for (size_t i = 0; i < scene.materials.size(); ++i) {
    const Material& m = scene.materials[i];
    materialData_[i] = {glm::vec4(m.baseColor, m.alpha), glm::vec4(m.metallic, m.roughness, m.ior, m.transmission),
               glm::vec4(m.emissive, 1.0f),
               glm::vec4(m.thickness, std::min(m.attenuationDistance, 3e38f), m.dispersion, float(uint32_t(m.alphaMode))),
               glm::vec4(m.attenuationColor, m.alphaCutoff), glm::vec4(m.specularColor, m.specular)};
    const auto textures = m.textures();
    for (size_t k = 0; k < textures.size(); ++k) {
      const TextureRef& t = *textures[k];
      const float param = k == PRISM_TEXTURE_NORMAL ? m.normalScale : k == PRISM_TEXTURE_OCCLUSION ? m.occlusionStrength : 1.0f;
      materialTextureData_[i].textures[k] = {
          glm::uvec4(t.image >= 0 ? textures_.layer(t.image, Material::kSrgb[k]) + 1u : 0u, t.texCoord,
                     uint32_t(t.wrapS) | uint32_t(t.wrapT) << 2 | (t.magNearest ? 1u : 0u) << 4 | uint32_t(t.minFilter) << 5,
                     std::bit_cast<uint32_t>(param)),
          glm::vec4(t.transformS, 0.0f), glm::vec4(t.transformT, 0.0f)};
    }
  }
  copyTo(materials_, materialData_);
  copyTo(materialTextures_, materialTextureData_);
  auto* objects = static_cast<gpu::GpuObject*>(objects_.mapped);
  for (size_t i = 0; i < scene.objects.size(); ++i) objects[i] = gpuObject(scene.objects[i], time);
  writeTlas(scene, time, tlas_, tlasObjects_);
  if (grids_) grids_->write(scene, time, mappedWords(shadowGrids_, grids_->layout().words()));
  gpu::FrameUniforms& u = uniforms_;
  u.viewProj = proj * view;
  u.invViewProj = glm::inverse(u.viewProj);
  u.view = view;
  // Local correction: the proxy box (the scene's, else the bounds of what the probe sees) and the
  // extent the distance march covers (the bounds of everything, the probe included).
  u.probe = glm::vec4(probePosition(scene, probeTime), float(probeSize));
  glm::vec3 probe = glm::vec3(u.probe);
  glm::vec3 lo(std::numeric_limits<float>::infinity()), hi(-std::numeric_limits<float>::infinity());
  glm::vec3 allLo = probe, allHi = probe;
  for (const Object& o : scene.objects) {
    auto b = objectBounds(scene, o, time);
    allLo = glm::min(allLo, b[0]);
    allHi = glm::max(allHi, b[1]);
    if (o.hero) continue;
    lo = glm::min(lo, b[0]);
    hi = glm::max(hi, b[1]);
  }
  if (scene.probe.box) {
    lo = (*scene.probe.box)[0];
    hi = (*scene.probe.box)[1];
  }
  bool box = glm::all(glm::lessThan(lo, probe)) && glm::all(glm::lessThan(probe, hi));
  u.boxMin = glm::vec4(box ? lo : glm::vec3(0.0f), box ? 1.0f : 0.0f);
  u.boxMax = glm::vec4(box ? hi : glm::vec3(0.0f), glm::length(allHi - allLo));
  u.eye = glm::vec4(eye, scene.camera.orthographic ? 0.0f : 1.0f);
  u.counts = glm::uvec4(uint32_t(scene.objects.size()), uint32_t(scene.lights.size()), probeLevels, uint32_t(inside + 1));
  u.env = glm::vec4(scene.environment.intensity, float(time), 2.0f / glm::max(image, glm::vec2(1.0f)));
  u.display = glm::vec4(scene.camera.exposure, 0.0f, 0.0f, 0.0f);
  std::memcpy(frame_.mapped, &u, sizeof(u));
}

}  // namespace prism
