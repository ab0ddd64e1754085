// The dynamic probe: a compute pass renders the six faces of the cube's level 0 from the probe
// position, a second pass builds the mip chain one level at a time (all faces per dispatch).
// After recordMips() the cube is ready to sample in fragment shaders.
#pragma once
#include <optional>
#include <span>

#include <glm/glm.hpp>

#include "passes/mip_chain.h"
#include "shared.h"
#include "passes/trace_features.h"
#include "vk/barriers.h"
#include "vk/commands.h"
#include "vk/pipeline.h"
#include "vk/resources.h"

namespace prism {

class ProbePass {
 public:
  // `features`: what the probe's rays may hit (traceFeatures of the scene without the hero), the
  // trace shaders' specialization constants (shared.h), the probe's tiles among them.
  // How the render runs (probe_render.glsl): the rays first, then only the rows of texels with a
  // hit shaded (llvmpipe pays a hit's shading in every SIMD block of lanes, hit or not), or
  // everything in one dispatch (the same image). Auto, as measured (docs/BENCHMARKS.md): two
  // phases where the rays test their tile's objects (probe_tiles.h) or the objects in turn, one
  // where they walk the top level (there the second dispatch's walk again costs more than the
  // misses' shading saves, at 128 objects).
  enum class Phases { Auto, TraceThenShadeHits, OnePass };
  ProbePass(const Context& ctx, uint32_t faceSize, uint32_t levels, const TraceFeatures& features = {},
            Phases phases = Phases::Auto);
  Phases phases() const { return phases_; }  // (Auto resolved)
  bool tiles() const { return tiles_; }       // its rays test their tile's objects (TraceFeatures::probeTiles)
  bool shadowGrids() const { return grids_; } // its shadow rays test their grid cell's (TraceFeatures::shadowGrids)
  bool opaqueShadowHits() const { return opaqueHits_; }  // its shadow rays stop at their first hit (TraceFeatures::opaqueShadowHits)

  // Renders all six faces, discarding the cube's previous contents. With `changed` (spheres: xyz
  // centre, w radius; at most PRISM_PROBE_CHANGES), only the texels whose ray or shadow rays meet
  // one of them are rendered again, the others keep what they hold: for a cube last rendered whole
  // (recordRender) from the same probe position, materials and lights, where the spheres bound
  // every object that moved since then, both where it was and where it is (the caller's promise:
  // ProbeHistory, frame/probe_history.h), the same cube to the bit. Only with TraceThenShadeHits;
  // with OnePass, or before any whole render, every texel is rendered.
  void recordRender(VkCommandBuffer cmd, std::span<const Bind> scene, std::optional<std::span<const glm::vec4>> changed = std::nullopt);
  // Whether recordRender can keep texels (TraceThenShadeHits, and a whole render recorded before).
  bool keepsTexels() const { return phases_ == Phases::TraceThenShadeHits && renderedWhole_; }
  // Renders faces [firstFace, firstFace + faceCount) of level 0 and keeps the others. With
  // `complete` the cube is left ready for recordMips() (this slice ends a cycle); otherwise the
  // slice's faces return to kReadyState (level 0 stays sampleable between slices).
  void recordSlice(VkCommandBuffer cmd, std::span<const Bind> scene, uint32_t firstFace, uint32_t faceCount, bool complete);
  void recordMips(VkCommandBuffer cmd);

  // The rows of texels the last render's second dispatch shaded (with TraceThenShadeHits; a
  // read-back, for tests and reports). 0 with OnePass.
  uint32_t shadedRows(CommandRunner& runner) const;
  uint32_t rows() const;  // the cube's rows of PRISM_PROBE_GROUP texels, all six faces
  const Image& cube() const { return cube_; }
  VkSampler sampler() const { return sampler_; }
  uint32_t faceSize() const { return cube_.desc.width; }
  uint32_t levels() const { return cube_.desc.mipLevels; }
  // The state the cube is left in after recordMips().
  static constexpr ImageState kReadyState{VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT | VK_PIPELINE_STAGE_2_FRAGMENT_SHADER_BIT,
                                         VK_ACCESS_2_SHADER_SAMPLED_READ_BIT, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};

 private:
  const Context& ctx_;
  Image cube_;
  UniqueSampler sampler_;
  Phases phases_;
  bool tiles_, grids_, opaqueHits_;
  Program render_;     // OnePass: everything; else the rays alone (PRISM_PROBE_TRACE)
  Program shadeRows_;  // the rows with a hit (PRISM_PROBE_SHADE_ROWS), with TraceThenShadeHits
  Buffer rows_;        // their list (ProbeRowBlock), with TraceThenShadeHits
  Buffer changes_;     // ProbeChanges: what moved since the last render (host-visible, rewritten per render)
  Program classify_;   // the rows that may show what moved (PRISM_PROBE_CLASSIFY), with TraceThenShadeHits
  bool renderedWhole_ = false;  // the last render of level 0 was recordRender (not a slice)
  MipChain mips_;
  // The render's dispatches over faces [firstFace, firstFace + faceCount), level 0 in the storage layout.
  // `changes`: ProbePush.changes (PRISM_PROBE_ALL_CHANGED: every texel).
  void dispatch(VkCommandBuffer cmd, std::span<const Bind> scene, uint32_t firstFace, uint32_t faceCount,
                uint32_t changes = PRISM_PROBE_ALL_CHANGED);
};

}  // namespace prism
