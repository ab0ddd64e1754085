#include "tools/scene_bench.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "base/atomic_file.h"
#include "base/stats.h"
#include "io/paths.h"
#include "scene/scene.h"
#include "vk/check.h"

namespace prism {
namespace {

struct Setting {
  std::string name;
  ProbeSettings::Update update = ProbeSettings::Update::EveryFrame;
  uint32_t facesPerFrame = 6;
  uint32_t probeSize = 128;
  bool autoSize = false;
  ShadingOptions shading;
  bool everything = false;
  uint32_t brightTexels = RenderSettings{}.brightTexels;
  PrefilterMethod method = RenderSettings{}.method;
  bool factorOnly = false;
};


std::vector<Setting> settingsFor(bool quick) {
  std::vector<Setting> s;
  auto add = [&](const std::string& name, auto&& edit) {
    Setting x;
    x.name = name;
    edit(x);
    s.push_back(x);
  };
  add("default", [](Setting&) {});
  for (uint32_t size : quick ? std::vector<uint32_t>{64} : std::vector<uint32_t>{64, 256, 512})
    add("probe " + std::to_string(size), [size](Setting& x) { x.probeSize = size; });
  add("probe auto", [](Setting& x) { x.autoSize = true; });
  add("schlick", [](Setting& x) { x.shading.fresnel = ShadingOptions::Fresnel::Schlick; });
  add("box correction", [](Setting& x) { x.shading.correction = ShadingOptions::Correction::Box; });
  add("march correction", [](Setting& x) { x.shading.correction = ShadingOptions::Correction::March; });
  add("trace correction", [](Setting& x) { x.shading.correction = ShadingOptions::Correction::Trace; });
  // Each correction's speed against error as the probe's size changes (the plot's curves).
  if (!quick)
    for (auto c : {ShadingOptions::Correction::Box, ShadingOptions::Correction::March, ShadingOptions::Correction::Trace})
      for (uint32_t size : {64u, 256u})
        add(std::string(name(c)) + " correction " + std::to_string(size), [c, size](Setting& x) {
          x.shading.correction = c;
          x.probeSize = size;
        });
  add("sphere map", [](Setting& x) { x.shading.lookup = ShadingOptions::Lookup::SphereMap; });
  add("no bright split", [](Setting& x) { x.brightTexels = 0; });
  add("quadrature prefilter", [](Setting& x) { x.method = PrefilterMethod::Quadrature; });
  add("no shadows", [](Setting& x) { x.shading.shadows = false; });
  // The shading pass's two shadow techniques, whichever the default (auto) picks for the scene.
  add("shadow rays", [](Setting& x) { x.shading.shadowTechnique = ShadingOptions::ShadowTechnique::Rays; });
  add("shadow maps", [](Setting& x) { x.shading.shadowTechnique = ShadingOptions::ShadowTechnique::Map; });
  add("factor only", [](Setting& x) { x.factorOnly = true; });  // (scenes with textures or vertex colours)
  add("time sliced 2/frame", [](Setting& x) {
    x.update = ProbeSettings::Update::TimeSliced;
    x.facesPerFrame = 2;
  });
  if (!quick) {
    add("no dispersion", [](Setting& x) { x.shading.dispersion = false; });
    add("everything on", [](Setting& x) { x.everything = true; });
  }
  return s;
}

bool isProbeUpdate(const std::string& pass) {
  return pass.rfind("probe", 0) == 0 || pass.rfind("prefilter", 0) == 0 || pass == "irradiance SH" || pass == "sphere map";
}

double probeBytes(uint32_t n) {
  double texels = 0.0;
  for (uint32_t s = n; s >= 1; s /= 2) texels += 6.0 * s * s;
  return texels * (16.0 + 8.0);  // RGBA32F radiance + RGBA16F prefiltered
}

}  // namespace

std::vector<SceneBenchRow> runSceneBench(const SceneBenchOptions& options) {
  ContextOptions co;
  co.device = options.device;
  Context ctx(co);
  // (name, file): the demo scenes by name, or the files given.
  std::vector<std::pair<std::string, std::filesystem::path>> scenes;
  for (const std::filesystem::path& f : options.files) scenes.push_back({f.stem().string(), f});
  std::vector<std::string> names = options.scenes;
  if (names.empty() && options.files.empty())
    names = options.quick ? std::vector<std::string>{"dynamic", "local"}
                          : std::vector<std::string>{"dynamic", "classic", "materials", "local", "textured"};
  for (const std::string& n : names) scenes.push_back({n, assetDirectory() / "scenes" / (n + ".json")});
  GltfSceneOptions gltf;
  gltf.environment = options.env.empty() ? defaultGltfEnvironment() : options.env;
  const uint32_t w = options.quick ? 160 : 320, h = options.quick ? 90 : 180;
  const double time = 1.0;  // every frame and the reference at the same scene time
  std::vector<SceneBenchRow> rows;
  for (const auto& [name, file] : scenes) {
    const Scene scene = isGltfFile(file) ? loadGltfScene(file, gltf) : loadScene(file);
    // The scene's own update policy is replaced by each setting's (a full update every frame by default).
    uint32_t heroIndex = ~0u;
    for (uint32_t i = 0; i < scene.objects.size(); ++i)
      if (scene.objects[i].hero) heroIndex = i;
    // The reference, once per scene.
    RenderSettings rs;
    rs.width = w;
    rs.height = h;
    rs.reference = true;
    // The reference: the mean of two independent runs (their seeds differ); its noise, the
    // standard error of that mean, is half the RMSE between them.
    ImageData refHdr, refDisplay, firstHdr, firstDisplay;
    double referenceMs;
    {
      Renderer ref(ctx, scene, rs);
      ref.renderFrame(time, TimingClock::Fenced);  // (also the pipeline's first use)
      firstHdr = ref.readHdr();
      firstDisplay = ref.readDisplay();
      referenceMs = ref.renderFrame(time, TimingClock::Fenced).passes.at(0).ms;
      refHdr = ref.readHdr();
      refDisplay = ref.readDisplay();
    }
    std::vector<uint8_t> heroMask = ReferencePass::objectMask(refHdr, heroIndex);
    const double referenceNoise = compareImages(firstDisplay, refDisplay).rmse / 2.0;
    const double heroReferenceNoise = heroIndex != ~0u ? compareImages(firstDisplay, refDisplay, 0.0, heroMask).rmse / 2.0 : 0.0;
    for (size_t k = 0; k < refHdr.pixels.size(); ++k) {
      if (k % refHdr.channels == refHdr.channels - 1) continue;  // (alpha: the primary ray's object, the same in both)
      refHdr.pixels[k] = 0.5f * (refHdr.pixels[k] + firstHdr.pixels[k]);
    }
    for (size_t k = 0; k < refDisplay.pixels.size(); ++k) refDisplay.pixels[k] = 0.5f * (refDisplay.pixels[k] + firstDisplay.pixels[k]);
    std::fprintf(stderr, "  %-10s reference: %.0f ms, its noise (display standard error) %.4f, on the hero %.4f\n", name.c_str(),
                 referenceMs, referenceNoise, heroReferenceNoise);
    for (const Setting& s : settingsFor(options.quick)) {
      if (s.factorOnly && !sceneReadsSurfaceData(scene)) continue;  // nothing to leave out
      Scene sc = s.factorOnly ? factorOnly(scene) : scene;
      sc.probe.size = s.probeSize;
      sc.probe.autoSize = s.autoSize;
      sc.probe.levels = 0;
      sc.probe.update = s.update;
      sc.probe.facesPerFrame = s.facesPerFrame;
      RenderSettings settings;
      settings.width = w;
      settings.height = h;
      settings.shading = s.shading;
      settings.everything = s.everything;
      settings.brightTexels = s.brightTexels;
      settings.method = s.method;
      Renderer r(ctx, sc, settings);
      std::vector<FrameTiming> frames;
      // A time-sliced probe is timed over whole cycles (6 / k frames each).
      uint32_t frameCount = s.update == ProbeSettings::Update::TimeSliced ? 3 * (6 / s.facesPerFrame) : options.runs;
      // The frames a sixtieth of a second apart, the last at `time` (the error's): the scene moves
      // from one to the next as in a capture (the probe render keeps what nothing that moved
      // reaches). A time-sliced probe's at `time` alone: every face of its cycles shows it.
      for (uint32_t i = 0; i <= frameCount; ++i) {
        const double at = s.update == ProbeSettings::Update::TimeSliced ? time : time - double(frameCount - i) / 60.0;
        FrameTiming t = r.renderFrame(at, TimingClock::Fenced);
        if (i > 0) frames.push_back(t);  // frame 0: pipeline compilation and first touches
      }
      SceneBenchRow row;
      row.scene = name;
      row.setting = s.name;
      row.probeSize = r.probeSize();
      row.width = w;
      row.height = h;
      row.shading = r.settings().shading;  // (the shadow technique resolved)
      row.everything = s.everything;
      for (size_t p = 0; p < frames[0].passes.size(); ++p) {
        std::vector<double> ms;
        for (const FrameTiming& f : frames)
          if (!f.passes[p].skipped) ms.push_back(f.passes[p].ms);
        PassTiming t{frames[0].passes[p].name, median(ms)};
        t.runs = uint32_t(ms.size());
        t.skipped = ms.empty();
        row.passes.push_back(t);
        if (t.name == "shade") row.shadeMs = t.ms;
      }
      // Per frame, amortized: the mean over the timed frames of what each frame ran.
      for (const FrameTiming& f : frames)
        for (const PassTiming& p : f.passes) {
          if (p.skipped) continue;
          row.frameMs += p.ms / double(frames.size());
          if (isProbeUpdate(p.name)) row.probeUpdateMs += p.ms / double(frames.size());
        }
      std::vector<double> cpu;
      for (const FrameTiming& f : frames) cpu.push_back(f.cpuFrameMs);
      row.cpuFrameMs = median(cpu);
      row.probeMiB = probeBytes(row.probeSize) / (1024.0 * 1024.0);
      row.textureMiB = double(r.textureBytes()) / (1024.0 * 1024.0);
      row.factorOnly = s.factorOnly;
      ImageData hdr = r.readHdr(), display = r.readDisplay();
      // Display-referred (tone-mapped, sRGB-encoded, 0..1): a 69 000 sun would swamp a linear RMSE.
      row.image = compareImages(display, refDisplay);
      row.imageLinear = compareImages(hdr, refHdr);
      if (heroIndex != ~0u) row.hero = compareImages(display, refDisplay, 0.0, heroMask);
      row.referenceMs = referenceMs;
      row.referenceNoise = referenceNoise;
      row.heroReferenceNoise = heroReferenceNoise;
      rows.push_back(row);
      std::fprintf(stderr, "  %-10s %-21s frame %7.2f ms, display RMSE %.4f, on the hero %.4f\n", name.c_str(), s.name.c_str(),
                   row.frameMs, row.image.rmse, row.hero.rmse);
    }
  }
  ctx.checkValidation("prism bench");
  return rows;
}

std::string formatSceneBench(const std::vector<SceneBenchRow>& rows) {
  std::ostringstream s;
  char line[256];
  std::snprintf(line, sizeof line, "%-10s %-21s %6s %9s %9s %9s %9s %9s %7s %7s %10s %7s %10s %9s %9s\n", "scene", "setting", "probe",
                "render ms", "update ms", "shade ms", "frame ms", "cpu ms", "MiB", "tex MiB", "image RMSE", "SSIM", "hero RMSE",
                "ref noise", "hero noise");
  s << line;
  for (const SceneBenchRow& r : rows) {
    double render = 0.0;
    for (const PassTiming& p : r.passes)
      if (p.name == "probe render" && !p.skipped) render = p.ms;
    std::snprintf(line, sizeof line, "%-10s %-21s %6u %9.2f %9.2f %9.2f %9.2f %9.2f %7.2f %7.2f %10.4f %7.4f %10.4f %9.4f %9.4f\n",
                  r.scene.c_str(), r.setting.c_str(), r.probeSize, render, r.probeUpdateMs, r.shadeMs, r.frameMs, r.cpuFrameMs,
                  r.probeMiB, r.textureMiB, r.image.rmse, r.image.ssim, r.hero.rmse, r.referenceNoise, r.heroReferenceNoise);
    s << line;
  }
  return s.str();
}

void writeSceneBench(const std::filesystem::path& dir, const std::vector<SceneBenchRow>& rows) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) throw Error(dir.string() + ": no such directory");
  std::ostringstream csv;  // written whole or not at all, below
  csv << "scene,setting,probe_size,width,height,fresnel,correction,lookup,dispersion,shadows,shadow_technique,factor_only,everything,probe_update_ms,"
         "shade_ms,frame_ms,cpu_frame_ms,probe_mib,texture_mib,image_rmse,image_ssim,image_linear_relative_rmse,hero_rmse,hero_pixels,"
         "reference_ms,reference_noise,hero_reference_noise\n";
  nlohmann::json j = nlohmann::json::array();
  for (const SceneBenchRow& r : rows) {
    csv << r.scene << "," << r.setting << "," << r.probeSize << "," << r.width << "," << r.height << ","
        << name(r.shading.fresnel) << "," << name(r.shading.correction) << "," << name(r.shading.lookup) << ","
        << r.shading.dispersion << "," << r.shading.shadows << "," << name(r.shading.shadowTechnique) << "," << r.factorOnly << "," << r.everything << "," << r.probeUpdateMs << "," << r.shadeMs << "," << r.frameMs
        << "," << r.cpuFrameMs << "," << r.probeMiB << "," << r.textureMiB << "," << r.image.rmse << "," << r.image.ssim << ","
        << r.imageLinear.relativeRmse << "," << r.hero.rmse << "," << r.hero.pixels << "," << r.referenceMs
        << "," << r.referenceNoise << "," << r.heroReferenceNoise << "\n";
    nlohmann::json passes = nlohmann::json::object();
    for (const PassTiming& p : r.passes) passes[p.name] = p.skipped ? nlohmann::json(nullptr) : nlohmann::json(p.ms);
    j.push_back({{"scene", r.scene}, {"setting", r.setting}, {"probeSize", r.probeSize}, {"width", r.width},
                 {"height", r.height}, {"fresnel", name(r.shading.fresnel)}, {"correction", name(r.shading.correction)},
                 {"lookup", name(r.shading.lookup)}, {"dispersion", r.shading.dispersion}, {"shadows", r.shading.shadows}, {"shadowTechnique", name(r.shading.shadowTechnique)}, {"factorOnly", r.factorOnly}, {"everything", r.everything},
                 {"passesMs", passes}, {"probeUpdateMs", r.probeUpdateMs}, {"shadeMs", r.shadeMs}, {"frameMs", r.frameMs},
                 {"cpuFrameMs", r.cpuFrameMs}, {"probeMiB", r.probeMiB}, {"textureMiB", r.textureMiB},
                 {"image", {{"displayRmse", r.image.rmse}, {"ssim", r.image.ssim}, {"maxAbs", r.image.maxAbs}}},
                 {"imageLinear", {{"rmse", r.imageLinear.rmse}, {"relativeRmse", r.imageLinear.relativeRmse}}},
                 {"hero", {{"displayRmse", r.hero.rmse}, {"pixels", r.hero.pixels}}},
                 {"referenceMs", r.referenceMs},
                 {"referenceNoise", {{"displayStandardError", r.referenceNoise}, {"heroDisplayStandardError", r.heroReferenceNoise}}}});
  }
  writeTextAtomically(dir / "scene_bench.csv", "the benchmark results", csv.str());
  writeTextAtomically(dir / "scene_bench.json", "the benchmark results", j.dump(1) + "\n");
}

}  // namespace prism
