// The interactive viewer: a window showing the Renderer's frames, an orbit camera, keys for the
// shading options and the hero's material, live per-pass timings in the title bar.
#pragma once
#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "controls.h"
#include "frame/renderer.h"
#include "frame_stats.h"
#include "orbit_camera.h"
#include "present/presenter.h"
#include "tools/scene_input.h"
#include "shader_reload.h"
#include "window.h"

namespace prism::view {

struct ViewerOptions {
  SceneInput scene;  // a JSON scene, or a glTF file with its environment and probe position
  bool validate = false;  // validation + synchronization validation; any error fails the run
  std::string device;
  uint32_t width = 1280, height = 720;  // the window's initial size
  uint32_t frames = 0;                  // 0: until the window is closed
  std::filesystem::path screenshot;     // with `frames`: the last presented image (.png)
  std::filesystem::path profile;        // per-frame, per-pass Chrome trace (.json)
  std::optional<double> timeStep;       // fixed step per frame; default: real time
  std::filesystem::path glslang, shaderSources;  // for hot reload
};

// Throws prism::Error for the user (bad scene, no display, a Vulkan failure naming its call).
class Viewer {
 public:
  explicit Viewer(const ViewerOptions& options);
  // Until the window closes, Esc/Q, or `frames` frames. Then writes the screenshot and the
  // profile and throws when any validation error happened.
  void run();

 private:
  using Clock = std::chrono::steady_clock;

  void frame(bool last);
  bool waitWhileMinimized();  // false when the window was closed meanwhile
  void handleInput();
  void handleKey(const KeyPress& key);
  void present(ImageData* capture);
  bool recreateSwapchain();  // false when the window was closed meanwhile
  void resizeRenderer();
  bool rebuildRenderer(const RenderSettings& settings, const std::string& why);
  void rebuildIfPlanChanged();
  void cycleProbeSize();
  void finishShaderReload();
  void updateTitle();
  double frameTime() const;
  void finish();
  void printSummary() const;

  ViewerOptions options_;
  Glfw glfw_;
  Scene scene_;
  Window window_;
  Context ctx_;
  Surface surface_;
  std::unique_ptr<Presenter> presenter_;
  RenderSettings settings_;
  std::unique_ptr<Renderer> renderer_;
  TimingClock clock_;

  OrbitCamera camera_;
  bool cameraMoved_ = false;
  Material* material_ = nullptr;  // the hero's (or object 0's), edited by the keys
  uint32_t nextPreset_ = 0;
  ShaderReloader reloader_;
  std::unique_ptr<TempDir> shaders_;  // the hot-reloaded SPIR-V in use, if any
  std::string status_;                // shown in the title, e.g. "shader error (see terminal)"

  uint32_t frameIndex_ = 0;
  bool quit_ = false;
  Clock::time_point start_ = Clock::now(), lastTitle_ = start_;
  std::optional<Clock::time_point> resizedAt_;  // the renderer is resized once the window settles
  FrameStats stats_;
  std::string timings_, title_;
  std::optional<ImageData> screenshot_;  // the last frame as presented (--screenshot)
  std::vector<FrameTiming> trace_;       // for --profile
  std::vector<double> frameMs_, renderMs_;  // per frame, for the summary at exit
};

}  // namespace prism::view
