// What runs each frame, in order: scene upload -> probe render (compute) -> probe mip chain
// (compute) -> bright split (compute) -> prefilter, one dispatch per level (compute) -> irradiance
// SH (compute) -> shading (graphics) -> tone mapping (compute). Owns the passes and times them.
#pragma once
#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "base/host_image.h"
#include "frame/frame_plan.h"
#include "frame/probe_history.h"
#include "passes/bright_split_pass.h"
#include "passes/irradiance_pass.h"
#include "passes/prefilter_pass.h"
#include "passes/probe_pass.h"
#include "passes/reference_pass.h"
#include "passes/scene_gpu.h"
#include "passes/shade_pass.h"
#include "passes/shadow_map_pass.h"
#include "passes/sphere_map_pass.h"
#include "passes/tonemap_pass.h"
#include "vk/commands.h"

namespace prism {

// Which clock per-pass times come from.
enum class TimingClock {
  // GPU timestamp queries around each pass, one submission per frame.
  Timestamps,
  // Each pass submitted alone and waited for; the host's steady clock around submit-and-wait
  // (includes one submit: docs/BENCHMARKS.md gives its cost on lavapipe). Right on lavapipe, whose compute timestamps
  // stop measuring work once any render pass has run on the queue.
  Fenced,
};
const char* clockName(TimingClock clock);
// Timestamps where they measure compute work after a render pass (checkClocks, frame/clock_check.h),
// else fenced (lavapipe).
TimingClock defaultClock(const Context& ctx);

struct PassTiming {
  std::string name;
  double ms = 0.0;       // from the frame's clock
  double gpuMs = 0.0;    // from timestamps (also recorded under the fenced clock, for comparison)
  double startMs = 0.0;  // when it started on the frame's clock (host steady clock or GPU timestamps), ms
  bool skipped = false;  // not run this frame (the probe was still valid)
  uint32_t runs = 1;     // in a capture report: on how many of the timed frames it ran
};

struct FrameTiming {
  TimingClock clock = TimingClock::Timestamps;
  std::vector<PassTiming> passes;
  double cpuStartMs = 0.0;  // host steady clock at the frame's start, ms
  double cpuFrameMs = 0.0;  // host time for the whole frame: update, record, submit, wait
};

struct RenderSettings {
  uint32_t width = 1280, height = 720;
  PrefilterMethod method = PrefilterMethod::Importance;
  uint32_t samples = PrefilterSettings{}.samples;  // importance samples per texel at level 1
  float sampleGrowth = PrefilterSettings{}.sampleGrowth;  // per level
  // Level 1's own count (PrefilterSettings::firstLevelSamples; 0: samples). Level 1 is the sharpest
  // filtered level: its lobe leaves little noise, and it has the most texels, so it costs the
  // most; 24 samples keep it under the rougher levels' error (docs/BENCHMARKS.md, "The first
  // level's own sample count").
  uint32_t firstLevelSamples = 24;
  // Integrated exactly, the rest sampled (PrefilterSettings: 0 off, kBrightAuto scaled with the probe)
  uint32_t brightTexels = kBrightAuto;
  // The list's entries: blocks of this many texels a side (BrightSplitPass; kBrightBlockAuto: 1 up
  // to a 128^2 probe, 2 at 256^2, so that the list, which every filtered texel reads, stays the
  // size it has at 128^2: docs/BENCHMARKS.md, "The bright list in blocks").
  uint32_t brightBlock = kBrightBlockAuto;
  uint32_t levels = 0;    // prefiltered levels; 0: the scene's probe.levels (whose 0 is the whole chain)
  bool everything = false;  // run every pass and level whatever the scene needs (for comparison)
  ShadingOptions shading;   // can also be changed between frames (setShading), but for shadows
  // Render the reference instead (ReferencePass: ray traced, no probe), then tone map it.
  bool reference = false;
  // Rays per strategy where a reference path is gathered (three: GGX, cosine, the environment):
  // at the default the dynamic demo's display RMSE against eight more runs is 0.004
  // (tests/gpu/test_reference_sampling.cpp).
  uint32_t referenceSamples = 320;
  // The reference's dispatches for its gather rays, to start with (each a share of every
  // strategy's rays; it takes more where one runs out of the device's loop budget: ReferencePass).
  uint32_t referenceSlices = 1;
  // The tone map fused into the shading pass (ShadePass::Target::Display), where the scene allows it
  // (fusesTonemap): the frame writes its display image only, with one pass less; readHdr() then
  // throws. For a caller that reads nothing but the display image (a PNG capture, a window).
  bool fuseTonemap = false;
  // The probe render's rays first, then only its rows of texels with a hit shaded, or everything in
  // one dispatch (ProbePass::Phases; the same image; Auto: as measured).
  ProbePass::Phases probePhases = ProbePass::Phases::Auto;
  // The probe's rays test only the objects their tile of the face may see (probe_tiles.h; the same
  // image), where the scene has few enough objects (probeUsesTiles); off: the top level or the list.
  bool probeTiles = true;
  // The probe render renders again only the texels whose ray or shadow rays meet something that
  // moved since its last render (ProbeHistory; the rays-first phases: ProbePass::recordRender), the
  // others keep what they hold (the same cube to the bit), and a frame where nothing moved neither
  // renders nor filters the probe (where its last update filtered every level whole; not with
  // `everything`); off: every texel every frame.
  bool probeKeepsTexels = true;
  // The sharp levels' faces filtered over this many frames (ProbeSettings::filterSlices: 1, 2, 3
  // or 6); 0: the scene's.
  uint32_t filterSlices = 0;
};

// The first object whose material is BLEND (-1: none): "over" in linear radiance, which needs the
// HDR target, so the tone map cannot be fused into the shading pass.
int firstBlendedObject(const Scene& scene);
// Whether a renderer of `settings` fuses the tone map into the shading pass: asked for, not the
// reference, and nothing in the scene blended (firstBlendedObject).
bool fusesTonemap(const Scene& scene, const RenderSettings& settings);

class Renderer {
 public:
  Renderer(const Context& ctx, const Scene& scene, const RenderSettings& settings);

  FrameTiming renderFrame(double time, TimingClock clock);

  // Takes effect from the next frame (a shading variant not used before is compiled then).
  // Shadows are fixed when the renderer is made (the probe render's and the reference's pipelines
  // are specialized on them, the shadow maps made for them): a change of `shadows`, of the shadow
  // technique or of the map size here throws prism::Error; make a new renderer.
  void setShading(const ShadingOptions& shading);
  const RenderSettings& settings() const { return settings_; }
  // The tone-mapped RGBA8 image (sRGB-encoded values) of the last frame, in displayState() (a
  // presenter copies it out and must leave it in that state): the tone-mapping pass's, or the
  // shading pass's where the tone map is fused into it.
  const Image& display() const { return tonemap_ ? tonemap_->ldr() : shade_.output(); }
  ImageState displayState() const { return tonemap_ ? TonemapPass::kLdrReadyState : shade_.readyState(); }
  bool fusedTonemap() const { return !tonemap_; }

  ImageData readDisplay();  // tone-mapped, sRGB-encoded RGBA8 as float
  ImageData readHdr();      // linear radiance (prism::Error where the tone map is fused: there is none)
  // Rendering the reference: the dispatches its gather rays took (ReferencePass::slices; more than
  // one where a single one ran out of the device's loop budget); 0 otherwise.
  uint32_t referenceSlices() const { return reference_ ? reference_->slices() : 0u; }
  // After the frames: prism::Error where the prefilter's invocations ran out of the device's loop
  // budget in some frame (PrefilterPass::invocationsOutOfBudget: their texels are wrong). The
  // reference renders such a frame again in more slices instead.
  void checkLoopBudgets();
  const ProbePass& probe() const { return probe_; }
  // The last probe render (of the last frame that rendered the probe): how many moved objects it
  // rendered again around (ProbeHistory), or -1 where it rendered every texel (the first, a slice,
  // the probe or a material changed, the option off).
  int probeChangedObjects() const { return lastRenderMoved_; }
  // The frames on which the probe was neither rendered nor filtered because nothing it depends on
  // had changed since its last update (with probeKeepsTexels: ProbeHistory found nothing).
  uint32_t keptProbes() const { return keptProbes_; }
  // The rows of texels the last probe render shaded (ProbePass::shadedRows: a read-back), of ProbePass::rows().
  uint32_t probeShadedRows() { return probe_.shadedRows(runner_); }
  // How many of the last frame's shading-pass draws stop their shadow rays at the first hit, and
  // whether the probe render's shadow rays do (ShadingOptions::opaqueShadowHits).
  uint32_t opaqueCasterDraws() const { return shade_.opaqueCasterDraws(); }
  // How many of the last frame's objects the shading pass left undrawn, outside the view.
  uint32_t culledObjects() const { return shade_.culledObjects(); }
  // How many of the last frame's spheres the shading pass drew as their outline's octagon.
  uint32_t silhouetteSpheres() const { return shade_.silhouetteSpheres(); }
  // The shading pass's still-camera sky (ShadingOptions::keepStillSky): the frames that filled it and started from it.
  const SkyCache& skyCache() const { return shade_.skyCache(); }
  bool probeStopsShadowRaysAtTheirFirstHit() const { return probe_.opaqueShadowHits(); }
  // Whether the scene's materials (edited since this renderer was made: a viewer's) now have
  // coverage or transmission where its ray tracers were specialized without them, or none where
  // they were with (TraceFeatures' constants 3 and 6): then it must be made anew.
  bool tracersOutdatedByMaterials() const;
  // Whether the renderers of its frames so far traced shadow rays through the directional lights'
  // grids (shadow_grids.h): the probe render and the shading pass, or the reference.
  bool tracedShadowGrids() const { return reference_ ? reference_->shadowGrids() : probe_.shadowGrids() && shade_.tracesShadowGrids(); }
  uint64_t textureBytes() const { return sceneGpu_.textures().bytes(); }  // the materials' textures, all mips
  uint64_t shadowMapBytes() const { return shadowMaps_ ? shadowMaps_->bytes() : 0; }  // 0 without shadow maps
  const PrefilterPass& prefilter() const { return prefilter_; }
  const IrradiancePass& irradiance() const { return irradiance_; }
  const FramePlan& plan() const { return plan_; }
  const FilterPlan& filter() const { return filter_; }
  uint32_t probeSize() const { return probeSize_; }
  // Over how many frames the sharp levels' faces are filtered (RenderSettings::filterSlices, else
  // the scene's; 1 but where the probe is updated every frame), and whether `level` is one of them.
  uint32_t filterSlices() const;
  bool slicedLevel(uint32_t level) const { return level >= 1 && (probeSize_ >> level) >= kSlicedLevelFace; }

 private:
  struct Step {
    std::string name;
    VkPipelineStageFlags2 stage;  // where the pass's work ends (for its end timestamp)
    std::function<void(VkCommandBuffer)> record;
    // Probe work: Render (the probe render, or this frame's slice of it) and Filter (mips,
    // prefilter, irradiance: run when a probe update completes) are skipped on other frames.
    enum class Group { Always, Render, Filter } group = Group::Always;
    bool (*enabled)(const RenderSettings&) = nullptr;  // skipped on frames where this says no
  };
  // What the probe sees at `time` (the probe position and every object but the hero), to tell
  // whether an OnChange probe must be updated.
  void probeInputs(double time, std::vector<float>& out) const;
  std::vector<Step> makeSteps();
  // What this frame does of the probe (update policy, OnChange inputs, the time-sliced cycle).
  struct ProbeWork {
    bool render = false, filter = false;
    uint32_t firstFace = 0, faceCount = 6;
    double captureTime = 0.0;  // the scene time the probe being rendered shows
    FaceRange slicedFaces;     // the faces of the sharp levels (slicedLevel) filtered this frame
  };
  ProbeWork planProbe(double time);
  bool runs(const Step& step) const;
  Step shadeStep();
  Step shadowMapStep();
  Step tonemapStep();
  static uint32_t chainLength(const Scene& scene, const RenderSettings& settings, uint32_t probeSize);

  const Context& ctx_;
  const Scene& scene_;
  // What the materials said when the tracers were made: coverage and transmission, as the probe's
  // rays (the hero left out) and as every other's see them (tracersOutdatedByMaterials).
  std::array<bool, 4> tracedMaterials_;
  RenderSettings settings_;
  uint32_t probeSize_;  // the scene's, or what autoProbeSize derives
  CommandRunner runner_;
  SceneGpu sceneGpu_;
  ProbePass probe_;
  FramePlan plan_;
  PrefilterPass prefilter_;
  FilterPlan filter_;
  std::optional<BrightSplitPass> split_;  // when filter_.split
  std::optional<CubeMoments> moments_;    // when filter_.moments (the quadrature method): the probe's cells
  IrradiancePass irradiance_;
  SphereMapPass sphereMap_;
  ShadePass shade_;
  std::optional<ShadowMapPass> shadowMaps_;  // when the shading pass's shadows come from maps
  std::optional<ReferencePass> reference_;
  std::optional<TonemapPass> tonemap_;  // unless the tone map is fused into the shading pass
  std::vector<Step> steps_;
  TimestampQueries queries_;
  double time_ = 0.0;
  int inside_ = -1;  // the closed object the camera is inside this frame (containingObject), -1 none
  uint32_t referenceRuns_ = 0;  // the reference's seed: each frame an independent run
  std::vector<double> wall_, wallStart_;  // per-pass host times of the frame being timed
  std::vector<uint64_t> ticks_;           // its timestamp read-back
  std::vector<float> probeInputs_, lastProbeInputs_;
  ProbeHistory probeHistory_;  // what moved since the probe's last whole render
  std::optional<std::span<const glm::vec4>> probeChanges_;  // this frame's (nullopt: every texel)
  bool lastUpdateWhole_ = false;  // the last probe update rendered all faces and filtered every level whole
  uint32_t keptProbes_ = 0;       // keptProbes()
  int lastRenderMoved_ = -1;      // probeChangedObjects()
  bool probeValid_ = false;
  ProbeWork work_;               // this frame's
  uint32_t slice_ = 0;           // TimeSliced: the next slice of the cycle
  uint32_t filterSlice_ = 0;     // filterSlices: the sharp levels' next slice of faces
  double cycleTime_ = 0.0;       // TimeSliced: the time the cycle in progress renders
  double publishedTime_ = 0.0;   // when the probe being shaded with was captured
};

}  // namespace prism
