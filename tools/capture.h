// Headless capture: N frames at a fixed time step, per-pass timings, the last frame written out.
#pragma once
#include <filesystem>
#include <optional>
#include <string>

#include "frame/renderer.h"
#include "io/image_compare.h"
#include "tools/scene_input.h"

namespace prism {

struct CaptureOptions {
  SceneInput scene;  // a JSON scene, or a glTF file with its environment and probe position
  std::filesystem::path out;  // .png (tone-mapped) or .exr (linear HDR)
  std::filesystem::path dumpProbe;
  std::filesystem::path profile;  // optional: per-frame, per-pass timings as a Chrome trace (.json)  // optional: the last frame's prefiltered probe as an OpenEXR cube
  uint32_t frames = 1;
  double timeStep = 1.0 / 60.0;  // frame i is rendered at time i * timeStep
  RenderSettings render;
  bool validate = false;  // validation + synchronization validation; any error fails the capture
  std::string device;
  std::optional<TimingClock> clock;
  // Also render the reference (ray traced, no probe) of the last frame and report the image error
  // of the capture against it; `referenceOut` optionally keeps the reference image.
  bool compareReference = false;
  std::filesystem::path referenceOut;
  // The tone map fused into the shading pass where the capture reads nothing but the display image:
  // a PNG output, no --compare-reference (it compares HDR), no BLEND material (fusesTonemap).
  // false: the tone-mapping pass, always (--tonemap pass). Sets render.fuseTonemap.
  bool fuseTonemap = true;
};

struct CaptureReport {
  std::string device;
  TimingClock clock = TimingClock::Timestamps;
  std::string clockCheck;  // what checkClocks measured (why this clock)
  std::string shadows;     // how the shading pass shadowed direct lights (describeShadows)
  std::string tonemap;     // where the tone map ran, and why (describeTonemap)
  std::string sky;         // on how many frames the sky was copied in (describeSky)
  std::string filter;      // how the sharp levels are filtered (describeFilter)
  std::string objects;     // how many objects the last frame drew, and left out outside the view
  std::string probe;       // what the last probe render rendered again (Renderer::probeChangedObjects, ProbePass::shadedRows)
  uint32_t frames = 0, timedFrames = 0;
  std::vector<PassTiming> medianPasses;  // median over the timed frames (the first is warm-up)
  double medianCpuFrameMs = 0.0;
  uint32_t validationErrors = 0;
  std::optional<ImageError> errorVsReference;  // with compareReference (linear RMSE; SSIM of the display images)
  std::optional<ImageError> heroErrorVsReference;  // the same on the hero's pixels (where the reference sees it)
  double referenceMs = 0.0;                    // the reference render's time (second frame, fenced)
  // The reference's own noise: the linear RMSE between its two runs (independent seeds) over sqrt(2),
  // the standard error of the image compared with.
  double referenceNoise = 0.0, heroReferenceNoise = 0.0;  // (the hero's: on its pixels)
  // The reference's dispatches for its gather rays (Renderer::referenceSlices; 0: no reference).
  uint32_t referenceSlices = 0;
};

// Where the capture's tone map runs, in words: fused into the shading pass, or its own pass and why.
std::string describeTonemap(const Scene& scene, const CaptureOptions& options, const Renderer& renderer);
// Where the shading pass's sky came from over a capture's `frames` frames (ShadingOptions::keepStillSky), in words.
std::string describeSky(const Renderer& renderer, uint32_t frames);
// How the sharp prefiltered levels are filtered: whole every frame, or a slice of their faces a frame (Renderer::filterSlices).
std::string describeFilter(const Renderer& renderer);
// What the last probe render shaded: its rows with a hit, all of them or those that what moved may change.
std::string describeProbeRender(Renderer& renderer);
// How a renderer's shading pass shadows the scene's lights, in words (with Auto, why).
std::string describeShadows(const Scene& scene, const RenderSettings& requested, const Renderer& renderer);

// Throws prism::Error with a message for the user; writes nothing on failure.
CaptureReport runCapture(const CaptureOptions& options);
std::string formatReport(const CaptureReport& report);

// Shading options by name (--fresnel exact|schlick, --mode mix|reflection|refraction, --correction
// none|box|march|trace, --lookup cube|spheremap), dispersion and shadows on or off; throws prism::Error
// naming the option.
ShadingOptions parseShadingOptions(const std::string& fresnel, const std::string& mode, const std::string& correction,
                                   const std::string& lookup, bool dispersion, bool shadows = true,
                                   const std::string& shadowTechnique = "auto");

}  // namespace prism
