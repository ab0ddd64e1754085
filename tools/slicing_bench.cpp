#include "tools/slicing_bench.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "base/atomic_file.h"
#include "base/error.h"
#include "base/stats.h"
#include "frame/renderer.h"
#include "io/image_compare.h"
#include "io/paths.h"
#include "tools/scene_input.h"
#include "vk/check.h"

namespace prism {
namespace {

// Whether a pass is probe work (what a time-sliced probe spreads over its cycle).
bool probePass(const std::string& name) {
  for (const char* prefix : {"probe ", "bright split", "cells", "prefilter ", "irradiance"})
    if (name.rfind(prefix, 0) == 0) return true;
  return false;
}

struct Run {
  Scene scene;  // (the renderer keeps a reference: it lives here)
  std::unique_ptr<Renderer> renderer;
  SlicingBenchRow row;
  std::vector<double> frame, probe;
  std::vector<double> rmse;
};

}  // namespace

std::vector<SlicingBenchRow> runSlicingBench(const SlicingBenchOptions& options) {
  ContextOptions co;
  co.device = options.device;
  Context ctx(co);
  const Scene base = loadSceneInput({options.scene.empty() ? defaultScenePath() : options.scene, {}, {}});
  RenderSettings settings;
  settings.width = options.quick ? 320 : 1280;
  settings.height = options.quick ? 180 : 720;
  // Whole cycles of the slowest slicing (6 frames) past the first frame (a full update): four, one quick.
  const uint32_t frames = options.quick ? 7 : 25;
  const double dt = 1.0 / 60.0;
  std::vector<std::unique_ptr<Run>> runs;
  // (faces rendered a frame, frames the sharp levels' faces are filtered over): the first, every
  // frame whole, is what the others are held to.
  using Setting = std::pair<uint32_t, uint32_t>;
  const std::vector<Setting> all = options.quick ? std::vector<Setting>{{6u, 1u}, {2u, 1u}, {6u, 3u}}
                                                 : std::vector<Setting>{{6u, 1u}, {1u, 1u}, {2u, 1u}, {3u, 1u}, {6u, 2u}, {6u, 3u}, {6u, 6u}};
  for (const auto& [faces, slices] : all) {
    auto run = std::make_unique<Run>();
    run->scene = base;
    run->scene.probe.update = faces == 6 ? ProbeSettings::Update::EveryFrame : ProbeSettings::Update::TimeSliced;
    run->scene.probe.facesPerFrame = faces;
    run->scene.probe.filterSlices = slices;
    RenderSettings own = settings;
    own.filterSlices = slices;
    run->renderer = std::make_unique<Renderer>(ctx, run->scene, own);
    run->row.setting = faces != 6 ? "sliced " + std::to_string(faces) + "/frame"
                       : slices == 1 ? "every frame"
                                     : "sharp levels /" + std::to_string(slices);
    run->row.facesPerFrame = faces;
    run->row.filterSlices = slices;
    run->row.frames = frames - 1;
    run->row.width = settings.width;
    run->row.height = settings.height;
    run->row.probeSize = run->renderer->probeSize();
    runs.push_back(std::move(run));
  }
  // The settings take turns frame by frame (a burst of load on the shared host spreads over all).
  for (uint32_t f = 0; f < frames; ++f) {
    ImageData reference;
    for (auto& run : runs) {
      const FrameTiming t = run->renderer->renderFrame(f * dt, TimingClock::Fenced);
      ImageData image = run->renderer->readDisplay();
      if (run.get() == runs.front().get()) reference = std::move(image);
      else {
        const ImageError e = compareImages(image, reference);  // (display values: RMSE and largest difference)
        run->rmse.push_back(e.rmse);
        run->row.worstPixel = std::max(run->row.worstPixel, e.maxAbs);
      }
      if (f == 0) continue;  // pipeline compilation and first touches: not timed
      double all = 0.0, probe = 0.0;
      bool filtered = false;
      for (const PassTiming& p : t.passes) {
        if (p.skipped) continue;
        all += p.ms;
        if (probePass(p.name)) probe += p.ms;
        if (p.name == "irradiance SH") filtered = true;
      }
      run->frame.push_back(all);
      run->probe.push_back(probe);
      run->row.filterFrames += filtered ? 1u : 0u;
    }
  }
  std::vector<SlicingBenchRow> rows;
  for (auto& run : runs) {
    SlicingBenchRow& r = run->row;
    r.meanFrameMs = mean(run->frame);
    r.worstFrameMs = largest(run->frame);
    r.meanProbeMs = mean(run->probe);
    r.worstProbeMs = largest(run->probe);
    r.meanRmse = mean(run->rmse);
    r.worstRmse = largest(run->rmse);
    rows.push_back(r);
    std::fprintf(stderr, "  %-16s frame %7.2f ms mean, %7.2f worst; probe %6.2f / %6.2f ms; display RMSE %.5f worst\n", r.setting.c_str(),
                 r.meanFrameMs, r.worstFrameMs, r.meanProbeMs, r.worstProbeMs, r.worstRmse);
  }
  ctx.checkValidation("prism bench");
  return rows;
}

std::string formatSlicingBench(const std::vector<SlicingBenchRow>& rows) {
  std::ostringstream s;
  char line[256];
  std::snprintf(line, sizeof line, "%-16s %9s %6s %7s %8s %10s %11s %10s %11s %10s %11s %11s %s\n", "probe update", "image", "probe",
                "frames", "filters", "frame ms", "worst frame", "probe ms", "worst probe", "mean RMSE", "worst RMSE", "worst pixel",
                "within 1/255");
  s << line;
  for (const SlicingBenchRow& r : rows) {
    const std::string image = std::to_string(r.width) + "x" + std::to_string(r.height);
    const bool sliced = r.facesPerFrame != 6 || r.filterSlices != 1;
    std::snprintf(line, sizeof line, "%-16s %9s %6u %7u %8u %10.2f %11.2f %10.2f %11.2f %10.5f %11.5f %11.4f %s\n", r.setting.c_str(),
                  image.c_str(), r.probeSize, r.frames, r.filterFrames, r.meanFrameMs, r.worstFrameMs, r.meanProbeMs, r.worstProbeMs,
                  r.meanRmse, r.worstRmse, r.worstPixel, !sliced ? "(reference)" : r.worstRmse <= kSlicingTolerance ? "yes" : "no");
    s << line;
  }
  s << "(display RMSE: each frame's tone-mapped sRGB image against the same frame with the probe updated every\n"
       " frame, over every frame of the sequence; times: every pass of a frame summed, fenced host clock,\n"
       " the first frame not timed)\n";
  return s.str();
}

void writeSlicingBench(const std::filesystem::path& dir, const std::vector<SlicingBenchRow>& rows) {
  requireDirectory(dir);
  std::ostringstream csv;
  csv << "setting,faces_per_frame,frames,width,height,probe_size,filter_frames,mean_frame_ms,worst_frame_ms,mean_probe_ms,"
         "worst_probe_ms,mean_display_rmse,worst_display_rmse,worst_pixel,filter_slices\n";
  nlohmann::json j = nlohmann::json::array();
  for (const SlicingBenchRow& r : rows) {
    csv << r.setting << "," << r.facesPerFrame << "," << r.frames << "," << r.width << "," << r.height << "," << r.probeSize << ","
        << r.filterFrames << "," << r.meanFrameMs << "," << r.worstFrameMs << "," << r.meanProbeMs << "," << r.worstProbeMs << ","
        << r.meanRmse << "," << r.worstRmse << "," << r.worstPixel << "," << r.filterSlices << "\n";
    j.push_back({{"setting", r.setting}, {"facesPerFrame", r.facesPerFrame}, {"frames", r.frames}, {"width", r.width},
                 {"height", r.height}, {"probeSize", r.probeSize}, {"filterFrames", r.filterFrames}, {"meanFrameMs", r.meanFrameMs},
                 {"worstFrameMs", r.worstFrameMs}, {"meanProbeMs", r.meanProbeMs}, {"worstProbeMs", r.worstProbeMs},
                 {"meanDisplayRmse", r.meanRmse}, {"worstDisplayRmse", r.worstRmse}, {"worstPixel", r.worstPixel},
                 {"filterSlices", r.filterSlices}, {"tolerance", kSlicingTolerance}});
  }
  writeTextAtomically(dir / "slicing_bench.csv", "the benchmark results", csv.str());
  writeTextAtomically(dir / "slicing_bench.json", "the benchmark results", j.dump(1) + "\n");
}

}  // namespace prism
