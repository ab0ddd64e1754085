// prism: the command-line front end. Thin: parses arguments and calls the engine.
#include <CLI/CLI.hpp>
#include <cstdio>

#include "frame/capture.h"
#include "vk/check.h"

int main(int argc, char** argv) {
  CLI::App app{"prism: dynamic environment mapping on Vulkan (compute probe + PBR shading)"};
  app.require_subcommand(1);

  prism::CaptureOptions capture;
  std::string clock;
  auto* cap = app.add_subcommand("capture", "render N frames headlessly, write the last one, print per-pass timings");
  cap->add_option("--scene", capture.scene, "scene file (JSON); default: the demo scene in assets/scenes/default.json")
      ->check(CLI::ExistingFile);
  cap->add_option("--frames", capture.frames, "frames to render at a fixed time step (default 1)")
      ->check(CLI::Range(1u, 100000u));
  cap->add_option("--dt", capture.timeStep, "time step in seconds (default 1/60)")->check(CLI::Range(0.0, 3600.0));
  cap->add_option("--out", capture.out, "output image: .png (tone-mapped) or .exr (linear HDR)")->required();
  cap->add_option("--width", capture.render.width, "image width (default 1280)")->check(CLI::Range(1u, 16384u));
  cap->add_option("--height", capture.render.height, "image height (default 720)")->check(CLI::Range(1u, 16384u));
  cap->add_flag("--validate", capture.validate,
                "enable Vulkan validation and synchronization validation; any error fails the command");
  cap->add_option("--device", capture.device,
                  "Vulkan device: lavapipe (default), gpu, an index, or part of the name (or PRISM_DEVICE)");
  cap->add_option("--clock", clock, "timing clock: fenced or timestamps (default: fenced on CPU devices)")
      ->check(CLI::IsMember({"fenced", "timestamps"}));

  CLI11_PARSE(app, argc, argv);

  try {
    if (cap->parsed()) {
      if (capture.scene.empty()) capture.scene = prism::defaultScenePath();
      if (clock == "fenced") capture.clock = prism::TimingClock::Fenced;
      if (clock == "timestamps") capture.clock = prism::TimingClock::Timestamps;
      prism::CaptureReport report = prism::runCapture(capture);
      std::printf("wrote %s (%ux%u)\n%s", capture.out.c_str(), capture.render.width, capture.render.height,
                  prism::formatReport(report).c_str());
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "prism: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
