// The probe's tiles (shaders/shared.h, PRISM_BIND_PROBE_TILES): which objects each tile of the
// probe's cube faces may see. Every ray of the probe render leaves from the probe, so the objects a
// ray can hit are those whose bounding balls (objectBall) it passes through, and those lie in the
// cone the ball subtends at the probe: a tile lists an object where that cone's bounding rectangle
// on the tile's face reaches a texel centre of the tile. Conservative (an object a ray of the tile
// hits is always listed), so the probe render finds the same nearest hit as with every object.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "scene/scene.h"

namespace prism {

// Whether the probe render of this scene tests its tiles' objects (at least one object besides the
// hero, at most PRISM_PROBE_TILE_OBJECTS of them); otherwise it walks the top level or the list.
bool probeUsesTiles(const Scene& scene);

// The layout for an n² probe: tiles a face side (PRISM_PROBE_TILE_SIDE texels each), words a tile,
// and the buffer's length in uint words.
struct ProbeTileLayout {
  uint32_t tileSide = 0, tilesPerSide = 0, entries = 0, wordsPerTile = 0;
  size_t words() const { return 4 + entries + size_t(6) * tilesPerSide * tilesPerSide * wordsPerTile; }
};

// Where a ball (xyz centre, w radius; world space) seen from `probe` lies on face `face` of an n²
// cube: the texels whose centre rays may pass through it, as a range of columns and of rows (both
// inclusive, a texel to spare each side; empty where first > last). Exposed for the tests.
struct TexelRect {
  int x0 = 1, x1 = 0, y0 = 1, y1 = 0;
  bool empty() const { return x0 > x1 || y0 > y1; }
};
TexelRect ballTexels(glm::vec4 ball, glm::vec3 probe, uint32_t face, uint32_t faceSize);

// The tiles of a scene's n² probe: what does not change from frame to frame (the layout, the
// objects by shape) made once; write() fills the buffer at a time, allocating nothing.
class ProbeTiles {
 public:
  ProbeTiles(const Scene& scene, uint32_t faceSize);
  const ProbeTileLayout& layout() const { return layout_; }
  // The buffer's words (layout().words() of them) for the scene at `time`, the probe at `probe`.
  void write(const Scene& scene, double time, glm::vec3 probe, std::span<uint32_t> out) const;

 private:
  uint32_t faceSize_;
  ProbeTileLayout layout_;
  glm::uvec4 ends_{0u};         // each shape's end in list_
  std::vector<uint32_t> list_;  // the objects the probe sees, by shape
};

}  // namespace prism
