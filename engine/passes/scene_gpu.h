// The scene on the GPU: frame uniforms and objects (host-visible buffers, rewritten each frame),
// materials and lights (host-visible, written once), every shape's vertices, triangles and BVH
// nodes (device-local, uploaded once) and the distant environment (a mip-mapped cube uploaded once).
#pragma once
#include <array>
#include <optional>
#include <vector>

#include "io/image_io.h"
#include "passes/brdf_table.h"
#include "passes/environment.h"
#include "passes/material_textures.h"
#include "passes/probe_tiles.h"
#include "passes/shadow_grids.h"
#include "passes/trace_features.h"
#include "scene/scene.h"
#include "shared.h"
#include "vk/commands.h"
#include "vk/pipeline.h"
#include "vk/resources.h"

namespace prism {

// The shape type shaders trace an object as (PRISM_OBJECT_*; a torus is its mesh).
uint32_t gpuShapeType(Object::Type type);
// The objects by shape (PRISM_OBJECT_* order), by index within a shape (skipHero: the hero left
// out), and each shape's end in that list (`ends`, as FrameUniforms::shapeEnds).
std::vector<uint32_t> objectsByShape(const Scene& scene, bool skipHero, glm::uvec4& ends);
// The shapes present (bit 1 << PRISM_OBJECT_* each): the trace shaders' specialization constant 1.
uint32_t shapeMask(const Scene& scene, bool skipHero);
// Whether rays walk the top level over the objects (ObjectBvh): more than PRISM_FLAT_OBJECTS of
// them; else each is tested in order (TraceFeatures::topLevel).
bool walksTopLevel(const Scene& scene);
// The features a tracer of the scene meets (skipHero: the probe's, which leaves the hero out);
// shadows only where there are lights to cast them.
TraceFeatures traceFeatures(const Scene& scene, bool skipHero, bool shadows);
// The kinds of light the scene has, bit 1 << PRISM_LIGHT_* each (TraceFeatures::lightKinds; 0: none).
uint32_t lightKinds(const Scene& scene);

// Whether the scene's objects, lights and materials (their counts in `features`) each fit one
// uniform block on this device (maxUniformBufferRange; a scene needs at least one object): the
// shading pass and the probe render then read them as such (shade_uniform.frag,
// probe_render_uniform.comp; PRISM_UNIFORM_OBJECTS in trace.glsl and scene.glsl), as llvmpipe
// reads a storage buffer lane by lane where lanes may be inactive and a uniform block's element
// at an index the lanes share, or at a constant one, once for all (measured: docs/BENCHMARKS.md).
bool sceneFitsUniformBlocks(const Context& ctx, const TraceFeatures& features);

class SceneGpu {
 public:
  // `probeSize`: the probe's faces (texels a side), for its tiles (probe_tiles.h).
  SceneGpu(const Context& ctx, CommandRunner& runner, const Scene& scene, uint32_t probeSize);

  // Writes the state of the scene at `time` (objects animated) with the given camera matrices and
  // image size (pixels); `probeTime` is when the probe being shaded with was captured (where it stood).
  // `inside`: the closed object the camera is in (containingObject), -1 for none.
  void update(const Scene& scene, double time, const glm::mat4& view, const glm::mat4& proj, const glm::vec3& eye,
              glm::vec2 image, uint32_t probeSize, uint32_t probeLevels, double probeTime, int inside = -1);
  // The scene as the probe render sees it, at `time` (a time-sliced probe renders all faces of a
  // cycle at its first frame's time), its tiles' objects included: probeBinds() read it. Call after update().
  void updateProbeState(const Scene& scene, double time);
  std::span<const Bind> probeBinds() const { return probeBinds_; }
  // What the probe render reads that a frame may rewrite (frame/probe_history.h compares them from
  // one render to the next): the objects and uniforms updateProbeState wrote, and the materials
  // with their textures' table that update() wrote (an interactive viewer edits them).
  // (Host copies: the mapped buffers may be write-combined, slow to read.)
  std::span<const gpu::GpuObject> probeObjects() const { return probeObjectData_; }
  const gpu::FrameUniforms& probeUniforms() const { return probeUniforms_; }
  std::span<const gpu::GpuMaterial> materials() const { return materialData_; }
  std::span<const gpu::GpuMaterialTextures> materialTextures() const { return materialTextureData_; }

  // The bindings every scene-reading shader uses (frame, objects, materials, lights, environment,
  // vertices, triangles, BVH nodes, the textures, the BRDF table of the material model).
  std::span<const Bind> binds() const { return binds_; }
  const gpu::FrameUniforms& uniforms() const { return uniforms_; }
  const MaterialTextures& textures() const { return textures_; }
  const EnvironmentMap& environment() const { return env_; }
  // The triangles' vertex indices, three a triangle in the scene's order (relative to the shape's
  // first vertex): the index buffer of the rasterized passes, whose draws take a shape's first
  // vertex as their vertex offset. Indexed, the driver shades a vertex its triangles share once
  // (llvmpipe: a small cache of the last indices) instead of once a triangle.
  VkBuffer indices() const { return indices_.buffer; }

 private:
  // (In the constructor's initialization order.)
  Buffer frame_, objects_, materials_, materialTextures_, lights_, envSH_, probeFrame_, probeObjects_, vertices_, triangles_, indices_, nodes_;
  // The top level over the objects (ObjectBvh) at the frame's time and at the probe's: nodes, object indices.
  Buffer tlas_, tlasObjects_, probeTlas_, probeTlasObjects_;
  // The directional lights' shadow grids (shadow_grids.h; where the scene uses them) at the frame's
  // time and at the probe's.
  std::optional<ShadowGrids> grids_;
  Buffer shadowGrids_, probeShadowGrids_;
  // The probe's tiles' objects (probe_tiles.h; where the scene uses them), rewritten with the probe's state.
  std::optional<ProbeTiles> tiles_;
  Buffer probeTiles_;
  EnvironmentMap env_;
  MaterialTextures textures_;
  BrdfTable brdf_;
  gpu::FrameUniforms uniforms_{}, probeUniforms_{};
  std::vector<gpu::GpuObject> probeObjectData_;
  std::vector<gpu::GpuMaterial> materialData_;
  std::vector<gpu::GpuMaterialTextures> materialTextureData_;
  std::array<Bind, 16> binds_;
  std::array<Bind, 17> probeBinds_;
};

}  // namespace prism
