// What a ray-tracing pipeline meets (shaders/shared.h, its specialization constants): the shapes
// (constant 1), per-point surface data (2: textures or vertex colours), coverage (3: materials
// that are not opaque), shadows (4: direct lights cast them), KHR_materials_specular (5),
// transmission (6: a material the rays can meet transmits: the reference's walk through rough
// transparent objects, a traced hit's thin-slab transmission), the top level over
// the objects (7: walked, or every object tested in order); the counts of objects, lights and
// materials (8, 9, 10: the sizes of their uniform blocks, where a shader reads them as such); the
// probe render's tiles (11: its rays test their tile's objects, probe_tiles.h); the kinds of light
// (12: bit 1 << PRISM_LIGHT_* each); the directional lights' shadow grids (13: shadow_grids.h). Code for what a scene
// lacks is left out of the pipeline (and out of the driver's compile).
#pragma once
#include <algorithm>
#include <cstdint>
#include <vector>

#include "shared.h"

namespace prism {

struct TraceFeatures {
  uint32_t shapes = PRISM_SHAPES_ALL;
  bool surfaceData = false;
  bool coverage = false;
  bool shadows = false;
  bool specular = false;  // KHR_materials_specular (5)
  bool transmission = false;  // a material of what the rays meet transmits (6; the probe's leave out the hero)
  bool topLevel = false;      // rays walk the top level over the objects (7; walksTopLevel)
  uint32_t objectCount = 0;   // the scene's objects (8: the size of their uniform block, where a shader reads one)
  uint32_t lightCount = 0;    // its lights (9: the uniform build's loop bound)
  uint32_t materialCount = 0; // its materials (10)
  bool probeTiles = false;    // the probe's rays test their tile's objects (11; probeUsesTiles)
  uint32_t lightKinds = 7u;   // the kinds of light the scene has (12; lightKinds), all three where unknown
  bool shadowGrids = false;   // directional lights' shadow rays test their grid cell's objects (13; sceneUsesShadowGrids)
  // What a shadow ray's hit may let through (14, PRISM_SHADOW_HITS_*): nothing (a shading pass
  // draw whose shadow rays meet nothing that lets light through: PRISM_VARIANT_OPAQUE_CASTERS), what the materials say
  // (coverage and transmission: 3 and 6), or read in any case (for comparison).
  uint32_t shadowHits = PRISM_SHADOW_HITS_BY_MATERIALS;
  // Whether the shadow rays stop at their first hit (as scene.glsl's kSeeThroughShadows folds).
  bool opaqueShadowHits() const {
    return shadows && (shadowHits == PRISM_SHADOW_HITS_OPAQUE || (shadowHits == PRISM_SHADOW_HITS_BY_MATERIALS && !coverage && !transmission));
  }
  std::vector<uint32_t> constants() const {
    return {0u, shapes, surfaceData ? 1u : 0u, coverage ? 1u : 0u, shadows ? 1u : 0u, specular ? 1u : 0u, transmission ? 1u : 0u,
            topLevel ? 1u : 0u, std::max(objectCount, 1u), lightCount, std::max(materialCount, 1u), probeTiles ? 1u : 0u, lightKinds,
            shadowGrids ? 1u : 0u, shadowHits};
  }
};

}  // namespace prism
