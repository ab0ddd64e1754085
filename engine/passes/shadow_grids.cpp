#include "passes/shadow_grids.h"

#include <algorithm>
#include <bit>
#include <cmath>

#include "base/error.h"
#include "passes/scene_gpu.h"
#include "shared.h"

namespace prism {

namespace {
bool finite(glm::vec4 b) { return std::isfinite(b.x) && std::isfinite(b.y) && std::isfinite(b.z) && std::isfinite(b.w); }

// Two unit axes across direction d (unit): u, v with u, v, d orthonormal.
void axesAcross(glm::vec3 d, glm::vec3& u, glm::vec3& v) {
  const glm::vec3 other = std::abs(d.x) < 0.9f ? glm::vec3(1.0f, 0.0f, 0.0f) : glm::vec3(0.0f, 1.0f, 0.0f);
  u = glm::normalize(glm::cross(d, other));
  v = glm::cross(d, u);
}
}  // namespace

bool sceneUsesShadowGrids(const Scene& scene) {
  if (!walksTopLevel(scene) || scene.objects.size() > PRISM_PROBE_TILE_OBJECTS) return false;
  return std::any_of(scene.lights.begin(), scene.lights.end(), [](const Light& l) { return l.type == Light::Type::Directional; });
}

ShadowGrids::ShadowGrids(const Scene& scene)
    : list_(objectsByShape(scene, false, ends_)),  // (every object: the hero casts shadows)
      balls_(list_.size()),
      radii_(list_.size()) {
  layout_.lights = uint32_t(scene.lights.size());
  layout_.gridded = uint32_t(std::count_if(scene.lights.begin(), scene.lights.end(), [](const Light& x) { return x.type == Light::Type::Directional; }));
  layout_.entries = uint32_t(list_.size());
  layout_.wordsPerCell = (layout_.entries + 31) / 32;
}

void ShadowGrids::write(const Scene& scene, double time, std::span<uint32_t> out) {
  const ShadowGridLayout& l = layout_;
  if (out.size() < l.words()) throw Error("shadow grids: the buffer holds " + std::to_string(out.size()) + " words, not " + std::to_string(l.words()));
  std::fill(out.begin(), out.begin() + std::ptrdiff_t(l.words()), 0u);
  for (int k = 0; k < 4; ++k) out[k] = ends_[k];
  std::copy(list_.begin(), list_.end(), out.begin() + 4);
  std::vector<glm::vec4>& balls = balls_;
  for (size_t e = 0; e < list_.size(); ++e) balls[e] = objectBall(scene, scene.objects[list_[e]], time);
  uint32_t* heads = out.data() + 4 + l.entries;
  uint32_t* cells = heads + size_t(l.lights) * PRISM_SHADOW_GRID_HEAD;
  const size_t cellWords = (size_t(PRISM_SHADOW_GRID) * PRISM_SHADOW_GRID + 1) * l.wordsPerCell;  // (+ the cell off the grid)
  // The scene's size: what a shadow ray's float test may add to a ball grows with the distance from
  // its origin (on some object) to the ball.
  glm::vec3 lo3(0.0f), hi3(0.0f);
  bool anyFinite = false;
  for (const glm::vec4& b : balls)
    if (finite(b)) {
      lo3 = anyFinite ? glm::min(lo3, glm::vec3(b) - b.w) : glm::vec3(b) - b.w;
      hi3 = anyFinite ? glm::max(hi3, glm::vec3(b) + b.w) : glm::vec3(b) + b.w;
      anyFinite = true;
    }
  const double size = glm::length(glm::dvec3(hi3) - glm::dvec3(lo3)), far = std::max(glm::length(lo3), glm::length(hi3));
  // Each ball as the rays' float test may see it: hitSphere's b^2 - c loses about 1.2e-7 D^2 at a
  // distance D (here with 8x to spare), the GPU projects the ray's origin in float, and its ray
  // direction is the float normalization of the light's.
  std::vector<float>& radii = radii_;
  for (size_t e = 0; e < balls.size(); ++e)
    radii[e] = float(std::sqrt(double(balls[e].w) * balls[e].w * (1.0 + 2e-4) + 1e-6 * size * size) + 1e-6 * (size + far));
  uint32_t grid = 0;
  for (uint32_t k = 0; k < l.lights; ++k) {
    const Light& light = scene.lights[k];
    if (light.type != Light::Type::Directional) continue;
    // The axes across the direction the shaders take (SceneGpu: GpuLight.position.xyz is the
    // light's direction, which the shadow rays go against).
    glm::vec3 u, v;
    axesAcross(-glm::normalize(light.direction), u, v);
    glm::vec2 lo(0.0f), hi(0.0f);
    bool any = false;
    for (size_t e = 0; e < balls.size(); ++e) {
      if (!finite(balls[e])) continue;  // (in the cell off the grid and in every cell, below)
      const glm::vec2 c(glm::dot(glm::vec3(balls[e]), u), glm::dot(glm::vec3(balls[e]), v));
      lo = any ? glm::min(lo, c - radii[e]) : c - radii[e];
      hi = any ? glm::max(hi, c + radii[e]) : c + radii[e];
      any = true;
    }
    const float extent = std::max(std::max(hi.x - lo.x, hi.y - lo.y), 1e-6f);
    lo -= 1e-5f * extent;  // (every widened disk well inside)
    const float scale = float(PRISM_SHADOW_GRID) / (1.00002f * extent);
    uint32_t* head = heads + size_t(k) * PRISM_SHADOW_GRID_HEAD;
    const float words[PRISM_SHADOW_GRID_HEAD] = {u.x, u.y, u.z, lo.x, v.x, v.y, v.z, lo.y, scale, 0.0f, 0.0f, 0.0f};
    for (uint32_t w = 0; w < PRISM_SHADOW_GRID_HEAD; ++w) head[w] = std::bit_cast<uint32_t>(words[w]);
    uint32_t* bits = cells + grid * cellWords;
    head[9] = 1u;                                  // this light has a grid
    head[10] = uint32_t(bits - (out.data() + 4));  // where its cells start (a word index past the shapes' ends)
    for (uint32_t e = 0; e < balls.size(); ++e) {
      const glm::vec2 c(glm::dot(glm::vec3(balls[e]), u), glm::dot(glm::vec3(balls[e]), v));
      const float r = radii[e];
      const bool everywhere = !finite(balls[e]);
      // Off the grid (the cell after the grid's) only what has no finite bounds can shadow a point.
      if (everywhere) bits[size_t(PRISM_SHADOW_GRID) * PRISM_SHADOW_GRID * l.wordsPerCell + e / 32] |= 1u << (e % 32);
      const auto cell = [&](float x, float first, int none) {
        return everywhere ? none : std::clamp(int(std::floor((x - first) * scale)), 0, int(PRISM_SHADOW_GRID) - 1);
      };
      for (int y = cell(c.y - r, lo.y, 0); y <= cell(c.y + r, lo.y, int(PRISM_SHADOW_GRID) - 1); ++y)
        for (int x = cell(c.x - r, lo.x, 0); x <= cell(c.x + r, lo.x, int(PRISM_SHADOW_GRID) - 1); ++x)
          bits[(size_t(y) * PRISM_SHADOW_GRID + x) * l.wordsPerCell + e / 32] |= 1u << (e % 32);
    }
    ++grid;
  }
}

glm::ivec2 shadowGridCell(std::span<const uint32_t> words, uint32_t light, glm::vec3 p) {
  const uint32_t entries = words[3];
  const uint32_t* head = words.data() + 4 + entries + size_t(light) * PRISM_SHADOW_GRID_HEAD;
  auto f = [&](int i) { return std::bit_cast<float>(head[i]); };
  if (head[9] == 0u) return {-1, -1};
  const glm::vec2 q((glm::dot(p, glm::vec3(f(0), f(1), f(2))) - f(3)) * f(8), (glm::dot(p, glm::vec3(f(4), f(5), f(6))) - f(7)) * f(8));
  const glm::ivec2 c(glm::floor(q));
  if (c.x < 0 || c.y < 0 || c.x >= int(PRISM_SHADOW_GRID) || c.y >= int(PRISM_SHADOW_GRID)) return {-1, -1};
  return c;
}

}  // namespace prism
