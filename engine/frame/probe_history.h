// What moved in the probe's view since its last whole render, so that the probe render renders
// again only the texels that may show it (ProbePass::recordRender with `changed`): each frame
// compares what the probe render reads (SceneGpu's probe state, materials and uniforms) with what
// it read at the last render. A texel depends on the probe's position, the materials, the lights
// and the environment (any change there: every texel), and on the objects its ray and its shadow
// rays meet; an object that moved is given as a sphere around its bounds then and now.
#pragma once
#include <array>
#include <cstddef>
#include <optional>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "passes/scene_gpu.h"
#include "scene/scene.h"

namespace prism {

class ProbeHistory {
 public:
  // For a whole render of `scene` at `time`, whose probe state `gpu` holds (updateProbeState
  // called): the spheres bounding what changed since the last render given to this history (at most
  // PRISM_PROBE_CHANGES), or nullopt where every texel must be rendered (the first render, after
  // forget(), the probe, a material, the environment's intensity or the objects' count changed, an
  // object's bounds are not finite (or reach 1e29), more objects moved than there are spheres, or
  // the spheres cover more than kMostOfTheView of the probe's directions: a whole render then costs
  // less). Remembers this render's state for the next. The span stays valid until the next call.
  std::optional<std::span<const glm::vec4>> changesFor(const Scene& scene, double time, const SceneGpu& gpu);
  // The probe was rendered some other way (a slice of its faces): the next render renders everything.
  void forget() { valid_ = false; }
  static constexpr double kMostOfTheView = 0.25;

 private:
  bool valid_ = false;
  std::vector<std::byte> key_, nextKey_;  // what every texel depends on
  std::vector<gpu::GpuObject> objects_;   // each object as the last render read it
  std::vector<std::array<glm::vec3, 2>> bounds_, nextBounds_;  // and its bounds then (objectBounds)
  std::vector<glm::vec4> spheres_;
};

}  // namespace prism
