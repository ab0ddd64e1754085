#include "passes/probe_tiles.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "base/error.h"
#include "cube_map.h"
#include "passes/scene_gpu.h"
#include "shared.h"

namespace prism {

namespace {
uint32_t seenCount(const Scene& scene) {
  return uint32_t(std::count_if(scene.objects.begin(), scene.objects.end(), [](const Object& o) { return !o.hero; }));
}

// The range [lo, hi] of x / z over the directions (z > 0) of the rays from the origin that pass
// through the disk of radius r about (x, z): the tangents' slopes (infinite where the disk reaches
// z = 0, both where it holds the origin); none (lo > hi) where it lies behind.
void slopeRange(double x, double z, double r, double& lo, double& hi) {
  constexpr double kInf = std::numeric_limits<double>::infinity(), kQuarter = std::numbers::pi / 2;
  const double d = std::hypot(x, z);
  if (d <= r) {
    lo = -kInf;
    hi = kInf;
    return;
  }
  const double centre = std::atan2(x, z), spread = std::asin(r / d);
  const double a = centre - spread, b = centre + spread;
  if (b <= -kQuarter || a >= kQuarter) {
    lo = 1.0;
    hi = -1.0;
    return;
  }
  lo = a <= -kQuarter ? -kInf : std::tan(a);
  hi = b >= kQuarter ? kInf : std::tan(b);
}

// The texels (inclusive) whose centres' sc = 2 (i + 0.5) / n - 1 lie in [lo, hi], a texel to spare
// on each side (the GPU's rays are float: a grazing ray's rounding may find the ball a little wider).
void texelRange(double lo, double hi, uint32_t n, int& first, int& last) {
  if (lo > hi) {
    first = 1;
    last = 0;
    return;
  }
  const double f = std::ceil((lo + 1.0) * 0.5 * n - 0.5) - 1.0, l = std::floor((hi + 1.0) * 0.5 * n - 0.5) + 1.0;
  first = int(std::clamp(f, 0.0, double(n) - 1.0));
  last = int(std::clamp(l, 0.0, double(n) - 1.0));
  if (f > double(n) - 1.0 || l < 0.0) {
    first = 1;
    last = 0;
  }
}
}  // namespace

bool probeUsesTiles(const Scene& scene) {
  const uint32_t seen = seenCount(scene);
  return seen > 0 && seen <= PRISM_PROBE_TILE_OBJECTS;
}

ProbeTiles::ProbeTiles(const Scene& scene, uint32_t faceSize) : faceSize_(faceSize), list_(objectsByShape(scene, true, ends_)) {
  layout_.tileSide = PRISM_PROBE_TILE_SIDE(faceSize);
  layout_.tilesPerSide = (faceSize + layout_.tileSide - 1) / layout_.tileSide;
  layout_.entries = uint32_t(list_.size());
  layout_.wordsPerTile = (layout_.entries + 31) / 32;
}

TexelRect ballTexels(glm::vec4 ball, glm::vec3 probe, uint32_t face, uint32_t faceSize) {
  // The face's axes (cubeDirection is affine in sc, tc: M + sc S + tc T).
  const glm::dvec3 m(gpu::cubeDirection(face, glm::vec2(0.5f)));
  const glm::dvec3 s = glm::dvec3(gpu::cubeDirection(face, glm::vec2(1.0f, 0.5f))) - m;
  const glm::dvec3 t = glm::dvec3(gpu::cubeDirection(face, glm::vec2(0.5f, 1.0f))) - m;
  const glm::dvec3 c = glm::dvec3(glm::vec3(ball)) - glm::dvec3(probe);
  // Wider than the ball by what the rays' float intersection may add: hitSphere's b^2 - c loses
  // about 1.2e-7 D^2 at a distance D, so a grazing ray may hit up to sqrt(r^2 + 1.2e-7 D^2) from
  // the centre (here with 8x to spare), and the other shapes' boxes hold them with room.
  const double r = std::sqrt(double(ball.w) * ball.w * (1.0 + 2e-4) + 1e-6 * glm::dot(c, c)) + 1e-6 * glm::length(c);
  double sLo, sHi, tLo, tHi;
  slopeRange(glm::dot(c, s), glm::dot(c, m), r, sLo, sHi);
  slopeRange(glm::dot(c, t), glm::dot(c, m), r, tLo, tHi);
  TexelRect rect;
  texelRange(sLo, sHi, faceSize, rect.x0, rect.x1);
  texelRange(tLo, tHi, faceSize, rect.y0, rect.y1);
  return rect;
}

void ProbeTiles::write(const Scene& scene, double time, glm::vec3 probe, std::span<uint32_t> out) const {
  const ProbeTileLayout& l = layout_;
  const uint32_t faceSize = faceSize_;
  const std::vector<uint32_t>& list = list_;
  if (out.size() < l.words()) throw Error("probe tiles: the buffer holds " + std::to_string(out.size()) + " words, not " + std::to_string(l.words()));
  std::fill(out.begin(), out.begin() + std::ptrdiff_t(l.words()), 0u);
  for (int k = 0; k < 4; ++k) out[k] = ends_[k];
  std::copy(list.begin(), list.end(), out.begin() + 4);
  uint32_t* tiles = out.data() + 4 + l.entries;
  for (uint32_t k = 0; k < list.size(); ++k) {
    const glm::vec4 ball = objectBall(scene, scene.objects[list[k]], time);
    const bool finite = std::isfinite(ball.x) && std::isfinite(ball.y) && std::isfinite(ball.z) && std::isfinite(ball.w);  // (else every tile lists it)
    for (uint32_t face = 0; face < 6; ++face) {
      const TexelRect rect = finite ? ballTexels(ball, probe, face, faceSize) : TexelRect{0, int(faceSize) - 1, 0, int(faceSize) - 1};
      if (rect.empty()) continue;
      for (uint32_t ty = uint32_t(rect.y0) / l.tileSide; ty <= uint32_t(rect.y1) / l.tileSide; ++ty)
        for (uint32_t tx = uint32_t(rect.x0) / l.tileSide; tx <= uint32_t(rect.x1) / l.tileSide; ++tx)
          tiles[((size_t(face) * l.tilesPerSide + ty) * l.tilesPerSide + tx) * l.wordsPerTile + k / 32] |= 1u << (k % 32);
    }
  }
}

}  // namespace prism
