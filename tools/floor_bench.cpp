#include "tools/floor_bench.h"

#include <chrono>
#include <cstdio>
#include <map>
#include <span>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "base/atomic_file.h"
#include "base/error.h"
#include "base/stats.h"
#include "frame/profile.h"
#include "frame/renderer.h"
#include "io/paths.h"
#include "scene/scene.h"
#include "shared.h"
#include "vk/barriers.h"
#include "vk/commands.h"
#include "vk/pipeline.h"
#include "vk/resources.h"

namespace prism {
namespace {

constexpr VkPipelineStageFlags2 kCompute = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;

// The median over `runs` of recording into one command buffer and submitting it, fenced (after
// one run that is not counted: first touches, pipeline first use).
template <class Record>
double medianMs(CommandRunner& runner, uint32_t runs, Record record) {
  std::vector<double> ms;
  for (uint32_t i = 0; i <= runs; ++i) {
    VkCommandBuffer cmd = runner.begin();
    record(cmd);
    const auto t0 = std::chrono::steady_clock::now();
    runner.submitAndWait();
    if (i > 0) ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  return median(ms);
}

// Each renderer's pass medians over `runs` frames after two untimed ones, by name, the renderers
// taking turns frame by frame (the host's load falls on all alike). The frames are a sixtieth of a
// second apart, the last at `time`: the scene moves from one to the next as in a capture (a probe
// render keeps what nothing that moved reaches: RenderSettings::probeKeepsTexels).
std::vector<std::map<std::string, double>> passTimes(std::span<Renderer* const> renderers, uint32_t runs, double time) {
  std::vector<std::vector<FrameTiming>> frames(renderers.size());
  // Two untimed frames: the first compiles and touches; the second, a still camera's, draws the
  // sky that the later frames copy in (SkyCache).
  for (uint32_t i = 0; i < runs + 2; ++i)
    for (size_t k = 0; k < renderers.size(); ++k)
      frames[k].push_back(renderers[k]->renderFrame(time - double(runs + 1 - i) / 60.0, TimingClock::Fenced));
  std::vector<std::map<std::string, double>> medians(renderers.size());
  for (size_t k = 0; k < renderers.size(); ++k)
    for (const PassTiming& p : medianPasses(frames[k], 2))
      if (p.runs > 0) medians[k][p.name] = p.ms;
  return medians;
}
std::map<std::string, double> passTimes(Renderer& renderer, uint32_t runs, double time) {
  Renderer* const one[] = {&renderer};
  return passTimes(one, runs, time).front();
}

struct Floors {
  double submitMs = 0.0, dispatchMs = 0.0, storeNs = 0.0, sampleNs = 0.0;
  std::map<uint32_t, double> rayNs;  // by sphere count
};

// The compute floors over a cube of n² faces; rays against each of `sphereCounts` spheres.
Floors measureFloors(const Context& ctx, uint32_t n, uint32_t runs, const std::vector<uint32_t>& sphereCounts,
                            std::vector<FloorRow>& rows) {
  CommandRunner runner(ctx);
  const Shader shader = loadShader(ctx, "floor.comp");
  const std::array<uint32_t, 3> group{PRISM_FLOOR_GROUP, PRISM_FLOOR_GROUP, 1};
  Program store = createComputeProgram(ctx, shader, sizeof(gpu::FloorPush), group, {PRISM_FLOOR_STORE});
  Program sample = createComputeProgram(ctx, shader, sizeof(gpu::FloorPush), group, {PRISM_FLOOR_SAMPLE});
  Program rays = createComputeProgram(ctx, shader, sizeof(gpu::FloorPush), group, {PRISM_FLOOR_RAYS});
  ImageDesc td;
  td.format = VK_FORMAT_R16G16B16A16_SFLOAT;
  td.width = td.height = n;
  td.arrayLayers = 6;
  td.usage = VK_IMAGE_USAGE_STORAGE_BIT;
  Image target = createImage(ctx, td);
  ImageDesc sd;
  sd.format = VK_FORMAT_R16G16B16A16_SFLOAT;
  sd.width = sd.height = n;
  sd.cube = true;
  sd.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  Image source = createImage(ctx, sd);
  UniqueSampler sampler = createSampler(ctx, {});
  uint32_t maxSpheres = 1;
  for (uint32_t k : sphereCounts) maxSpheres = std::max(maxSpheres, k);
  Buffer spheres = createBuffer(ctx, maxSpheres * sizeof(glm::vec4), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, MemoryUse::Upload);
  std::mt19937 rng(14);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  for (uint32_t k = 0; k < maxSpheres; ++k)  // in a shell 2 to 7 out, as the bench's scenes
    static_cast<glm::vec4*>(spheres.mapped)[k] = glm::vec4(glm::normalize(glm::vec3(u(rng), u(rng), u(rng)) + 1e-3f) * (4.5f + 2.5f * u(rng)), 0.5f);

  {  // The source's contents do not matter, but they are defined; the target is written in GENERAL.
    VkCommandBuffer cmd = runner.begin();
    pipelineBarrier(cmd, {}, {imageBarrier(source.image, state::undefined, state::clearDst), imageBarrier(target.image, state::undefined, state::computeWrite)});
    const VkClearColorValue grey{{0.5f, 0.5f, 0.5f, 1.0f}};
    const VkImageSubresourceRange all{VK_IMAGE_ASPECT_COLOR_BIT, 0, VK_REMAINING_MIP_LEVELS, 0, VK_REMAINING_ARRAY_LAYERS};
    vkCmdClearColorImage(cmd, source.image, VK_IMAGE_LAYOUT_TRANSFER_DST_OPTIMAL, &grey, 1, &all);
    pipelineBarrier(cmd, {}, {imageBarrier(source.image, state::clearDst, state::computeRead)});
    runner.submitAndWait();
  }
  const auto writeAfterWrite = imageBarrier(target.image, state::computeWrite, state::computeWrite);
  auto dispatch = [&](VkCommandBuffer cmd, const Program& p, gpu::FloorPush push) {
    bindProgram(ctx, cmd, p,
                {Bind::storage(PRISM_BIND_TARGET, target.view), Bind::sampled(PRISM_BIND_ENV, source.view, sampler),
                 Bind::buf(PRISM_BIND_OBJECTS, spheres.buffer)});
    pushConstants(cmd, p, push);
    vkCmdDispatch(cmd, groupCount(push.size, PRISM_FLOOR_GROUP), groupCount(push.size, PRISM_FLOOR_GROUP), 6);
    pipelineBarrier(cmd, {}, {writeAfterWrite});
  };
  Floors f;
  f.submitMs = medianMs(runner, runs, [](VkCommandBuffer) {});
  rows.push_back({"submit and wait (empty)", 0, 1, f.submitMs, f.submitMs * 1e6});
  const uint32_t kDispatches = 64;
  const double many = medianMs(runner, runs, [&](VkCommandBuffer cmd) {
    for (uint32_t i = 0; i < kDispatches; ++i) dispatch(cmd, store, {0u, 0u, 0.0f, 0u});
  });
  f.dispatchMs = std::max(0.0, many - f.submitMs) / kDispatches;
  rows.push_back({"dispatch (empty; with its barrier)", 0, kDispatches, many, f.dispatchMs * 1e6});
  const uint64_t texels = 6ull * n * n;
  auto perTexel = [&](double ms) { return std::max(0.0, ms - f.submitMs - f.dispatchMs) * 1e6 / double(texels); };
  const double storeMs = medianMs(runner, runs, [&](VkCommandBuffer cmd) { dispatch(cmd, store, {n, 0u, 0.0f, 0u}); });
  f.storeNs = perTexel(storeMs);
  rows.push_back({"texel store (rgba16f)", n, texels, storeMs, f.storeNs});
  const double sampleMs = medianMs(runner, runs, [&](VkCommandBuffer cmd) { dispatch(cmd, sample, {n, 0u, 0.0f, 0u}); });
  f.sampleNs = std::max(0.0, perTexel(sampleMs) - f.storeNs);
  rows.push_back({"cube sample (trilinear, rgba16f)", n, texels, sampleMs, f.sampleNs});
  for (uint32_t k : sphereCounts) {
    const double ms = medianMs(runner, runs, [&](VkCommandBuffer cmd) { dispatch(cmd, rays, {n, k, 0.0f, 0u}); });
    f.rayNs[k] = std::max(0.0, perTexel(ms) - f.storeNs);
    rows.push_back({"ray against " + std::to_string(k) + " sphere" + (k == 1 ? "" : "s"), n, texels, ms, f.rayNs[k]});
  }
  return f;
}

}  // namespace

std::vector<FloorRow> measureComputeFloors(const Context& ctx, uint32_t faceSize, uint32_t runs, const std::vector<uint32_t>& sphereCounts) {
  std::vector<FloorRow> rows;
  measureFloors(ctx, faceSize, runs, sphereCounts, rows);
  return rows;
}

FloorBench runFloorBench(const FloorBenchOptions& options) {
  ContextOptions co;
  co.device = options.device;
  Context ctx(co);
  FloorBench bench;
  const Scene demo = loadScene(assetDirectory() / "scenes" / "dynamic.json");
  uint32_t seen = 0;  // what the probe traces: every object but the hero
  for (const Object& o : demo.objects) seen += o.hero ? 0u : 1u;
  RenderSettings settings;
  settings.width = bench.width = options.quick ? 320 : 1280;
  settings.height = bench.height = options.quick ? 180 : 720;
  const double time = 1.0;
  std::map<std::string, double> passes, fused, skyDrawn, everyTexel, empty;
  uint32_t levels = 0;
  {
    // The frame as `--tonemap pass` and an EXR capture run it, and as a PNG capture does, the tone
    // map fused into the shading pass; and that again with the sky drawn every frame, as a moving
    // camera has it (the demo's camera is still: its sky is copied in, ShadingOptions::keepStillSky).
    // And fused with every texel of the probe rendered every frame (not only those that what
    // moved may change).
    RenderSettings fusing = settings, drawing = settings, every = settings;
    fusing.fuseTonemap = drawing.fuseTonemap = every.fuseTonemap = true;
    drawing.shading.keepStillSky = false;
    every.probeKeepsTexels = false;
    Renderer r(ctx, demo, settings), rf(ctx, demo, fusing), rd(ctx, demo, drawing), re(ctx, demo, every);
    bench.probeSize = r.probeSize();
    levels = mipCount(bench.probeSize);
    Renderer* const all[] = {&r, &rf, &rd, &re};
    const auto times = passTimes(all, options.runs, time);
    passes = times[0];
    fused = times[1];
    skyDrawn = times[2];
    everyTexel = times[3];
  }
  {
    Scene sky = demo;  // nothing in it: the shading pass draws the sky alone
    sky.objects.clear();
    RenderSettings drawing = settings;
    drawing.shading.keepStillSky = false;  // (drawn, not copied in)
    Renderer r(ctx, sky, drawing);
    empty = passTimes(r, options.runs, time);
  }
  const uint32_t n = bench.probeSize;
  const Floors f = measureFloors(ctx, n, options.runs, {1u, seen, 32u}, bench.floors);
  bench.floors.push_back({"fragment: the sky alone (a cube sample a pixel)", 0, uint64_t(bench.width) * bench.height, empty["shade"],
                          empty["shade"] * 1e6 / (double(bench.width) * bench.height)});

  // Each pass against the floor of its count of work: one submit (the fenced clock's), its
  // dispatches, and per texel what it cannot do without.
  const double cube = 6.0 * n * n, pixels = double(bench.width) * bench.height;
  auto compute = [&](double dispatches, double texels, double nsPerTexel) {
    return f.submitMs + dispatches * f.dispatchMs + texels * nsPerTexel * 1e-6;
  };
  for (const auto& [name, ms] : passes) {
    PassFloorRow row{name, ms, "a submit and a dispatch", compute(1, 0, 0)};
    if (name == "probe render") {
      row.floor = "a ray a texel against " + std::to_string(seen) + " spheres and a store";
      row.floorMs = compute(1, cube, f.storeNs + f.rayNs.at(seen));
    } else if (name == "probe mips") {
      double texels = 0.0;
      for (uint32_t l = 1; l < levels; ++l) texels += 6.0 * double(n >> l) * double(n >> l);
      row.floor = "a cube sample and a store a texel and a dispatch a level";
      row.floorMs = compute(levels - 1, texels, f.storeNs + f.sampleNs);
    } else if (name == "bright split") {
      row.floor = "a cube sample a texel of the probe";
      row.floorMs = compute(1, cube, f.sampleNs);
    } else if (name.rfind("prefilter ", 0) == 0) {
      const uint32_t l = uint32_t(std::stoul(name.substr(10)));
      row.floor = "a cube sample and a store a texel of the level";
      row.floorMs = compute(1, 6.0 * double(n >> l) * double(n >> l), f.storeNs + f.sampleNs);
    } else if (name == "shade") {
      row.floor = "the sky alone (a cube sample a pixel)";
      row.floorMs = empty["shade"];
    } else if (name == "tonemap") {
      row.floor = "a store a pixel";
      row.floorMs = compute(1, pixels, f.storeNs);
    }
    bench.passes.push_back(row);
  }
  // The frame both ways: its passes summed.
  auto sum = [](const std::map<std::string, double>& m) {
    double total = 0.0;
    for (const auto& [name, ms] : m) total += ms;
    return total;
  };
  bench.passes.push_back({"shade (tone map fused)", fused["shade"], "the sky alone (a cube sample a pixel)", empty["shade"]});
  bench.passes.push_back({"shade (moving camera)", skyDrawn["shade"], "the sky alone (a cube sample a pixel)", empty["shade"]});
  bench.passes.push_back({"probe render (every texel)", everyTexel["probe render"],
                          "a ray a texel against " + std::to_string(seen) + " spheres and a store",
                          compute(1, cube, f.storeNs + f.rayNs.at(seen))});
  bench.frames = {{"the tone map in its own pass (an EXR capture or --tonemap pass)", sum(passes)},
                  {"the tone map fused into the shading pass (a PNG capture)", sum(fused)},
                  {"fused, the sky drawn every frame (a moving camera's)", sum(skyDrawn)},
                  {"fused, every texel of the probe rendered every frame", sum(everyTexel)}};
  ctx.checkValidation("prism bench");
  return bench;
}

std::string formatFloorBench(const FloorBench& b) {
  std::ostringstream s;
  char line[256];
  std::snprintf(line, sizeof line, "%-48s %6s %10s %10s %12s\n", "floor", "face", "count", "ms", "ns / item");
  s << line;
  for (const FloorRow& r : b.floors) {
    std::snprintf(line, sizeof line, "%-48s %6u %10llu %10.3f %12.2f\n", r.work.c_str(), r.size, (unsigned long long)r.count, r.ms,
                  r.nsPerItem);
    s << line;
  }
  s << "(per item: above the submit and the dispatch; a dispatch: above the submit)\n";
  std::snprintf(line, sizeof line, "\n%-22s %9s %10s %7s  %s  (the dynamic demo, %ux%u, probe %u²)\n", "pass", "ms", "floor ms",
                "x floor", "the floor's work", b.width, b.height, b.probeSize);
  s << line;
  for (const PassFloorRow& r : b.passes) {
    if (r.floorMs > 0.0)
      std::snprintf(line, sizeof line, "%-22s %9.3f %10.3f %7.1f  %s\n", r.pass.c_str(), r.ms, r.floorMs, r.ms / r.floorMs, r.floor.c_str());
    else
      std::snprintf(line, sizeof line, "%-22s %9.3f %10s %7s  %s\n", r.pass.c_str(), r.ms, "", "", r.floor.c_str());
    s << line;
  }
  for (const auto& [how, ms] : b.frames) {
    std::snprintf(line, sizeof line, "%-22s %9.3f  %s\n", "frame", ms, ("its passes summed: " + how).c_str());
    s << line;
  }
  return s.str();
}

void writeFloorBench(const std::filesystem::path& dir, const FloorBench& b) {
  requireDirectory(dir);
  std::ostringstream csv;
  csv << "kind,name,face_size,count,ms,ns_per_item,floor_ms,floor_work\n";
  nlohmann::json floors = nlohmann::json::array(), passes = nlohmann::json::array();
  for (const FloorRow& r : b.floors) {
    csv << "floor,\"" << r.work << "\"," << r.size << "," << r.count << "," << r.ms << "," << r.nsPerItem << ",,\n";
    floors.push_back({{"work", r.work}, {"faceSize", r.size}, {"count", r.count}, {"ms", r.ms}, {"nsPerItem", r.nsPerItem}});
  }
  for (const PassFloorRow& r : b.passes) {
    csv << "pass,\"" << r.pass << "\",,," << r.ms << ",," << r.floorMs << ",\"" << r.floor << "\"\n";
    passes.push_back({{"pass", r.pass}, {"ms", r.ms}, {"floorMs", r.floorMs}, {"floorWork", r.floor}});
  }
  nlohmann::json frames = nlohmann::json::array();
  for (const auto& [how, ms] : b.frames) {
    csv << "frame,\"" << how << "\",,," << ms << ",,,\"its passes summed\"\n";
    frames.push_back({{"frame", how}, {"ms", ms}});
  }
  const nlohmann::json j = {{"width", b.width}, {"height", b.height}, {"probeSize", b.probeSize},
                            {"floors", floors}, {"passes", passes}, {"frames", frames}};
  writeTextAtomically(dir / "floor_bench.csv", "the benchmark results", csv.str());
  writeTextAtomically(dir / "floor_bench.json", "the benchmark results", j.dump(1) + "\n");
}

}  // namespace prism
