// Directional lights' shadow grids (shaders/shared.h, PRISM_BIND_SHADOW_GRIDS): a directional
// light's shadow rays are parallel, so an object can only stop those whose line passes through its
// bounding ball (objectBall); on a plane across the light the ball is a disk, and the ray a point.
// Each cell of a square grid over the disks lists the objects whose disk (a little wider, for the
// rays' float rounding) reaches into it: conservative, so a shadow ray that tests its cell's objects
// finds the nearest hit that testing every object finds. For scenes whose rays walk the top level.
#pragma once
#include <cstdint>
#include <span>
#include <vector>

#include <glm/glm.hpp>

#include "scene/scene.h"

namespace prism {

// Whether the scene's shadow rays from directional lights test their cell's objects: its rays
// walk the top level (walksTopLevel), it has at most PRISM_PROBE_TILE_OBJECTS objects and a
// directional light. (An object without finite bounds is listed in every cell.)
bool sceneUsesShadowGrids(const Scene& scene);

struct ShadowGridLayout {
  uint32_t lights = 0, gridded = 0, entries = 0, wordsPerCell = 0;
  size_t words() const {
    return 4 + entries + size_t(lights) * PRISM_SHADOW_GRID_HEAD + size_t(gridded) * (PRISM_SHADOW_GRID * PRISM_SHADOW_GRID + 1) * wordsPerCell;
  }
};
// A scene's grids: what does not change from frame to frame (the layout, the objects by shape) made
// once; write() fills the buffer at a time, without allocating (its scratch is kept).
class ShadowGrids {
 public:
  explicit ShadowGrids(const Scene& scene);
  const ShadowGridLayout& layout() const { return layout_; }
  // The buffer's words (layout().words() of them) for the scene at `time`.
  void write(const Scene& scene, double time, std::span<uint32_t> out);

 private:
  ShadowGridLayout layout_;
  glm::uvec4 ends_{0u};         // each shape's end in list_
  std::vector<uint32_t> list_;  // every object, by shape
  std::vector<glm::vec4> balls_;  // (scratch: each entry's ball and its radius as the rays see it)
  std::vector<float> radii_;
};

// The cell (column, row) a point projects to on light `light`'s grid, as the shaders find it from
// the head in `words` (-1, -1: off the grid, where only what has no finite bounds can shadow it:
// the cell after the grid's). For the tests.
glm::ivec2 shadowGridCell(std::span<const uint32_t> words, uint32_t light, glm::vec3 p);

}  // namespace prism
