#include "frame/renderer.h"

#include <chrono>

#include <glm/gtc/matrix_transform.hpp>

#include "frame/clock_check.h"
#include "vk/transfer.h"

namespace prism {

const char* clockName(TimingClock clock) {
  return clock == TimingClock::Fenced ? "fenced host clock (one submit-and-wait per pass)" : "GPU timestamps";
}

TimingClock defaultClock(const Context& ctx) {
  return checkClocks(ctx).timestampsTrusted ? TimingClock::Timestamps : TimingClock::Fenced;
}

namespace {
// Coverage and transmission as the probe's rays and as the others' see the scene's materials.
std::array<bool, 4> materialsTraced(const Scene& scene, bool shadows) {
  const TraceFeatures probe = traceFeatures(scene, true, shadows), all = traceFeatures(scene, false, shadows);
  return {probe.coverage, probe.transmission, all.coverage, all.transmission};
}

// What a compute tracer of the scene meets (traceFeatures; skipHero: the probe render's), with the
// settings' ray culling (the probe's tiles, the shadow grids) where they turn it off, and what its
// shadow rays' hits may let through (ShadingOptions::opaqueShadowHits).
TraceFeatures tracerFeatures(const Scene& scene, bool skipHero, const RenderSettings& settings) {
  TraceFeatures f = traceFeatures(scene, skipHero, settings.shading.shadows);
  f.probeTiles = f.probeTiles && settings.probeTiles;
  f.shadowGrids = f.shadowGrids && settings.shading.shadowGrids;
  f.shadowHits = settings.shading.opaqueShadowHits ? PRISM_SHADOW_HITS_BY_MATERIALS : PRISM_SHADOW_HITS_READ;
  return f;
}
}  // namespace

Renderer::Renderer(const Context& ctx, const Scene& scene, const RenderSettings& settings)
    : ctx_(ctx),
      scene_(scene),
      tracedMaterials_(materialsTraced(scene, settings.shading.shadows)),
      settings_([&] {
        RenderSettings s = settings;
        if (s.filterSlices != 0 && !dividesFaces(s.filterSlices))
          throw Error("RenderSettings::filterSlices must be 0 (the scene's), 1, 2, 3 or 6, not " + std::to_string(s.filterSlices));
        s.shading = resolveShadows(scene, s.shading, s.width, s.height, ctx.limits().maxImageDimension2D);
        return s;
      }()),
      probeSize_(scene.probe.autoSize ? std::min(autoProbeSize(scene, settings.width, settings.height),
                                                 ctx.limits().maxImageDimensionCube)
                                      : scene.probe.size),
      runner_(ctx),
      sceneGpu_(ctx, runner_, scene, probeSize_),
      probe_(ctx, probeSize_, mipCount(probeSize_), tracerFeatures(scene, true, settings), settings.probePhases),
      plan_(settings.everything ? FramePlan{} : framePlan(scene, chainLength(scene, settings, probeSize_))),
      prefilter_(ctx, runner_, [&] {
        PrefilterSettings p{probeSize_, chainLength(scene, settings, probeSize_), settings.method, settings.samples, settings.sampleGrowth,
                            {}, plan_.levels};
        p.firstLevelSamples = settings.firstLevelSamples;
        return p;
      }()),
      filter_(filterPlan(settings.brightTexels, prefilter_, probeSize_)),
      split_(filter_.split ? std::make_optional<BrightSplitPass>(ctx, settings.brightTexels, settings.brightBlock) : std::nullopt),
      moments_(filter_.moments ? std::make_optional<CubeMoments>(ctx, probe_.cube(), prefilter_.quadratureFinestMip(probeSize_))
                               : std::nullopt),
      irradiance_(ctx),
      sphereMap_(ctx, runner_, probeSize_, chainLength(scene, settings, probeSize_)),
      shade_(ctx, settings.width, settings.height, fusesTonemap(scene, settings) ? ShadePass::Target::Display : ShadePass::Target::Hdr),
      shadowMaps_(!settings_.reference && settings_.shading.shadows && !scene.lights.empty() &&
                          settings_.shading.shadowTechnique == ShadingOptions::ShadowTechnique::Map
                      ? std::make_optional<ShadowMapPass>(ctx, scene, settings_.shading.shadowMapSize)
                      : std::nullopt),
      reference_(settings.reference ? std::make_optional<ReferencePass>(ctx, runner_, sceneGpu_.environment(), settings.width, settings.height, settings.referenceSamples,
                                                                      tracerFeatures(scene, false, settings), settings.referenceSlices) : std::nullopt),
      tonemap_(shade_.target() == ShadePass::Target::Display ? std::nullopt
                                                              : std::make_optional<TonemapPass>(ctx, settings.width, settings.height)),
      steps_(makeSteps()),
      queries_(ctx, uint32_t(2 * steps_.size())),
      wall_(steps_.size()),
      wallStart_(steps_.size()),
      ticks_(2 * steps_.size()) {}

uint32_t Renderer::chainLength(const Scene& scene, const RenderSettings& settings, uint32_t probeSize) {
  uint32_t levels = settings.levels ? settings.levels : scene.probe.levels;
  return levels ? std::min(levels, mipCount(probeSize)) : mipCount(probeSize);
}

Renderer::Step Renderer::shadeStep() {
  return {"shade", VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT, [this](VkCommandBuffer cmd) {
            ProbeLighting lighting{prefilter_.cube().view, prefilter_.sampler(), prefilter_.levels(),
                                   irradiance_.buffer(),
                                   probe_.cube().view, sphereMap_.image().view, sphereMap_.sampler()};
            const std::array<Bind, 2> maps = shadowMaps_ ? shadowMaps_->binds() : std::array<Bind, 2>{};
            shade_.record(cmd, scene_, time_, sceneGpu_, lighting, settings_.shading, inside_,
                          shadowMaps_ ? std::span<const Bind>(maps) : std::span<const Bind>{});
          }};
}

Renderer::Step Renderer::shadowMapStep() {
  return {"shadow maps", VK_PIPELINE_STAGE_2_LATE_FRAGMENT_TESTS_BIT,
          [this](VkCommandBuffer cmd) { shadowMaps_->record(cmd, scene_, time_, sceneGpu_); }};
}

int firstBlendedObject(const Scene& scene) {
  for (size_t i = 0; i < scene.objects.size(); ++i)
    if (scene.materials.at(scene.objects[i].material).alphaMode == Material::AlphaMode::Blend) return int(i);
  return -1;
}

bool fusesTonemap(const Scene& scene, const RenderSettings& settings) {
  return settings.fuseTonemap && !settings.reference && firstBlendedObject(scene) < 0;
}

Renderer::Step Renderer::tonemapStep() {
  return {"tonemap", VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
          [this](VkCommandBuffer cmd) {
            tonemap_->record(cmd, reference_ ? reference_->hdr().view : shade_.output().view, scene_.camera.exposure);
          }};
}

std::vector<Renderer::Step> Renderer::makeSteps() {
  constexpr VkPipelineStageFlags2 compute = VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT;
  std::vector<Step> steps;
  if (reference_) {
    steps.push_back({"reference", compute, [this](VkCommandBuffer cmd) { reference_->record(cmd, sceneGpu_.binds(), referenceRuns_++); }});
    steps.push_back(tonemapStep());
    return steps;
  }
  if (!plan_.probe) {
    if (shadowMaps_) steps.push_back(shadowMapStep());
    steps.push_back(shadeStep());
    if (tonemap_) steps.push_back(tonemapStep());
    return steps;
  }
  using G = Step::Group;
  steps.push_back({"probe render", compute, [this](VkCommandBuffer cmd) {
                     if (work_.faceCount == 6) probe_.recordRender(cmd, sceneGpu_.probeBinds(), probeChanges_);
                     else probe_.recordSlice(cmd, sceneGpu_.probeBinds(), work_.firstFace, work_.faceCount, work_.filter);
                   }, G::Render});
  steps.push_back({"probe mips", compute, [this](VkCommandBuffer cmd) { probe_.recordMips(cmd); }, G::Filter});
  if (filter_.split)  // a level above the mirror is filtered: split off the bright texels first
    steps.push_back({"bright split", compute, [this](VkCommandBuffer cmd) {
                       const MirrorTarget mirror = prefilter_.mirrorTarget();
                       split_->record(cmd, probe_.cube(), filter_.mirrorInSplit ? &mirror : nullptr);
                     }, G::Filter});
  if (moments_)  // the quadrature method: the probe's cells for every filtered level and the SH
    steps.push_back({"cells", compute, [this](VkCommandBuffer cmd) { moments_->record(cmd); }, G::Filter});
  for (uint32_t level = filter_.firstLevel(); level < prefilter_.levels(); ++level)
    if (prefilter_.computes(level))
      steps.push_back({"prefilter " + std::to_string(level), compute, [this, level](VkCommandBuffer cmd) {
                         const std::optional<BrightSplit> split = split_ ? std::make_optional(split_->output()) : std::nullopt;
                         prefilter_.recordLevels(cmd, probe_.cube(), probe_.sampler(), level, 1, split ? &*split : nullptr,
                                                 moments_ ? &*moments_ : nullptr, slicedLevel(level) ? work_.slicedFaces : FaceRange{});
                       }, G::Filter});
  if (plan_.irradiance)
    steps.push_back({"irradiance SH", compute, [this](VkCommandBuffer cmd) {
                       if (moments_) irradiance_.record(cmd, *moments_);
                       else irradiance_.record(cmd, probe_.cube(), probe_.sampler());
                     }, G::Filter});
  // The sphere map is made for the current view, from the prefiltered probe, when it is looked up.
  Step sphere{"sphere map", compute, [this](VkCommandBuffer cmd) {
                sphereMap_.record(cmd, sceneGpu_.binds(), prefilter_.cube().view, prefilter_.sampler());
              }};
  sphere.enabled = [](const RenderSettings& s) { return s.shading.lookup == ShadingOptions::Lookup::SphereMap; };
  steps.push_back(sphere);
  if (shadowMaps_) steps.push_back(shadowMapStep());
  steps.push_back(shadeStep());
  if (tonemap_) steps.push_back(tonemapStep());  // (else fused into the shading pass)
  return steps;
}

bool Renderer::runs(const Step& step) const {
  if (step.group == Step::Group::Render && !work_.render) return false;
  if (step.group == Step::Group::Filter && !work_.filter) return false;
  return !step.enabled || step.enabled(settings_);
}

Renderer::ProbeWork Renderer::planProbe(double time) {
  ProbeWork w;
  const ProbeSettings& p = scene_.probe;
  // OnChange: the probe is rendered only when what it sees moved since its last update.
  probeInputs(time, probeInputs_);
  bool changed = !probeValid_ || probeInputs_ != lastProbeInputs_;
  std::swap(lastProbeInputs_, probeInputs_);
  if (p.update == ProbeSettings::Update::TimeSliced && probeValid_ && p.facesPerFrame < 6) {
    if (slice_ == 0) cycleTime_ = time;  // every face of this cycle shows the scene at its start
    w.render = true;
    w.firstFace = slice_ * p.facesPerFrame;
    w.faceCount = p.facesPerFrame;
    w.filter = w.firstFace + w.faceCount == 6;
    w.captureTime = cycleTime_;
    slice_ = w.filter ? 0 : slice_ + 1;
  } else {
    w.render = w.filter = p.update != ProbeSettings::Update::OnChange || changed;
    w.captureTime = time;
    // The sharp levels a slice of their faces a frame, once they have been filtered whole.
    const uint32_t k = filterSlices();
    if (k > 1 && probeValid_) {
      const uint32_t slice = filterSlice_ % k;  // (k is the scene's: it may have been edited)
      w.slicedFaces = {slice * (6 / k), 6 / k};
      filterSlice_ = (slice + 1) % k;
    }
  }
  if (w.filter) publishedTime_ = w.captureTime;
  probeValid_ = true;
  return w;
}

uint32_t Renderer::filterSlices() const {
  if (scene_.probe.update != ProbeSettings::Update::EveryFrame) return 1;
  const uint32_t k = settings_.filterSlices ? settings_.filterSlices : scene_.probe.filterSlices;
  if (!dividesFaces(k))  // (the scene file's reader refuses it; a scene made or edited in code may not)
    throw Error("probe.filterSlices must be 1, 2, 3 or 6, not " + std::to_string(k));
  return k;
}

bool Renderer::tracersOutdatedByMaterials() const { return materialsTraced(scene_, settings_.shading.shadows) != tracedMaterials_; }

void Renderer::setShading(const ShadingOptions& options) {
  const ShadingOptions shading =
      resolveShadows(scene_, options, settings_.width, settings_.height, ctx_.limits().maxImageDimension2D);
  if (shading.shadows != settings_.shading.shadows)
    throw Error("shadows cannot be turned on or off in a running renderer (its ray tracers are specialized on them): make a new one");
  if (shading.shadowTechnique != settings_.shading.shadowTechnique || shading.shadowMapSize != settings_.shading.shadowMapSize)
    throw Error("the shadow technique and the shadow map size are fixed in a running renderer (its shadow maps are made for them): make a new one");
  if (shading.shadowGrids != settings_.shading.shadowGrids)
    throw Error("the shadow grids are fixed in a running renderer (its ray tracers are specialized on them): make a new one");
  if (shading.opaqueShadowHits != settings_.shading.opaqueShadowHits)
    throw Error("opaque shadow hits are fixed in a running renderer (its ray tracers are specialized on them): make a new one");
  settings_.shading = shading;
}

FrameTiming Renderer::renderFrame(double time, TimingClock clock) {
  using Clock = std::chrono::steady_clock;
  auto ms = [](Clock::duration d) { return std::chrono::duration<double, std::milli>(d).count(); };
  auto frameStart = Clock::now();
  auto sinceEpoch = [&](Clock::time_point t) { return ms(t.time_since_epoch()); };
  time_ = time;

  const Camera& cam = scene_.camera;
  float aspect = float(settings_.width) / float(settings_.height);
  const glm::mat4 view = cameraView(cam), proj = cameraProjection(cam, aspect);  // (reversed-Z, Vulkan's y down)
  const double published = publishedTime_;
  work_ = planProbe(time);
  const int inside = inside_ = containingObject(scene_, cam.position, time);  // a camera inside glass, water, a mirror
  sceneGpu_.update(scene_, time, view, proj, cam.position, glm::vec2(settings_.width, settings_.height), probe_.faceSize(), prefilter_.levels(), publishedTime_, inside);
  // The probe's own view of the scene: rewritten when a cycle (or a whole update) starts.
  if (work_.render && (work_.firstFace == 0 || work_.faceCount == 6)) sceneGpu_.updateProbeState(scene_, work_.captureTime);
  // What moved since the probe's last whole render (the probe render then renders only what it may
  // change); a slice of the faces renders them whole, and the next whole render everything.
  if (work_.render && work_.faceCount == 6) {
    probeChanges_ = probeHistory_.changesFor(scene_, work_.captureTime, sceneGpu_);
    const bool unchanged = settings_.probeKeepsTexels && probeChanges_ && probeChanges_->empty();
    if (!settings_.probeKeepsTexels || !probe_.keepsTexels()) probeChanges_.reset();
    // Nothing the probe depends on changed since its last update, which filtered it whole: the
    // probe and all that is filtered from it hold what this update would give, to the bit (in
    // either of the probe render's phases: nothing is rendered).
    if (unchanged && work_.filter && lastUpdateWhole_ && filterSlices() == 1 && !settings_.everything) {
      work_.render = work_.filter = false;
      publishedTime_ = published;  // (the probe of the last update; it stood where it stands)
      ++keptProbes_;
    }
  } else if (work_.render) {
    probeHistory_.forget();
    probeChanges_.reset();
  }
  if (work_.render) {
    lastUpdateWhole_ = work_.faceCount == 6 && work_.filter && filterSlices() == 1;
    lastRenderMoved_ = probeChanges_ ? int(probeChanges_->size()) : -1;
  }
  if (shadowMaps_) shadowMaps_->update(scene_, time);  // where the lights' views lie this frame
  shade_.prepare(scene_, settings_.shading, inside, time);  // new pipeline variants only when the options changed

  FrameTiming timing;
  timing.clock = clock;
  const uint32_t n = uint32_t(steps_.size());
  std::vector<double>& wall = wall_;  // per-pass scratch, sized once with the steps
  std::vector<double>& wallStart = wallStart_;
  // Every step recorded and run: one submission (timestamps), or one each (the fenced clock).
  auto submitSteps = [&] {
    queries_.reset();
    if (clock == TimingClock::Timestamps) {
      VkCommandBuffer cmd = runner_.begin();
      for (uint32_t i = 0; i < n; ++i) {
        queries_.write(cmd, VK_PIPELINE_STAGE_2_TOP_OF_PIPE_BIT, 2 * i);
        if (runs(steps_[i])) steps_[i].record(cmd);
        queries_.write(cmd, steps_[i].stage, 2 * i + 1);
      }
      runner_.submitAndWait();
      return;
    }
    for (uint32_t i = 0; i < n; ++i) {
      VkCommandBuffer cmd = runner_.begin();
      queries_.write(cmd, VK_PIPELINE_STAGE_2_TOP_OF_PIPE_BIT, 2 * i);
      if (runs(steps_[i])) steps_[i].record(cmd);
      queries_.write(cmd, steps_[i].stage, 2 * i + 1);
      auto t0 = Clock::now();
      runner_.submitAndWait();
      wall[i] = ms(Clock::now() - t0);
      wallStart[i] = sinceEpoch(t0);
    }
  };
  submitSteps();
  // A reference frame whose loops ran out of the device's budget has wrong pixels: the same run
  // again, its gathers in more slices (kept for the frames after; moreSlices throws past one ray
  // of each strategy a slice).
  while (reference_ && reference_->budgetSpent(runner_)) {
    reference_->moreSlices();
    --referenceRuns_;
    submitSteps();
  }
  queries_.read(ticks_);
  const std::vector<uint64_t>& ticks = ticks_;
  for (uint32_t i = 0; i < n; ++i) {
    PassTiming p;
    p.name = steps_[i].name;
    p.skipped = !runs(steps_[i]);
    p.gpuMs = queries_.ticksToMs(ticks[2 * i + 1] - ticks[2 * i]);
    p.ms = clock == TimingClock::Fenced ? wall[i] : p.gpuMs;
    p.startMs = clock == TimingClock::Fenced ? wallStart[i] : queries_.ticksToMs(ticks[2 * i]);
    timing.passes.push_back(p);
  }
  timing.cpuStartMs = sinceEpoch(frameStart);
  timing.cpuFrameMs = ms(Clock::now() - frameStart);
  return timing;
}

void Renderer::probeInputs(double time, std::vector<float>& v) const {
  glm::vec3 p = probePosition(scene_, time);
  v.assign({p.x, p.y, p.z});  // keeps its capacity: no allocation after the first frame
  for (const Object& o : scene_.objects) {
    if (o.hero) continue;
    glm::mat4 m = objectTransform(o, time);
    v.insert(v.end(), &m[0][0], &m[0][0] + 16);
  }
}

void Renderer::checkLoopBudgets() {
  if (reference_) return;
  if (const uint32_t spent = prefilter_.invocationsOutOfBudget(runner_); spent > 0)
    throw Error("the prefilter: " + std::to_string(spent) + " invocations ran out of the device's loop budget (" + ctx_.deviceName() +
                " ends an invocation's loops after 65 535 iterations in all), leaving their texels wrong: take fewer samples or a larger kappa");
}

ImageData Renderer::readDisplay() { return readbackImage(ctx_, runner_, display(), displayState()); }

ImageData Renderer::readHdr() {
  if (reference_) return readbackImage(ctx_, runner_, reference_->hdr(), kHdrReadyState);
  if (!tonemap_) throw Error("the renderer fuses the tone map into the shading pass (RenderSettings::fuseTonemap): it has no HDR image to read");
  return readbackImage(ctx_, runner_, shade_.output(), kHdrReadyState);
}

}  // namespace prism
