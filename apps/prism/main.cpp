// prism: the command-line front end. Thin: parses arguments and calls the engine.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "io/paths.h"
#include "shared.h"
#include "tools/bake.h"
#include "tools/bench.h"
#include "tools/capture.h"
#include "tools/cli_checks.h"
#include "tools/fit_kernel.h"
#include "vk/check.h"

namespace {

// --bright: a texel count 0..PRISM_BRIGHT_CAPACITY, or "auto" (scaled with the source).
CLI::Option* addBrightOption(CLI::App* app, uint32_t& texels, const std::string& what) {
  return app
      ->add_option_function<std::string>(
          "--bright",
          [&texels](const std::string& v) {
            texels = v == "auto" ? prism::kBrightAuto : uint32_t(std::stoul(v));
          },
          what)
      ->check(CLI::IsMember({"auto"}) | CLI::Range(0u, unsigned(PRISM_BRIGHT_CAPACITY)));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"prism: dynamic environment mapping on Vulkan (compute probe + PBR shading)"};
  app.require_subcommand(1);

  prism::CaptureOptions capture;
  std::string clock;
  auto* cap = app.add_subcommand("capture", "render N frames headlessly, write the last one, print per-pass timings");
  cap->add_option("--scene", capture.scene.scene,
                  "scene file: JSON, or glTF 2.0 (.gltf, .glb); default: the demo scene in assets/scenes/dynamic.json")
      ->check(CLI::ExistingFile);
  cap->add_option("--env", capture.scene.env,
                  "glTF scenes: the environment (lat-long .hdr/.exr or OpenEXR cube); default: assets/env/studio_small_03_1k.hdr")
      ->check(CLI::ExistingFile);
  prism::cli::addProbeOption(cap, capture.scene.probe);
  cap->add_option("--frames", capture.frames, "frames to render at a fixed time step (default 1)")
      ->check(CLI::Range(1u, 100000u));
  cap->add_option("--dt", capture.timeStep, "time step in seconds (default 1/60)")->check(prism::cli::finiteRange(0.0, 3600.0));
  cap->add_option("--out", capture.out, "output image: .png (tone-mapped) or .exr (linear HDR)")->required();
  cap->add_option("--width", capture.render.width, "image width (default 1280)")->check(CLI::Range(1u, 16384u));
  cap->add_option("--height", capture.render.height, "image height (default 720)")->check(CLI::Range(1u, 16384u));
  cap->add_flag("--validate", capture.validate,
                "enable Vulkan validation and synchronization validation; any error fails the command");
  cap->add_option("--device", capture.device,
                  "Vulkan device: lavapipe (default), gpu, an index, or part of the name (or PRISM_DEVICE)");
  cap->add_option("--clock", clock, "timing clock: fenced or timestamps (default: fenced on CPU devices)")
      ->check(CLI::IsMember({"fenced", "timestamps"}));

  std::string captureMethod = "importance";
  cap->add_flag("--everything", capture.render.everything,
                "run every pass and prefilter level, not only what the scene's materials need (for comparison)");
  cap->add_option("--profile", capture.profile, "write per-frame, per-pass timings as a Chrome trace (.json, for Perfetto)");
  cap->add_option("--dump-probe", capture.dumpProbe, "also write the last frame's probe, prefiltered for the file: at OpenEXR's own pixel directions, with bake's sampling (OpenEXR cube, .exr)");
  cap->add_option("--method", captureMethod, "prefilter method: importance, kernel or quadrature (default importance)")
      ->check(CLI::IsMember({"importance", "kernel", "quadrature"}));
  cap->add_option("--samples", capture.render.samples, "importance samples per texel: level l >= 2 takes samples x growth^(l-1) (default 48)")
      ->check(CLI::Range(1u, 65536u));
  cap->add_option("--first-samples", capture.render.firstLevelSamples, "importance samples per texel at level 1 (0: --samples; default 24)")
      ->check(CLI::Range(0u, 65536u));
  cap->add_option("--growth", capture.render.sampleGrowth, "importance samples grow by this factor per level (default 2)")
      ->check(prism::cli::finiteRange(1.0, 4.0));
  addBrightOption(cap, capture.render.brightTexels,
                  "brightest probe texels integrated exactly by the prefilter, the rest sampled: a count (0: off) or auto "
                  "(default: m^2 / 128 for the list's faces of m = size / --bright-block, 128..1024); with blocks, a count of blocks");
  std::string brightBlock = "auto";
  cap->add_option("--bright-block", brightBlock,
                  "the bright list's entries: blocks of 1, 2 or 4 texels a side, or auto (default: 1 up to a 128^2 probe, 2 at 256^2, 4 "
                  "from 512^2, so that every filtered texel reads as many entries as at 128^2)")
      ->check(CLI::IsMember({"auto", "1", "2", "4"}))
      ->each([&capture](const std::string& v) { capture.render.brightBlock = v == "auto" ? prism::kBrightBlockAuto : uint32_t(std::stoul(v)); });
  cap->add_option("--levels", capture.render.levels, "prefiltered levels (default: the whole chain)")
      ->check(CLI::Range(1u, 16u));
  cap->add_option("--filter-slices", capture.render.filterSlices,
                  "the sharp prefiltered levels (those of at least 16 texels a side but the mirror) filtered 6 / N of their faces a "
                  "frame, in turn, where the probe is updated every frame: 1 (every level whole every frame), 2, 3 or 6 (default: the "
                  "scene's probe.filterSlices)")
      ->check(CLI::IsMember({1u, 2u, 3u, 6u}));
  bool noProbeTiles = false;
  cap->add_flag("--no-probe-tiles", noProbeTiles,
                "the probe's rays walk the top level over the objects (or test each) instead of their tile's objects (the same image; for comparison)")
      ->each([&capture](const std::string&) { capture.render.probeTiles = false; });
  bool everyProbeTexel = false;
  cap->add_flag("--every-probe-texel", everyProbeTexel,
                "the probe rendered and filtered every frame, every texel of it, also where nothing its rays meet has moved since "
                "its last update (the same image; for comparison)")
      ->each([&capture](const std::string&) { capture.render.probeKeepsTexels = false; });
  bool noSphereOutlines = false;
  cap->add_flag("--no-sphere-outlines", noSphereOutlines,
                "every sphere drawn as a tessellation, also where nothing else comes near it and the octagon around its outline "
                "would do (the same image; for comparison)");  // (applied with the other shading options, below)

  std::string fresnel = "exact", mode = "mix", correction = "none", lookup = "cube", shadowTechnique = "auto";
  bool noDispersion = false, noShadows = false;
  cap->add_option("--fresnel", fresnel, "Fresnel: exact (default) or schlick")->check(CLI::IsMember({"exact", "schlick"}));
  cap->add_option("--mode", mode, "mix (Fresnel-mixed, default), reflection or refraction alone")
      ->check(CLI::IsMember({"mix", "reflection", "refraction"}));
  cap->add_option("--correction", correction, "local correction of probe lookups: none (default), box, march or trace")
      ->check(CLI::IsMember({"none", "box", "march", "trace"}));
  cap->add_option("--lookup", lookup, "probe lookups in the cube (default) or a sphere map made from it")
      ->check(CLI::IsMember({"cube", "spheremap"}));
  cap->add_flag("--no-dispersion", noDispersion, "one IOR for all channels even where a material has dispersion");
  cap->add_flag("--no-shadows", noShadows, "direct lights cast no shadows (they do by default)");
  cap->add_option("--shadows", shadowTechnique,
                  "how the shading pass finds shadows: auto (default: the lights' shadow maps where every object is opaque, "
                  "else shadow rays), rays (through the scene) or map; the probe render and the reference trace rays")
      ->check(CLI::IsMember({"auto", "rays", "map"}));
  cap->add_option("--shadow-map-size", capture.render.shading.shadowMapSize,
                  "shadow maps: texels per side of each view of a light (default 0: from the image, the smallest power of two "
                  "at least half its larger side, 256..4096; 1024 at 1280x720)")
      ->check(CLI::Range(0u, 8192u));
  std::string tonemap = "fused";
  cap->add_option("--tonemap", tonemap,
                  "fused (default: the tone map runs in the shading pass where only the display image is read: a PNG output, "
                  "no --compare-reference, no BLEND material) or pass (its own pass, always)")
      ->check(CLI::IsMember({"fused", "pass"}));
  std::string sky = "kept";
  cap->add_option("--sky", sky,
                  "kept (default: a still camera's sky is drawn once and copied in at the start of each later frame, its draw "
                  "left out) or drawn (every frame, where no opaque object is: what a moving camera costs; the same image)")
      ->check(CLI::IsMember({"kept", "drawn"}));
  cap->add_flag("--reference", capture.render.reference, "render the reference instead (ray traced, no probe)");
  cap->add_flag("--compare-reference", capture.compareReference,
                "also render the reference and print the capture's image error against it");
  cap->add_option("--reference-samples", capture.render.referenceSamples,
                  "reference: rays per strategy (GGX, cosine, environment) where a path ends on a rough or diffuse surface (default 320)")
      ->check(CLI::Range(1u, 65536u));
  cap->add_option("--reference-out", capture.referenceOut, "with --compare-reference: write the reference image here");

  prism::BakeOptions bake;
  std::string bakeMethod = "quadrature";
  auto* bk = app.add_subcommand("bake", "prefilter a distant environment offline into a mip-mapped OpenEXR cube map");
  bk->add_option("--env", bake.env, "environment: lat-long .hdr/.exr or an OpenEXR cube map")->required()->check(CLI::ExistingFile);
  bk->add_option("--size", bake.size, "face size of the output (a power of two)")->required()->check(CLI::Range(1u, 16384u));
  bk->add_option("--levels", bake.levels, "prefiltered levels (default: the whole chain)")->check(CLI::Range(1u, 16u));
  bk->add_option("--method", bakeMethod, "prefilter method: quadrature, importance or kernel (default: quadrature)")
      ->check(CLI::IsMember({"importance", "kernel", "quadrature"}));
  bk->add_option("--kappa", bake.kappa, "quadrature: largest cell radius over its distance from the lobe, at levels with alpha >= 0.05 (default 0.3)")
      ->check(CLI::Range(0.01f, 1.0f));
  bk->add_option("--samples", bake.samples, "importance: samples per texel at level 1 (default 256)")->check(CLI::Range(1u, 65536u));
  bk->add_option("--growth", bake.sampleGrowth, "importance: samples grow by this factor per level (default 4)")
      ->check(prism::cli::finiteRange(1.0, 4.0));
  addBrightOption(bk, bake.brightTexels,
                  "importance: brightest environment texels integrated exactly, the rest sampled: a count (0: off) or "
                  "auto (size^2 / 128, 128..1024; default 1024)");
  bk->add_option("--out", bake.out, "output OpenEXR cube map (.exr)")->required();
  bk->add_flag("--validate", bake.validate, "enable Vulkan validation and synchronization validation");
  bk->add_flag("--warm-up", bake.warmUp, "filter once untimed before the timed run (timings without first-touch costs; twice the work)");
  bk->add_option("--device", bake.device, "Vulkan device (see capture --help)");

  prism::FitKernelOptions fit;
  auto* fk = app.add_subcommand("fit-kernel", "fit the fixed-kernel prefilter's taps offline (writes the table the kernel method reads)");
  fk->add_option("--env", fit.env, "training environment (lat-long or OpenEXR cube)")->required()->check(CLI::ExistingFile);
  fk->add_option("--taps", fit.taps, "taps per level (default 32)")->check(CLI::Range(1u, 1024u));
  fk->add_option("--train-size", fit.trainSize, "face size the training environment is reduced to (default 64)")
      ->check(CLI::Range(4u, 1024u));
  fk->add_option("--directions", fit.directions, "output directions fitted per level and training size (default 512)")->check(CLI::Range(16u, 100000u));
  fk->add_option("--min-levels", fit.minLevels, "smallest chain length (default 2)")->check(CLI::Range(2u, 16u));
  fk->add_option("--max-levels", fit.maxLevels, "largest chain length (default 11, a 1024 probe)")->check(CLI::Range(2u, 16u));
  fk->add_option("--out", fit.out, "output table (default: assets/kernels/ggx_kernel.json)");

  prism::BenchOptions bench;
  auto* bn = app.add_subcommand("bench", "speed against error: the prefilter sweep (time per level next to its error against the CPU reference)");
  bn->add_flag("--quick", bench.quick, "fewer settings and smaller sizes (under a minute)");
  bn->add_option("--out-dir", bench.outDir, "write prefilter_bench.csv and .json here");
  bn->add_option("--runs", bench.runs, "timed runs per setting, median reported (default 5)")->check(CLI::Range(1u, 1000u));
  bn->add_option("--device", bench.device, "Vulkan device (see capture --help)");
  bn->add_option("--settings", bench.settings,
                 "prefilter settings to sweep instead of the built-in list (the baseline still runs first): "
                 "importance:[FIRST/]SAMPLES[xGROWTH][+BRIGHT[@BLOCK]] (FIRST: level 1's own count; BLOCK: the bright list's blocks, 1, 2 "
                 "or 4 texels a side, default the frame's) or kernel, e.g. importance:64x2+64, importance:24/48x2+auto, importance:24/48x2+512@1")
      ->delimiter(',');
  bn->add_option("--source-size", bench.sourceSize, "prefilter sweep: source face size (default 64, --quick 32)")
      ->check(CLI::IsMember({16u, 32u, 64u, 128u, 256u}));
  bn->add_option("--output-size", bench.outputSize, "prefilter sweep: output face size (default 32, --quick 16)")
      ->check(CLI::IsMember({4u, 8u, 16u, 32u, 64u, 128u, 256u}));
  bn->add_option("--scene", bench.sceneFiles, "scene sweep: these scene files (JSON, .gltf, .glb) instead of the demo scenes; slicing: the first instead of the dynamic demo; startup: these instead of the demo and the materials scene")
      ->check(CLI::ExistingFile);
  bn->add_option("--env", bench.env, "scene sweep: the environment of glTF scenes (default: the studio HDR)")->check(CLI::ExistingFile);
  std::string benchPart = "all";
  bn->add_option("--part", benchPart, "prefilter, scenes, objects (cost against the scene's object count), floors (each pass against this device's floor), "
                 "slicing (a time-sliced probe against updating it every frame: time and image), startup (a renderer's pipelines and first "
                 "frame, specialized before the driver and by it) or all (default)")
      ->check(CLI::IsMember({"prefilter", "scenes", "objects", "floors", "slicing", "startup", "all"}));

  CLI11_PARSE(app, argc, argv);

  try {
    if (cap->parsed()) {
      if (capture.scene.scene.empty()) capture.scene.scene = prism::defaultScenePath();
      if (clock == "fenced") capture.clock = prism::TimingClock::Fenced;
      if (clock == "timestamps") capture.clock = prism::TimingClock::Timestamps;
      capture.render.method = prism::parseMethod(captureMethod);
      const uint32_t mapSize = capture.render.shading.shadowMapSize;
      capture.render.shading = prism::parseShadingOptions(fresnel, mode, correction, lookup, !noDispersion, !noShadows, shadowTechnique);
      capture.render.shading.shadowMapSize = mapSize;
      capture.fuseTonemap = tonemap == "fused";
      capture.render.shading.keepStillSky = sky == "kept";
      capture.render.shading.sphereSilhouettes = !noSphereOutlines;
      prism::CaptureReport report = prism::runCapture(capture);
      std::printf("wrote %s (%ux%u)\n%s", capture.out.c_str(), capture.render.width, capture.render.height,
                  prism::formatReport(report).c_str());
    }
    if (fk->parsed()) {
      prism::reference::KernelTable table = prism::runFitKernel(fit);
      std::printf("wrote %s (%u taps, chains of %u..%u levels)\n%s", fit.out.c_str(), fit.taps, fit.minLevels,
                  fit.maxLevels, prism::formatFitReport(table).c_str());
    }
    if (bn->parsed()) prism::runBench(bench, benchPart);
    if (bk->parsed()) {
      bake.method = prism::parseMethod(bakeMethod);
      prism::BakeReport report = prism::runBake(bake);
      std::printf("wrote %s (%u per face, %zu levels)\n%s", bake.out.c_str(), bake.size, report.roughness.size(),
                  prism::formatBakeReport(report).c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "prism: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
