// prism-view: the interactive viewer. Thin: parses arguments and runs the viewer.
#include <CLI/CLI.hpp>
#include <cstdio>
#include <cstdlib>

#include "io/paths.h"
#include "tools/cli_checks.h"
#include "viewer.h"

#ifndef PRISM_SHADER_SOURCE_DIR
#error "PRISM_SHADER_SOURCE_DIR must be defined by the build"
#endif
#ifndef PRISM_GLSLANG
#error "PRISM_GLSLANG must be defined by the build"
#endif

int main(int argc, char** argv) {
  CLI::App app{"prism-view: dynamic environment mapping in a window (orbit camera, live per-pass timings)"};
  prism::view::ViewerOptions options;
  double dt = 0.0;
  app.add_option("scene", options.scene.scene, "scene file: JSON or glTF 2.0 (.gltf, .glb); default: the demo scene, as for prism capture")
      ->check(CLI::ExistingFile);
  app.add_option("--env", options.scene.env, "glTF scenes: the environment (default: assets/env/studio_small_03_1k.hdr)")
      ->check(CLI::ExistingFile);
  prism::cli::addProbeOption(&app, options.scene.probe);
  app.add_flag("--validate", options.validate,
               "enable Vulkan validation and synchronization validation; any error makes the exit status non-zero");
  app.add_option("--device", options.device,
                 "Vulkan device: lavapipe (default), gpu, an index, or part of the name (or PRISM_DEVICE)");
  app.add_option("--width", options.width, "initial window width (default 1280)")->check(CLI::Range(1u, 16384u));
  app.add_option("--height", options.height, "initial window height (default 720)")->check(CLI::Range(1u, 16384u));
  auto* frames = app.add_option("--frames", options.frames, "render N frames, then exit (for tests)")
                     ->check(CLI::Range(1u, 10000000u));
  app.add_option("--screenshot", options.screenshot, "with --frames: write the last presented frame (.png)")->needs(frames);
  app.add_option("--profile", options.profile, "write per-frame, per-pass timings as a Chrome trace (.json, for Perfetto)");
  auto* step = app.add_option("--dt", dt, "fixed time step per frame in seconds (default: real time)")
                   ->check(prism::cli::finiteRange(0.0, 3600.0));
  CLI11_PARSE(app, argc, argv);

  if (options.scene.scene.empty()) options.scene.scene = prism::defaultScenePath();
  if (step->count()) options.timeStep = dt;
  options.glslang = PRISM_GLSLANG;
  // Like PRISM_SHADER_DIR and PRISM_ASSET_DIR, the compiled-in source directory can be overridden.
  const char* sources = std::getenv("PRISM_SHADER_SOURCE_DIR");
  options.shaderSources = sources && *sources ? sources : PRISM_SHADER_SOURCE_DIR;
  try {
    prism::view::Viewer viewer(options);
    viewer.run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "prism-view: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
