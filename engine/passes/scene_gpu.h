// The scene on the GPU: frame uniforms, spheres, materials and lights (host-visible buffers,
// rewritten each frame) and the distant environment (a lat-long image uploaded once).
#pragma once
#include <array>

#include "io/image_io.h"
#include "scene/scene.h"
#include "shared.h"
#include "vk/commands.h"
#include "vk/pipeline.h"
#include "vk/resources.h"

namespace prism {

struct EnvironmentMap {
  Image image;  // RGBA32F lat-long (or 1x1 for a constant colour), shader-read-only
  UniqueSampler sampler;
  glm::vec3 mean{0.0f};  // solid-angle weighted mean radiance (before intensity)
};

// Loads the scene's environment (file through OpenImageIO, or its constant colour).
EnvironmentMap loadEnvironment(const Context& ctx, CommandRunner& runner, const Environment& env);

// Solid-angle weighted mean of a lat-long image (rows weighted by cos latitude).
glm::vec3 latLongMean(const ImageData& img);

class SceneGpu {
 public:
  SceneGpu(const Context& ctx, CommandRunner& runner, const Scene& scene);

  // Writes the state of the scene at `time` (objects animated) with the given camera matrices.
  void update(const Scene& scene, double time, const glm::mat4& viewProj, const glm::vec3& eye, uint32_t probeSize,
              uint32_t probeLevels);

  // The bindings every scene-reading shader uses (frame, spheres, materials, lights, environment).
  std::span<const Bind> binds() const { return binds_; }
  const gpu::FrameUniforms& uniforms() const { return uniforms_; }

 private:
  Buffer frame_, spheres_, materials_, lights_;
  EnvironmentMap env_;
  gpu::FrameUniforms uniforms_{};
  std::array<Bind, 5> binds_;
};

}  // namespace prism
