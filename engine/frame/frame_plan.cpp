#include "frame/frame_plan.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include <glm/glm.hpp>

#include "base/error.h"

namespace prism {

FramePlan framePlan(const Scene& scene, uint32_t levels) {
  FramePlan plan;
  plan.levels.assign(levels, false);
  plan.irradiance = false;
  plan.probe = !scene.objects.empty();
  for (const Object& o : scene.objects) {
    const Material& m = scene.materials.at(o.material);
    float lod = m.roughness * float(levels - 1);
    uint32_t below = std::min(levels - 1, uint32_t(std::floor(lod)));
    plan.levels[below] = true;
    if (float(below) < lod) plan.levels[std::min(levels - 1, below + 1)] = true;
    // A metallic-roughness texture scales both down anywhere between 0 and the factor: every level
    // up to the factor's, and the diffuse part whatever the metallic factor.
    const bool mapped = m.metallicRoughnessTexture.image >= 0;
    if (mapped)
      for (uint32_t l = 0; l <= std::min(levels - 1, uint32_t(std::ceil(lod))); ++l) plan.levels[l] = true;
    // A transmission texture likewise leaves some of the diffuse part anywhere below its factor.
    const bool transmissionMapped = m.transmissionTexture.image >= 0;
    float diffuse = (mapped ? 1.0f : 1.0f - m.metallic) * (transmissionMapped ? 1.0f : 1.0f - m.transmission) *
                    std::max({m.baseColor.r, m.baseColor.g, m.baseColor.b});
    plan.irradiance = plan.irradiance || diffuse > 0.0f;
  }
  return plan;
}

uint32_t autoProbeSize(const Scene& scene, uint32_t width, uint32_t height) {
  const Camera& cam = scene.camera;
  const double halfHeight = 0.5 * double(height) / std::tan(0.5 * glm::radians(double(cam.fovY)));  // pixels per unit at distance 1
  (void)width;
  double finest = M_PI / 2.0 / 16.0;  // radians per texel: at least a 16 face
  for (const Object& o : scene.objects) {
    auto b = objectBounds(scene, o, 0.0);
    glm::dvec3 centre = 0.5 * (glm::dvec3(b[0]) + glm::dvec3(b[1]));
    double radius = o.type == Object::Type::Sphere ? 0.5 * (double(b[1].x) - double(b[0].x))  // exact for a sphere
                                                   : 0.5 * glm::length(glm::dvec3(b[1]) - glm::dvec3(b[0]));
    double distance = std::max(glm::length(centre - glm::dvec3(cam.position)) - radius, 1e-3);
    // Projected radius (orthographic: the same at any distance).
    double pixels = std::max(cam.orthographic ? radius * 0.5 * double(height) / double(cam.ymag) : radius * halfHeight / distance, 1.0);
    const Material& m = scene.materials.at(o.material);
    double blur = 0.5 * double(m.roughness) * double(m.roughness);
    finest = std::min(finest, std::max(2.0 / pixels, blur));
  }
  uint32_t n = 16;
  while (n < 512 && M_PI / 2.0 / n > finest) n *= 2;
  return n;
}

FilterPlan filterPlan(uint32_t brightTexels, const PrefilterPass& prefilter, uint32_t sourceSize) {
  FilterPlan plan;
  bool filtered = false;  // some level above the mirror is computed
  for (uint32_t level = 1; level < prefilter.levels(); ++level) filtered = filtered || prefilter.computes(level);
  const bool quadrature = prefilter.settings().method == PrefilterMethod::Quadrature;
  plan.moments = filtered && quadrature;
  plan.split = filtered && !quadrature && brightTexels != 0;
  // (The split writes the mirror level at texel centres only.)
  plan.mirrorInSplit = plan.split && sourceSize == prefilter.settings().size && prefilter.computes(0) &&
                       prefilter.settings().grid == PRISM_GRID_CENTRES;
  return plan;
}

void recordFilter(VkCommandBuffer cmd, const FilterPlan& plan, BrightSplitPass* split, PrefilterPass& prefilter,
                  const Image& source, VkSampler sampler, const CubeMoments* moments) {
  if (plan.split && !split) throw Error("recordFilter: the plan has a bright split but no split pass was given");
  if (plan.moments && !moments) throw Error("recordFilter: the plan reads the source's moments but none were given");
  if (plan.moments) moments->record(cmd);
  std::optional<BrightSplit> out;
  if (plan.split) {
    const MirrorTarget mirror = prefilter.mirrorTarget();
    split->record(cmd, source, plan.mirrorInSplit ? &mirror : nullptr);
    out = split->output();
  }
  for (uint32_t level = plan.firstLevel(); level < prefilter.levels(); ++level)
    if (prefilter.computes(level))
      prefilter.recordLevels(cmd, source, sampler, level, 1, out ? &*out : nullptr, plan.moments ? moments : nullptr);
}

}  // namespace prism
