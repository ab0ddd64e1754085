#include "tools/object_bench.h"

#include <algorithm>
#include <cstdio>
#include <deque>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>
#include <unistd.h>

#include "base/atomic_file.h"
#include "base/error.h"
#include "base/stats.h"
#include "frame/profile.h"
#include "frame/renderer.h"
#include "io/paths.h"
#include "scene/scene.h"
#include "vk/check.h"

namespace prism {

std::string objectScene(uint32_t objects, const std::filesystem::path& env) {
  using nlohmann::json;
  json scene;
  scene["camera"] = {{"position", {0.0, 2.0, 11.0}}, {"target", {0.0, 0.0, 0.0}}, {"fovY", 45}, {"exposure", 0.8}};
  scene["environment"] = {{"file", env.string()}, {"intensity", 1.0}};
  scene["materials"] = {
      {"glass", {{"baseColor", {1.0, 1.0, 1.0}}, {"roughness", 0.0}, {"ior", 1.52}, {"transmission", 1.0}}},
      {"red", {{"baseColor", {0.8, 0.08, 0.05}}, {"roughness", 0.4}}},
      {"gold", {{"baseColor", {1.0, 0.78, 0.34}}, {"metallic", 1.0}, {"roughness", 0.3}}},
      {"blue", {{"baseColor", {0.1, 0.25, 0.85}}, {"roughness", 0.2}}},
      {"mirror", {{"baseColor", {0.95, 0.95, 0.95}}, {"metallic", 1.0}, {"roughness", 0.0}}},
      {"white", {{"baseColor", {0.8, 0.8, 0.8}}, {"roughness", 0.7}}}};
  const char* kMaterials[] = {"red", "gold", "blue", "mirror", "white"};
  json list = json::array();
  list.push_back({{"type", "sphere"}, {"center", {0.0, 0.0, 0.0}}, {"radius", 1.0}, {"material", "glass"}, {"hero", true}});
  // The others in a shell 2 to 7 from the hero (every scene's first k the same: one seed).
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (uint32_t i = 1; i < objects; ++i) {
    const double z = 2.0 * u(rng) - 1.0, phi = 2.0 * 3.14159265358979 * u(rng), r = 2.0 + 5.0 * std::cbrt(u(rng));
    const double s = std::sqrt(1.0 - z * z);
    const std::vector<double> c{r * s * std::cos(phi), 0.6 * r * z, r * s * std::sin(phi)};
    const double size = 0.15 + 0.3 * u(rng);
    const char* material = kMaterials[i % 5];
    if (i % 2) list.push_back({{"type", "sphere"}, {"center", c}, {"radius", size}, {"material", material}});
    else list.push_back({{"type", "box"}, {"center", c}, {"halfExtents", {size, 0.8 * size, 0.6 * size}}, {"material", material}});
  }
  scene["objects"] = list;
  scene["lights"] = json::array({{{"type", "directional"}, {"direction", {-0.4, -1.0, -0.3}}, {"color", {1.0, 0.95, 0.9}}, {"intensity", 1.0}}});
  scene["probe"] = {{"size", 128}};
  return scene.dump(1) + "\n";
}

std::vector<ObjectBenchRow> runObjectBench(const ObjectBenchOptions& options) {
  ContextOptions co;
  co.device = options.device;
  Context ctx(co);
  std::filesystem::path dir = options.outDir;
  const bool temporary = dir.empty();
  if (temporary) {
    dir = std::filesystem::temp_directory_path() / ("prism_object_bench_" + std::to_string(::getpid()));
    std::filesystem::create_directories(dir);
  }
  const std::filesystem::path env = assetDirectory() / "env" / "rooitou_park_1k.hdr";
  const uint32_t w = options.quick ? 320 : 640, h = options.quick ? 180 : 360;
  const double time = 1.0;
  // Every scene's renderers made first, then their frames in rounds, each round a timed frame of
  // every renderer of every scene in turn: this host has slow spells of seconds, and scenes timed one
  // after another put a spell on one of them (the 128-object shading pass moved between 10 and
  // 18 ms from run to run so); in rounds each spell falls on all of them, and the ratios to 8
  // objects are taken within a round (their median over the rounds: ObjectBenchRow::renderPerEight, shadePerEight).
  struct Sweep {
    uint32_t objects = 0;
    Scene scene;
    std::unique_ptr<Renderer> r, untiled, kept, tessellated;
    std::vector<FrameTiming> frames, untiledFrames, keptFrames, tessellatedFrames;
  };
  std::deque<Sweep> sweeps;  // (a renderer keeps its scene's address)
  for (uint32_t n : options.quick ? std::vector<uint32_t>{1, 8, 32} : std::vector<uint32_t>{1, 8, 32, 128}) {
    const std::filesystem::path file = dir / ("objects_" + std::to_string(n) + ".json");
    // The environment relative to the scene's folder (a scene's paths are resolved from there), so
    // that the scenes written into docs/bench load in any clone.
    const std::filesystem::path relative = std::filesystem::absolute(env).lexically_relative(std::filesystem::absolute(dir));
    writeTextAtomically(file, "the bench's scene", objectScene(n, relative.empty() ? env : relative));
    Sweep& s = sweeps.emplace_back();
    s.objects = n;
    s.scene = loadScene(file);
    RenderSettings settings;
    settings.width = w;
    settings.height = h;
    // The sky drawn every frame, as a moving camera has it (and as the table measured it):
    // the bench's camera is still, and a sky copied in (keepStillSky) leaves the smaller scenes'
    // shading pass to their few objects. The default renderer, the sky kept, runs beside it.
    settings.shading.keepStillSky = false;
    // Every texel of the probe rendered every frame: the sweep measures what its rays cost against
    // the objects' count, and its frames are at one time (a probe that keeps what nothing that
    // moved reaches would render nothing again: RenderSettings::probeKeepsTexels).
    settings.probeKeepsTexels = false;
    s.r = std::make_unique<Renderer>(ctx, s.scene, settings);
    RenderSettings keptSettings = settings;
    keptSettings.shading.keepStillSky = true;
    s.kept = std::make_unique<Renderer>(ctx, s.scene, keptSettings);
    // For comparison, the probe's rays without their tiles and the shadow rays without the grids
    // (the top level or the loop a shape), frame by frame in turn with the default, so that both
    // see the same state of the host.
    RenderSettings untiledSettings = settings;
    untiledSettings.probeTiles = false;
    untiledSettings.shading.shadowGrids = false;
    s.untiled = std::make_unique<Renderer>(ctx, s.scene, untiledSettings);
    // And every sphere drawn as a tessellation, none as its outline (ShadingOptions::sphereSilhouettes).
    RenderSettings tessellatedSettings = settings;
    tessellatedSettings.shading.sphereSilhouettes = false;
    s.tessellated = std::make_unique<Renderer>(ctx, s.scene, tessellatedSettings);
    s.kept->renderFrame(time, TimingClock::Fenced);  // (its sky drawn; the next frame draws the sky it keeps, then untimed)
  }
  const auto passMs = [](const FrameTiming& f, const char* name) {
    for (const PassTiming& p : f.passes)
      if (p.name == name && !p.skipped) return p.ms;
    return 0.0;
  };
  // Round 0: pipeline compilation and first touches, untimed. In each round every renderer renders
  // a frame untimed and then the timed one, so that the timed frame finds the caches as a renderer
  // that renders every frame does, not as the other scenes' renderers left them.
  const auto timed = [&](Renderer& r) {
    r.renderFrame(time, TimingClock::Fenced);
    return r.renderFrame(time, TimingClock::Fenced);
  };
  for (uint32_t i = 0; i <= options.runs; ++i)
    for (Sweep& s : sweeps) {
      s.frames.push_back(timed(*s.r));
      s.untiledFrames.push_back(timed(*s.untiled));
      s.keptFrames.push_back(timed(*s.kept));
      s.tessellatedFrames.push_back(timed(*s.tessellated));
    }
  const Sweep* eight = nullptr;
  for (const Sweep& s : sweeps)
    if (s.objects == 8) eight = &s;
  std::vector<ObjectBenchRow> rows;
  for (const Sweep& s : sweeps) {
    std::vector<double> frame, renderRatio, shadeRatio;
    for (uint32_t i = 1; i <= options.runs; ++i) {
      double all = 0.0;
      for (const PassTiming& p : s.frames[i].passes) all += p.skipped ? 0.0 : p.ms;
      frame.push_back(all);
      const auto ratio = [&](std::vector<double>& to, const char* pass) {
        const double base = eight ? passMs(eight->frames[i], pass) : 0.0;
        if (base > 0.0) to.push_back(passMs(s.frames[i], pass) / base);
      };
      ratio(renderRatio, "probe render");
      ratio(shadeRatio, "shade");
    }
    ObjectBenchRow row{s.objects, w, h, s.r->probeSize(), 0.0, 0.0, median(frame)};
    row.renderPerEight = median(renderRatio);
    row.shadePerEight = median(shadeRatio);
    for (const PassTiming& p : medianPasses(s.frames, 1)) {
      if (p.name == "probe render") row.probeRenderMs = p.ms;
      if (p.name == "shade") row.shadeMs = p.ms;
    }
    for (const PassTiming& p : medianPasses(s.untiledFrames, 1)) {
      if (p.name == "probe render") row.probeRenderWalkMs = p.ms;
      if (p.name == "shade") row.shadeWalkMs = p.ms;
    }
    for (const PassTiming& p : medianPasses(s.keptFrames, 1))
      if (p.name == "shade") row.shadeSkyKeptMs = p.ms;
    for (const PassTiming& p : medianPasses(s.tessellatedFrames, 1))
      if (p.name == "shade") row.shadeTessellatedMs = p.ms;
    row.outlines = s.r->silhouetteSpheres();
    rows.push_back(row);
    std::fprintf(stderr,
                 "  %3u objects: probe render %7.2f ms, shade %7.2f ms (the sky kept: %7.2f), frame %7.2f ms (walking the objects: "
                 "render %7.2f, shade %7.2f ms; every sphere tessellated: shade %7.2f ms, %u drawn as outlines)\n",
                 s.objects, row.probeRenderMs, row.shadeMs, row.shadeSkyKeptMs, row.frameMs, row.probeRenderWalkMs, row.shadeWalkMs,
                 row.shadeTessellatedMs, row.outlines);
  }
  if (temporary) std::filesystem::remove_all(dir);
  ctx.checkValidation("prism bench");
  return rows;
}

std::string formatObjectBench(const std::vector<ObjectBenchRow>& rows) {
  std::ostringstream s;
  char line[200];
  std::snprintf(line, sizeof line, "%8s %9s %6s %16s %9s %9s %18s %12s %16s %15s %15s %15s %18s %9s\n", "objects", "image", "probe",
                "probe render ms", "shade ms", "frame ms", "render / 8 objects", "shade / 8", "render, walk ms", "shade, walk ms",
                "shade, sky kept", "sky kept / 8", "shade, tessellated", "outlines");
  s << line;
  const ObjectBenchRow* eight = nullptr;
  for (const ObjectBenchRow& r : rows)
    if (r.objects == 8) eight = &r;
  for (const ObjectBenchRow& r : rows) {
    const std::string image = std::to_string(r.width) + "x" + std::to_string(r.height);
    std::snprintf(line, sizeof line, "%8u %9s %6u %16.2f %9.2f %9.2f %18.2f %12.2f %16.2f %15.2f %15.2f %15.2f %18.2f %9u\n", r.objects, image.c_str(),
                  r.probeSize, r.probeRenderMs, r.shadeMs, r.frameMs, r.renderPerEight, r.shadePerEight, r.probeRenderWalkMs, r.shadeWalkMs, r.shadeSkyKeptMs,
                  eight ? r.shadeSkyKeptMs / eight->shadeSkyKeptMs : 0.0, r.shadeTessellatedMs, r.outlines);
    s << line;
  }
  return s.str();
}

void writeObjectBench(const std::filesystem::path& dir, const std::vector<ObjectBenchRow>& rows) {
  requireDirectory(dir);
  std::ostringstream csv;
  csv << "objects,width,height,probe_size,probe_render_ms,shade_ms,frame_ms,probe_render_walk_ms,shade_walk_ms,shade_sky_kept_ms,render_per_8,shade_per_8,shade_tessellated_ms,outlines\n";
  nlohmann::json j = nlohmann::json::array();
  for (const ObjectBenchRow& r : rows) {
    csv << r.objects << "," << r.width << "," << r.height << "," << r.probeSize << "," << r.probeRenderMs << "," << r.shadeMs << ","
        << r.frameMs << "," << r.probeRenderWalkMs << "," << r.shadeWalkMs << "," << r.shadeSkyKeptMs << "," << r.renderPerEight << ","
        << r.shadePerEight << "," << r.shadeTessellatedMs << "," << r.outlines << "\n";
    j.push_back({{"objects", r.objects}, {"width", r.width}, {"height", r.height}, {"probeSize", r.probeSize},
                 {"probeRenderMs", r.probeRenderMs}, {"shadeMs", r.shadeMs}, {"frameMs", r.frameMs},
                 {"probeRenderWalkMs", r.probeRenderWalkMs}, {"shadeWalkMs", r.shadeWalkMs}, {"shadeSkyKeptMs", r.shadeSkyKeptMs},
                 {"renderPerEight", r.renderPerEight}, {"shadePerEight", r.shadePerEight},
                 {"shadeTessellatedMs", r.shadeTessellatedMs}, {"outlines", r.outlines}});
  }
  writeTextAtomically(dir / "object_bench.csv", "the benchmark results", csv.str());
  writeTextAtomically(dir / "object_bench.json", "the benchmark results", j.dump(1) + "\n");
}

}  // namespace prism
