#include "viewer.h"

#include <algorithm>
#include <cstdio>

#include "base/atomic_file.h"
#include "base/stats.h"
#include "frame/profile.h"
#include "vk/check.h"
#include "vk/shader.h"

namespace prism::view {
namespace {

constexpr auto kTitleInterval = std::chrono::milliseconds(500);
constexpr auto kResizeSettle = std::chrono::milliseconds(250);  // then the renderer follows the window's size

double msSince(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
}

// Output mistakes are reported before a window opens.
const ViewerOptions& checked(const ViewerOptions& o) {
  if (!o.screenshot.empty()) {
    if (o.frames == 0) throw Error("--screenshot needs --frames (the screenshot is the last frame's)");
    if (outputFormat(o.screenshot) != ImageFormat::Png) throw Error(o.screenshot.string() + ": --screenshot writes a .png");
    requireOutputDirectory(o.screenshot);
  }
  if (!o.profile.empty()) requireOutputDirectory(o.profile);
  return o;
}

ContextOptions contextOptions(const ViewerOptions& o, const Glfw& glfw) {
  ContextOptions co;
  co.validation = o.validate;
  co.syncValidation = o.validate;
  co.device = o.device;
  co.instanceExtensions = glfw.instanceExtensions();
  co.deviceExtensions = swapchainDeviceExtensions();
  return co;
}

// The material the keys edit: the hero's, else object 0's; null without objects.
Material* editableMaterial(Scene& scene) {
  if (scene.objects.empty()) return nullptr;
  const Object* target = &scene.objects.front();
  for (const Object& o : scene.objects)
    if (o.hero) target = &o;
  return &scene.materials.at(target->material);
}

bool samePlan(const FramePlan& a, const FramePlan& b) {
  return a.probe == b.probe && a.levels == b.levels && a.irradiance == b.irradiance;
}

void throwOnValidationErrors(const Context& ctx) {
  if (const uint32_t n = ctx.validationErrors()) {
    auto messages = ctx.validationMessages();
    throw Error(std::to_string(n) + " Vulkan validation error(s); the first: " +
                (messages.empty() ? "(none recorded)" : messages.front()));
  }
}

}  // namespace

Viewer::Viewer(const ViewerOptions& options)
    : options_(checked(options)),
      scene_(loadSceneInput(options.scene)),
      window_(glfw_, options.width, options.height, "prism-view"),
      ctx_(contextOptions(options, glfw_)),
      surface_(ctx_.instance(), window_.createSurface(ctx_.instance())),
      clock_(defaultClock(ctx_)),
      camera_(OrbitCamera::from(scene_.camera)),
      material_(editableMaterial(scene_)),
      reloader_(options.glslang, options.shaderSources) {
  checkDeviceLimits(scene_, ctx_.limits().maxImageDimensionCube);  // names the scene file and field
  requirePresentSupport(ctx_, surface_.get());
  presenter_ = std::make_unique<Presenter>(ctx_, surface_.get(), window_.framebufferSize());
  settings_.width = presenter_->swapchain().extent().width;
  settings_.height = presenter_->swapchain().extent().height;
  settings_.fuseTonemap = true;  // the window shows the display image only
  renderer_ = std::make_unique<Renderer>(ctx_, scene_, settings_);
}

void Viewer::run() {
  std::printf("%sprism-view: %s on %s, %u x %u\n", kKeyHelp, options_.scene.scene.string().c_str(), ctx_.deviceName().c_str(),
              settings_.width, settings_.height);
  std::fflush(stdout);
  for (; options_.frames == 0 || frameIndex_ < options_.frames; ++frameIndex_) {
    window_.poll();
    if (window_.shouldClose() || !waitWhileMinimized()) break;
    handleInput();
    if (quit_) break;
    try {
      frame(options_.frames != 0 && frameIndex_ + 1 == options_.frames);
    } catch (const Error& e) {
      throw Error("frame " + std::to_string(frameIndex_) + ": " + e.what());
    }
  }
  finish();
}

void Viewer::frame(bool last) {
  const auto start = Clock::now();
  finishShaderReload();
  resizeRenderer();
  if (cameraMoved_) camera_.apply(scene_.camera);
  cameraMoved_ = false;
  FrameTiming timing = renderer_->renderFrame(frameTime(), clock_);
  if (last && !options_.screenshot.empty()) {
    ImageData capture;
    present(&capture);
    screenshot_ = std::move(capture);
  } else {
    present(nullptr);
  }
  const double frameMs = msSince(start);
  stats_.add(timing, frameMs);
  frameMs_.push_back(frameMs);
  renderMs_.push_back(timing.cpuFrameMs);
  if (!options_.profile.empty()) trace_.push_back(std::move(timing));
  updateTitle();
}

double Viewer::frameTime() const {
  if (options_.timeStep) return frameIndex_ * *options_.timeStep;
  return std::chrono::duration<double>(Clock::now() - start_).count();
}

bool Viewer::waitWhileMinimized() {
  std::optional<Clock::time_point> pausedAt;
  while (!window_.shouldClose()) {
    const VkExtent2D e = window_.framebufferSize();
    if (e.width > 0 && e.height > 0) {
      if (pausedAt) {
        std::printf("prism-view: restored after %.0f ms, nothing rendered meanwhile (frame %u)\n", msSince(*pausedAt),
                    frameIndex_);
        std::fflush(stdout);
      }
      return true;
    }
    if (!pausedAt) {
      pausedAt = Clock::now();
      std::printf("prism-view: minimized: paused at frame %u\n", frameIndex_);
      std::fflush(stdout);
    }
    window_.wait();  // minimized: sleep until something happens, recreate nothing
  }
  return false;
}

void Viewer::handleInput() {
  InputEvents in = window_.takeInput();
  if (in.dragX != 0.0 || in.dragY != 0.0) {
    camera_.orbit(in.dragX, in.dragY);
    cameraMoved_ = true;
  }
  if (in.scroll != 0.0) {
    camera_.zoom(in.scroll);
    cameraMoved_ = true;
  }
  for (const KeyPress& key : in.keys) {
    switch (applyKey(key, settings_.shading, material_, nextPreset_)) {
      case KeyAction::None: break;
      case KeyAction::Quit: quit_ = true; return;
      case KeyAction::Shading:
        renderer_->setShading(settings_.shading);
        std::printf("shading: %s\n", shadingLabel(settings_.shading).c_str());
        break;
      case KeyAction::Shadows:
        // The probe render's and the reference's pipelines are specialized on shadows: a new renderer.
        rebuildRenderer(settings_, !settings_.shading.shadows ? "shadows off" : std::string("shadows on, ") + name(settings_.shading.shadowTechnique));
        std::printf("shading: %s\n", shadingLabel(settings_.shading).c_str());
        break;
      case KeyAction::Material:
        std::printf("material %s\n", materialLabel(*material_).c_str());
        // At once, not after the batch: a later key's setShading must meet a renderer made for
        // these materials (what `auto` shadows with follows them).
        rebuildIfPlanChanged();
        break;
      case KeyAction::ProbeSize: cycleProbeSize(); break;
      case KeyAction::ReloadShaders:
        if (!reloader_.running()) std::printf("shader reload: compiling %s\n", options_.shaderSources.string().c_str());
        reloader_.start();
        status_ = "compiling shaders";
        break;
    }
  }
  std::fflush(stdout);
  if (in.resized) recreateSwapchain();
}

void Viewer::present(ImageData* capture) {
  constexpr int kAttempts = 3;
  for (int attempt = 0; attempt < kAttempts; ++attempt) {
    const Swapchain::Status status = presenter_->present(renderer_->display(), renderer_->displayState(), capture);
    if (status == Swapchain::Status::Ok) return;
    std::printf("prism-view: swapchain %s at frame %u: recreating it\n",
                status == Swapchain::Status::Suboptimal ? "suboptimal" : "out of date", frameIndex_);
    std::fflush(stdout);
    if (!recreateSwapchain()) return;  // closed while minimized
    if (status == Swapchain::Status::Suboptimal) return;  // it was presented
  }
  throw Error("vkAcquireNextImageKHR still returns VK_ERROR_OUT_OF_DATE_KHR after recreating the swapchain " +
              std::to_string(kAttempts) + " times");
}

bool Viewer::recreateSwapchain() {
  if (!waitWhileMinimized()) return false;
  presenter_->recreate(window_.framebufferSize());
  resizedAt_ = Clock::now();
  return true;
}

void Viewer::resizeRenderer() {
  if (!resizedAt_ || Clock::now() - *resizedAt_ < kResizeSettle) return;  // meanwhile the blit scales
  resizedAt_.reset();
  const VkExtent2D e = presenter_->swapchain().extent();
  if (e.width == settings_.width && e.height == settings_.height) return;
  RenderSettings resized = settings_;
  resized.width = e.width;
  resized.height = e.height;
  rebuildRenderer(resized, "resized to " + std::to_string(e.width) + " x " + std::to_string(e.height));
}

bool Viewer::rebuildRenderer(const RenderSettings& settings, const std::string& why) {
  presenter_->wait();  // its last copy may still read the current renderer's display image
  const auto start = Clock::now();
  try {
    auto fresh = std::make_unique<Renderer>(ctx_, scene_, settings);
    renderer_ = std::move(fresh);
  } catch (const Error& e) {
    std::fprintf(stderr, "prism-view: %s: cannot rebuild the renderer, keeping the current one: %s\n", why.c_str(), e.what());
    return false;
  }
  settings_ = settings;
  std::printf("prism-view: %s (renderer rebuilt in %.0f ms)\n", why.c_str(), msSince(start));
  std::fflush(stdout);
  return true;
}

// The renderer prefilters only the probe levels the materials sample (framePlan): after a
// material edit that needs other levels (or irradiance), a new renderer plans again.
void Viewer::rebuildIfPlanChanged() {
  const FramePlan& current = renderer_->plan();
  // A material that turns glass (or opaque) changes what `auto` shadows with.
  if (resolveShadowTechnique(scene_, settings_.shading) != renderer_->settings().shading.shadowTechnique) {
    rebuildRenderer(settings_, "the materials need other shadows");
    return;
  }
  // (A material that turns glass: shadow rays that stopped at every hit must see through it.)
  if (renderer_->tracersOutdatedByMaterials()) {
    rebuildRenderer(settings_, "the materials need other ray tracers");
    return;
  }
  if (current.levels.empty()) return;  // it runs everything
  if (!samePlan(current, framePlan(scene_, uint32_t(current.levels.size()))))
    rebuildRenderer(settings_, "the material needs other probe levels");
}

void Viewer::cycleProbeSize() {
  const uint32_t previous = scene_.probe.size;
  scene_.probe.size = nextProbeSize(previous);
  if (!rebuildRenderer(settings_, "probe " + std::to_string(scene_.probe.size))) scene_.probe.size = previous;
}

void Viewer::finishShaderReload() {
  std::optional<ShaderBuild> build = reloader_.poll();
  if (!build) return;
  status_ = "shader error (see terminal)";
  if (!build->ok) {
    std::fprintf(stderr, "prism-view: shader reload failed, the current shaders stay:\n%s", build->log.c_str());
    return;
  }
  const std::filesystem::path previous = shaders_ ? shaders_->path() : std::filesystem::path();
  setShaderDirectory(build->dir->path());
  if (!rebuildRenderer(settings_, "shader reload (" + std::to_string(build->sources) + " shaders)")) {
    setShaderDirectory(previous);
    return;
  }
  shaders_ = std::move(build->dir);  // and the previous reload's directory is removed
  status_.clear();
}

void Viewer::updateTitle() {
  if (Clock::now() - lastTitle_ >= kTitleInterval && stats_.frames() > 0) {
    timings_ = stats_.summary();
    stats_.reset();
    lastTitle_ = Clock::now();
  }
  std::string title = "prism-view | " + timings_ + " | " + shadingLabel(settings_.shading);
  if (material_) title += " | " + materialLabel(*material_);
  title += " | probe " + std::to_string(scene_.probe.size);
  if (!status_.empty()) title += " | " + status_;
  if (title != title_) window_.setTitle(title);
  title_ = std::move(title);
}

void Viewer::finish() {
  presenter_->wait();
  VK_CHECK(vkDeviceWaitIdle(ctx_.device()));
  throwOnValidationErrors(ctx_);  // nothing is written after a validation error
  if (!options_.screenshot.empty()) {
    if (!screenshot_) throw Error("closed after " + std::to_string(frameIndex_) + " of " + std::to_string(options_.frames) +
                                       " frames: no screenshot written");
    writeImage(options_.screenshot, dropAlpha(*screenshot_));
  }
  if (!options_.profile.empty()) writeTrace(options_.profile, trace_, ctx_.deviceName());
  renderer_.reset();
  presenter_.reset();
  throwOnValidationErrors(ctx_);
  printSummary();
}

// The first frame (pipeline compilation, first touch) is left out when there are more.
void Viewer::printSummary() const {
  if (frameMs_.empty()) return;
  const size_t first = frameMs_.size() > 1 ? 1 : 0;
  const std::vector<double> frames(frameMs_.begin() + first, frameMs_.end()), render(renderMs_.begin() + first, renderMs_.end());
  std::printf("prism-view: %zu frames; median frame %.1f ms (render %.1f ms, present and events the rest), %u x %u\n",
              frameMs_.size(), median(frames), median(render), settings_.width, settings_.height);
}

}  // namespace prism::view
