#include "frame/probe_history.h"

#include <cmath>
#include <cstring>

namespace prism {

namespace {
template <class T>
void append(std::vector<std::byte>& out, const T& value) {
  const auto* p = reinterpret_cast<const std::byte*>(&value);
  out.insert(out.end(), p, p + sizeof(T));
}
template <class T>
void appendAll(std::vector<std::byte>& out, std::span<const T> values) {
  const auto* p = reinterpret_cast<const std::byte*>(values.data());
  out.insert(out.end(), p, p + values.size_bytes());
}
// Bounds within kFar of the origin (and a probe there): every hit is nearer than
// PRISM_MISS_DISTANCE, so a texel's hit distance tells a hit from a miss (probe_render.glsl).
constexpr float kFar = 1e29f;
bool finite(const std::array<glm::vec3, 2>& b) {
  for (int k = 0; k < 3; ++k)
    if (!(std::abs(b[0][k]) < kFar) || !(std::abs(b[1][k]) < kFar) || !(b[0][k] <= b[1][k])) return false;
  return true;
}
}  // namespace

std::optional<std::span<const glm::vec4>> ProbeHistory::changesFor(const Scene& scene, double time, const SceneGpu& gpu) {
  // What every texel depends on: the probe's position and the uniforms its tracers read (the
  // counts, the environment's intensity, the objects by shape), the materials and their textures.
  // The lights and the environment are written once (SceneGpu's constructor).
  const gpu::FrameUniforms& u = gpu.probeUniforms();
  nextKey_.clear();  // (keeps its capacity: no allocation after the first frames)
  append(nextKey_, u.probe);
  append(nextKey_, u.counts);
  append(nextKey_, u.env.x);
  append(nextKey_, u.shapeEnds);
  appendAll(nextKey_, gpu.materials());
  appendAll(nextKey_, gpu.materialTextures());
  const std::span<const gpu::GpuObject> objects = gpu.probeObjects();
  nextBounds_.resize(scene.objects.size());
  bool all = !valid_ || nextKey_ != key_ || objects.size() != objects_.size() || objects.size() != scene.objects.size();
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    nextBounds_[i] = objectBounds(scene, scene.objects[i], time);
    all = all || !finite(nextBounds_[i]);
  }
  spheres_.clear();
  const glm::vec3 probe(u.probe);
  double covered = 0.0;
  all = all || !(glm::length(probe) < kFar);
  for (size_t i = 0; !all && i < objects.size(); ++i) {
    if (std::memcmp(&objects[i], &objects_[i], sizeof(gpu::GpuObject)) == 0) continue;
    const bool hero = objects[i].info.z != 0u, wasHero = objects_[i].info.z != 0u;
    if (hero != wasHero) all = true;
    if (hero && wasHero) continue;  // (the probe's rays and shadow rays leave the hero out)
    if (spheres_.size() == PRISM_PROBE_CHANGES) {
      all = true;
      break;
    }
    // Around its bounds then and now; a little larger than that, for the shader's rounding.
    const glm::vec3 lo = glm::min(bounds_[i][0], nextBounds_[i][0]), hi = glm::max(bounds_[i][1], nextBounds_[i][1]);
    const glm::vec3 centre = 0.5f * (lo + hi);
    const float radius = 0.5f * glm::length(hi - lo);
    spheres_.emplace_back(centre, radius * (1.0f + 1e-4f) + 1e-4f * glm::length(centre - probe) + 1e-6f);
    // The share of the probe's directions the sphere covers, 1 - cos of its half angle over 2.
    const double d = glm::length(centre - probe), r = spheres_.back().w;
    covered += d <= r ? 1.0 : 0.5 * (1.0 - std::sqrt(1.0 - (r / d) * (r / d)));
  }
  // Where what moved covers much of the probe's view (a jump in time, a large object close by),
  // most rows would be rendered again anyway: the whole render is the cheaper.
  all = all || covered > kMostOfTheView;
  std::swap(key_, nextKey_);
  objects_.assign(objects.begin(), objects.end());
  std::swap(bounds_, nextBounds_);
  valid_ = true;
  if (all) return std::nullopt;
  return std::span<const glm::vec4>(spheres_);
}

}  // namespace prism
