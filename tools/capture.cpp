#include "tools/capture.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <iomanip>
#include <sstream>

#include "base/atomic_file.h"
#include "base/stats.h"
#include "frame/clock_check.h"
#include "frame/probe_file.h"
#include "frame/profile.h"
#include "io/paths.h"
#include "tools/bake.h"
#include "vk/check.h"

namespace prism {

CaptureReport runCapture(const CaptureOptions& options) {
  if (options.frames == 0) throw Error("--frames must be at least 1");
  if (!std::isfinite(options.timeStep) || options.timeStep < 0.0)
    throw Error("--dt must be a finite number of seconds, at least 0");
  ImageFormat format = outputFormat(options.out);  // fail before any work
  requireOutputDirectory(options.out);
  if (!options.dumpProbe.empty()) {
    if (outputFormat(options.dumpProbe) != ImageFormat::Exr)
      throw Error(options.dumpProbe.string() + ": --dump-probe writes an OpenEXR cube map (.exr)");
    requireOutputDirectory(options.dumpProbe);
  }
  if (!options.referenceOut.empty()) {
    outputFormat(options.referenceOut);
    if (!options.compareReference) throw Error("--reference-out needs --compare-reference");
  }
  if (!options.profile.empty()) requireOutputDirectory(options.profile);
  Scene scene = loadSceneInput(options.scene);

  ContextOptions co;
  co.validation = options.validate;
  co.syncValidation = options.validate;
  co.device = options.device;
  Context ctx(co);
  checkDeviceLimits(scene, ctx.limits().maxImageDimensionCube);  // names the scene file and field

  CaptureReport report;
  report.device = ctx.deviceName();
  report.clock = options.clock.value_or(defaultClock(ctx));
  report.clockCheck = describe(checkClocks(ctx));
  report.frames = options.frames;
  std::vector<FrameTiming> frames;
  {
    RenderSettings settings = options.render;
    settings.fuseTonemap = options.fuseTonemap && format == ImageFormat::Png && !options.compareReference;
    Renderer renderer(ctx, scene, settings);
    report.shadows = describeShadows(scene, options.render, renderer);
    report.tonemap = describeTonemap(scene, options, renderer);
    if (!options.dumpProbe.empty() && (!renderer.plan().probe || options.render.reference))
      throw Error(options.dumpProbe.string() + ": --dump-probe: " +
                  (options.render.reference ? "the reference renders no probe" : "the scene renders no probe (it has no objects)"));
    for (uint32_t i = 0; i < options.frames; ++i) {
      try {
        frames.push_back(renderer.renderFrame(i * options.timeStep, report.clock));
      } catch (const Error& e) {  // a lost device, say: which frame of how many
        throw Error("frame " + std::to_string(i) + " of " + std::to_string(options.frames) + ": " + e.what());
      }
    }
    ImageData display = renderer.readDisplay(), hdr = renderer.fusedTonemap() ? ImageData{} : renderer.readHdr();
    report.referenceSlices = renderer.referenceSlices();
    report.sky = describeSky(renderer, options.frames);
    report.filter = describeFilter(renderer);
    if (!options.render.reference)
      report.objects = std::to_string(scene.objects.size() - renderer.culledObjects()) + " of " + std::to_string(scene.objects.size()) +
                       " drawn in the last frame (" + std::to_string(renderer.culledObjects()) + " wholly outside the view; " +
                       std::to_string(renderer.silhouetteSpheres()) + " spheres as their outline)";
    if (!options.render.reference && renderer.plan().probe) report.probe = describeProbeRender(renderer);
    renderer.checkLoopBudgets();  // (writes nothing where a pass left pixels wrong)
    ImageData image = dropAlpha(format == ImageFormat::Png ? display : hdr);
    ImageData referenceImage;
    if (options.compareReference) {
      RenderSettings rs = settings;
      rs.reference = true;
      Renderer reference(ctx, scene, rs);
      double t = (options.frames - 1) * options.timeStep;
      reference.renderFrame(t, TimingClock::Fenced);  // warm-up (pipeline compilation), an independent run
      const ImageData firstHdr = reference.readHdr();
      FrameTiming ft = reference.renderFrame(t, TimingClock::Fenced);
      report.referenceMs = ft.passes.at(0).ms;
      report.referenceSlices = reference.referenceSlices();
      ImageData refDisplay = reference.readDisplay(), refHdr = reference.readHdr();
      report.referenceNoise = compareImages(firstHdr, refHdr).rmse / std::sqrt(2.0);
      ImageError e = compareImages(hdr, refHdr);
      e.ssim = compareImages(display, refDisplay).ssim;  // SSIM on what is seen
      report.errorVsReference = e;
      for (uint32_t i = 0; i < scene.objects.size(); ++i) {
        if (!scene.objects[i].hero) continue;
        const std::vector<uint8_t> mask = ReferencePass::objectMask(refHdr, i);
        report.heroErrorVsReference = compareImages(hdr, refHdr, 0.0, mask);
        report.heroReferenceNoise = compareImages(firstHdr, refHdr, 0.0, mask).rmse / std::sqrt(2.0);
      }
      if (!options.referenceOut.empty())
        referenceImage = dropAlpha(outputFormat(options.referenceOut) == ImageFormat::Png ? refDisplay : refHdr);
    }
    // The file: the last frame's probe radiance filtered again at OpenEXR's own pixel directions
    // (filterForFile), with bake's offline sampling (a file is read long after the frame). A
    // time-sliced probe's radiance cube mixes two cycles between updates: the probe is rendered
    // whole at the last frame's time for it.
    ProbeFile probe;
    if (!options.dumpProbe.empty()) {
      CommandRunner runner(ctx);
      const BakeOptions offline;
      PrefilterSettings file = renderer.prefilter().settings();
      file.method = offline.method;
      file.samples = offline.samples;
      file.sampleGrowth = offline.sampleGrowth;
      file.firstLevelSamples = 0;  // level 1 by bake's rule too, not the frame's own count
      file.kappa = offline.kappa;
      std::optional<Scene> whole;  // (the renderer keeps a reference to its scene)
      std::optional<Renderer> once;
      if (scene.probe.update == ProbeSettings::Update::TimeSliced) {
        whole = scene;
        whole->probe.update = ProbeSettings::Update::EveryFrame;
        once.emplace(ctx, *whole, options.render);
        once->renderFrame((options.frames - 1) * options.timeStep, TimingClock::Fenced);
      }
      const ProbePass& source = once ? once->probe() : renderer.probe();
      probe = filterForFile(ctx, runner, source.cube(), source.sampler(), file, offline.brightTexels);
    }
    ctx.checkValidation("prism capture");  // never write the output of a run with validation errors
    writeImage(options.out, image);
    if (!referenceImage.pixels.empty()) writeImage(options.referenceOut, referenceImage);
    if (!options.dumpProbe.empty()) writeCubeExr(options.dumpProbe, probe.mips, probe.meta, true);
    if (!options.profile.empty()) writeTrace(options.profile, frames, ctx.deviceName());
  }
  ctx.checkValidation("prism capture");

  // The first frame pays pipeline JIT and first-touch costs: leave it out when there are more.
  size_t first = frames.size() > 1 ? 1 : 0;
  report.timedFrames = uint32_t(frames.size() - first);
  report.medianPasses = medianPasses(frames, first);  // over the frames each pass ran in
  std::vector<double> cpu;
  for (size_t f = first; f < frames.size(); ++f) cpu.push_back(frames[f].cpuFrameMs);
  report.medianCpuFrameMs = median(cpu);
  report.validationErrors = ctx.validationErrors();
  return report;
}

std::string formatReport(const CaptureReport& r) {
  std::ostringstream s;
  char line[160];
  s << "device: " << r.device << "\n";
  s << "frames: " << r.frames << " (medians over " << r.timedFrames << (r.timedFrames == r.frames ? "" : ", first frame is warm-up")
    << ")\n";
  s << "clock: " << clockName(r.clock) << "\n";
  if (!r.clockCheck.empty()) s << "clock check: " << r.clockCheck << "\n";
  if (!r.shadows.empty()) s << "shadows: " << r.shadows << "\n";
  if (!r.tonemap.empty()) s << "tone map: " << r.tonemap << "\n";
  if (!r.sky.empty()) s << "sky: " << r.sky << "\n";
  if (!r.filter.empty()) s << "filter: " << r.filter << "\n";
  if (!r.objects.empty()) s << "objects: " << r.objects << "\n";
  if (!r.probe.empty()) s << "probe render: " << r.probe << "\n";
  std::snprintf(line, sizeof line, "  %-14s %10s %14s\n", "pass", "ms", "ms(timestamps)");
  s << line;
  double total = 0.0;
  for (const auto& p : r.medianPasses) {
    if (p.runs == r.timedFrames)
      std::snprintf(line, sizeof line, "  %-14s %10.3f %14.3f\n", p.name.c_str(), p.ms, p.gpuMs);
    else
      std::snprintf(line, sizeof line, "  %-14s %10.3f %14.3f  (ran in %u of %u frames)\n", p.name.c_str(), p.ms, p.gpuMs,
                    p.runs, r.timedFrames);
    s << line;
    total += p.ms * p.runs / std::max(1u, r.timedFrames);
  }
  std::snprintf(line, sizeof line, "  %-14s %10.3f  (per frame, skipped passes counted as 0)\n", "passes total", total);
  s << line;
  std::snprintf(line, sizeof line, "  %-14s %10.3f\n", "cpu frame", r.medianCpuFrameMs);
  s << line;
  if (r.referenceSlices > 1)
    s << "reference: its gather rays in " << r.referenceSlices
      << " dispatches (in one, some shader invocation ran out of the device's loop budget: docs/BENCHMARKS.md)\n";
  if (r.errorVsReference) {
    s << "error against the reference renderer (" << std::to_string(r.referenceMs) << " ms): "
      << formatImageError(*r.errorVsReference) << "\n";
    char noise[160];
    std::snprintf(noise, sizeof noise, "  the reference's own noise (linear RMSE of two independent runs / sqrt 2): %.4g\n", r.referenceNoise);
    s << noise;
  }
  if (r.heroErrorVsReference) {
    s << "  on the hero's " << r.heroErrorVsReference->pixels << " pixels: " << formatImageError(*r.heroErrorVsReference) << "\n";
    char noise[120];
    std::snprintf(noise, sizeof noise, "  the reference's own noise there: %.4g\n", r.heroReferenceNoise);
    s << noise;
  }
  return s.str();
}

std::string describeSky(const Renderer& renderer, uint32_t frames) {
  if (renderer.settings().reference) return "";
  const SkyCache& sky = renderer.skyCache();
  if (!renderer.settings().shading.keepStillSky) return "drawn every frame (--sky drawn)";
  if (sky.copies() == 0) return "drawn every frame (the camera never held still)";
  return "copied in on " + std::to_string(sky.copies()) + " of " + std::to_string(frames) + " frames, drawn once on " +
         std::to_string(sky.fills()) + " of them (a still camera; --sky drawn draws it every frame)";
}

std::string describeProbeRender(Renderer& renderer) {
  const std::string kept = renderer.keptProbes() == 0 ? std::string()
                           : "; on " + std::to_string(renderer.keptProbes()) +
                                 " frames nothing it depends on had changed: neither rendered nor filtered";
  if (renderer.probe().phases() != ProbePass::Phases::TraceThenShadeHits)
    return "every texel in one dispatch (the rays walk the top level)" + kept;
  const uint32_t shaded = renderer.probeShadedRows(), rows = renderer.probe().rows();
  const int moved = renderer.probeChangedObjects();
  const std::string counts = "its last render rendered " + std::to_string(shaded) + " of " + std::to_string(rows) + " rows of texels";
  if (moved < 0)
    return counts + ", every row with a hit (" +
           (renderer.settings().probeKeepsTexels ? "the first render, or what every texel depends on changed" : "--every-probe-texel") + ")" +
           kept;
  return counts + ", those that " + std::to_string(moved) + " moved object" + (moved == 1 ? "" : "s") +
         " may change; the others kept what they held (--every-probe-texel renders every row with a hit)" + kept;
}

std::string describeFilter(const Renderer& renderer) {
  if (renderer.settings().reference || !renderer.plan().probe) return "";
  const uint32_t k = renderer.filterSlices();
  std::string sliced;
  for (uint32_t level = 1; level < renderer.prefilter().levels(); ++level)
    if (renderer.slicedLevel(level) && renderer.prefilter().computes(level)) sliced += (sliced.empty() ? "" : ", ") + std::to_string(level);
  if (k == 1 || sliced.empty()) return "every level whole every frame";
  return "levels " + sliced + ": " + std::to_string(6 / k) + " of their 6 faces a frame, in turn (each face " + std::to_string(k) +
         " frames apart; --filter-slices 1 filters them whole), the others whole every frame";
}

std::string describeTonemap(const Scene& scene, const CaptureOptions& options, const Renderer& renderer) {
  if (renderer.fusedTonemap()) return "fused into the shading pass (the display image only: a PNG output)";
  std::string why = !options.fuseTonemap                          ? "--tonemap pass"
                    : options.render.reference                    ? "the reference renderer"
                    : outputFormat(options.out) != ImageFormat::Png ? "an HDR output"
                    : options.compareReference                    ? "--compare-reference compares HDR radiance"
                                                                  : "";
  if (const int blended = firstBlendedObject(scene); why.empty() && blended >= 0)
    why = "material \"" + scene.materials.at(scene.objects[blended].material).name + "\" is BLEND, blended in HDR radiance";
  return "its own pass" + (why.empty() ? std::string() : " (" + why + ")");
}

std::string describeShadows(const Scene& scene, const RenderSettings& requested, const Renderer& renderer) {
  const ShadingOptions& used = renderer.settings().shading;
  if (scene.lights.empty()) return "none (no direct lights)";
  if (!used.shadows) return "off";
  if (requested.reference) return "shadow rays (the reference renderer)";
  const bool automatic = requested.shading.shadowTechnique == ShadingOptions::ShadowTechnique::Auto;
  std::ostringstream s;
  if (used.shadowTechnique == ShadingOptions::ShadowTechnique::Map) {
    s << "shadow maps in the shading pass (" << used.shadowMapSize << "x" << used.shadowMapSize << " texels a view, "
      << std::fixed << std::setprecision(1) << double(renderer.shadowMapBytes()) / (1024.0 * 1024.0) << " MiB)"
      << (automatic ? ", chosen as every object is opaque" : "");
  } else {
    s << "shadow rays" << (automatic ? ", chosen as some object is glass, BLEND or MASK (a depth map cannot hold it)" : "");
  }
  s << "; shadow rays in the probe render";
  return s.str();
}

ShadingOptions parseShadingOptions(const std::string& fresnel, const std::string& mode, const std::string& correction,
                                   const std::string& lookup, bool dispersion, bool shadows, const std::string& shadowTechnique) {
  ShadingOptions o;
  auto pick = [](const std::string& value, const char* option, std::initializer_list<const char*> names) {
    uint32_t i = 0;
    std::string known;
    for (const char* n : names) {
      if (value == n) return i;
      known += (i ? ", " : "") + std::string(n);
      ++i;
    }
    throw Error(std::string(option) + ": unknown value '" + value + "' (known: " + known + ")");
  };
  o.fresnel = ShadingOptions::Fresnel(pick(fresnel, "--fresnel", {"exact", "schlick"}));
  o.mode = ShadingOptions::Mode(pick(mode, "--mode", {"mix", "reflection", "refraction"}));
  o.correction = ShadingOptions::Correction(pick(correction, "--correction", {"none", "box", "march", "trace"}));
  o.lookup = ShadingOptions::Lookup(pick(lookup, "--lookup", {"cube", "spheremap"}));
  o.dispersion = dispersion;
  o.shadows = shadows;
  o.shadowTechnique = ShadingOptions::ShadowTechnique(pick(shadowTechnique, "--shadows", {"auto", "rays", "map"}));
  return o;
}

}  // namespace prism
