// The probe render in two dispatches (ProbePass::Phases::TraceThenShadeHits: the rays alone, the
// misses written, then only the rows of texels with a hit shaded) against one: every texel of the
// probe the same to the bit, radiance and distance, on the shipped scenes, a time-sliced one and
// a probe that sees nothing but the environment.
#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <tuple>

#include "frame/renderer.h"
#include "gpu/gpu_test.h"
#include "io/paths.h"
#include "passes/probe_tiles.h"
#include "scene/scene.h"
#include "vk/transfer.h"

using prism::test::GpuTest;

namespace {

// The probe's level 0, all six faces, after `frames` frames of 1/60 s from t = 0.25 s, every texel
// rendered every frame (what the probe keeps where nothing moved: ProbeKeeps... below).
std::vector<prism::ImageData> probeAfter(const prism::Context& ctx, prism::CommandRunner& runner, const prism::Scene& scene,
                                         prism::ProbePass::Phases phases, uint32_t frames, uint32_t* rows = nullptr,
                                         bool tiles = true, bool* tiled = nullptr) {
  prism::RenderSettings s;
  s.width = 64;
  s.height = 36;
  s.probePhases = phases;
  s.probeTiles = tiles;
  s.probeKeepsTexels = false;
  prism::Renderer r(ctx, scene, s);
  if (tiled) *tiled = r.probe().tiles();
  for (uint32_t i = 0; i < frames; ++i) r.renderFrame(0.25 + i / 60.0, prism::TimingClock::Timestamps);
  std::vector<prism::ImageData> faces;
  for (uint32_t face = 0; face < 6; ++face)
    faces.push_back(prism::readbackImage(ctx, runner, r.probe().cube(), prism::ProbePass::kReadyState, 0, face));
  if (rows) *rows = r.probe().shadedRows(runner);
  return faces;
}

}  // namespace

TEST_F(GpuTest, ProbeRaysFirstThenItsHitsGiveTheOnePassProbe) {
  std::vector<std::pair<std::string, prism::Scene>> scenes = prism::test::shippedScenes();
  prism::Scene sliced = scenes.front().second;
  sliced.probe.update = prism::ProbeSettings::Update::TimeSliced;
  sliced.probe.facesPerFrame = 2;
  scenes.emplace_back("dynamic, time-sliced", sliced);
  // Twelve spheres round the hero: the rays walk the top level (Auto renders it in one pass).
  std::string spheres;
  for (int k = 0; k < 12; ++k)
    spheres += R"(, {"type": "sphere", "radius": 0.3, "material": "red", "center": [)" + std::to_string(2.5 * std::cos(k * 0.52)) + ", " +
               std::to_string(0.4 * (k % 3) - 0.4) + ", " + std::to_string(2.5 * std::sin(k * 0.52)) + "]}";
  scenes.emplace_back("twelve spheres", prism::parseScene(R"({"camera": {"position": [0, 1, 6], "target": [0, 0, 0]},
      "environment": {"file": ")" + (prism::assetDirectory() / "env" / "studio_small_03_1k.hdr").string() + R"("},
      "materials": {"glass": {"roughness": 0, "ior": 1.5, "transmission": 1}, "red": {"baseColor": [0.8, 0.1, 0.1], "roughness": 0.4}},
      "objects": [{"type": "sphere", "radius": 1, "material": "glass", "hero": true})" + spheres + R"(],
      "lights": [{"type": "directional", "direction": [-0.3, -1, -0.2]}], "probe": {"size": 32}})",
                                                          "test", "."));
  prism::Scene empty = scenes.front().second;  // the hero alone: the probe sees the environment only
  empty.objects.resize(1);
  scenes.emplace_back("the hero alone", empty);
  // Auto: two phases where the rays test their tile's objects or the objects in turn, one where
  // they walk the top level.
  for (const auto& [name, tiles, phases] : {std::tuple{"dynamic", true, prism::ProbePass::Phases::TraceThenShadeHits},
                                            std::tuple{"twelve spheres", true, prism::ProbePass::Phases::TraceThenShadeHits},
                                            std::tuple{"twelve spheres", false, prism::ProbePass::Phases::OnePass}}) {
    const auto it = std::find_if(scenes.begin(), scenes.end(), [&](const auto& s) { return s.first == name; });
    ASSERT_NE(it, scenes.end());
    prism::RenderSettings settings{64, 36};
    settings.probeTiles = tiles;
    prism::Renderer r(*ctx, it->second, settings);
    EXPECT_EQ(r.probe().phases(), phases) << name << (tiles ? "" : ", tiles off");
  }
  for (const auto& [name, scene] : scenes) {
    SCOPED_TRACE(name);
    uint32_t rows = 0;
    const auto one = probeAfter(*ctx, *runner, scene, prism::ProbePass::Phases::OnePass, 4);
    const auto two = probeAfter(*ctx, *runner, scene, prism::ProbePass::Phases::TraceThenShadeHits, 4, &rows);
    size_t differ = 0, texels = 0;
    for (uint32_t face = 0; face < 6; ++face) {
      ASSERT_EQ(one[face].pixels.size(), two[face].pixels.size());
      for (size_t i = 0; i < one[face].pixels.size(); ++i) differ += one[face].pixels[i] != two[face].pixels[i];
      texels += one[face].width * one[face].height;
    }
    EXPECT_EQ(differ, 0u) << "of " << 4 * texels << " channel values";
    // What the second dispatch shaded: some rows but not all where objects are in the probe's view,
    // none where it sees nothing but the environment (the hero alone: the classic scene too), of
    // its rows of 8 texels, in the last render.
    bool seesSomething = false;
    for (const prism::Object& o : scene.objects) seesSomething = seesSomething || !o.hero;
    if (seesSomething)
      EXPECT_GT(rows, 0u);
    else
      EXPECT_EQ(rows, 0u);
    EXPECT_LT(rows, uint32_t(texels / 8));
  }
}

namespace {
// Forty objects of every shape round the probe, near and far, some across the faces' edges and
// corners, one around the probe itself, half of them moving, one sphere half covering (BLEND: the
// rays go on through it), and Spot.
prism::Scene crowdAroundTheProbe(int probeSize) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::string objects = R"({"type": "sphere", "center": [0, 0, 0], "radius": 0.5, "material": "glass", "hero": true},
      {"type": "sphere", "center": [0.3, 0.2, 0], "radius": 3, "material": "veil"},
      {"type": "mesh", "file": ")" + (prism::assetDirectory() / "meshes" / "spot" / "spot_triangulated.obj").string() +
                        R"(", "position": [0, -0.5, 2.5], "rotation": [0, 140, 0], "material": "red"})";
  const char* shapes[] = {"sphere", "box", "plane"};
  for (int k = 0; k < 40; ++k) {
    glm::vec3 d(u(rng), u(rng), u(rng));
    if (k % 6 == 0) d = glm::vec3(1.0f, 1.0f, 0.02f * u(rng));  // along an edge
    if (k % 9 == 0) d = glm::vec3(-1.0f, 1.0f, -1.0f);          // at a corner
    const glm::vec3 c = (0.8f + 5.0f * std::abs(u(rng))) * glm::normalize(d);
    const float r = 0.1f + 0.4f * std::abs(u(rng));
    char buf[320];
    const std::string shape = shapes[k % 3];
    std::snprintf(buf, sizeof buf, R"(, {"type": "%s", "center": [%.4f, %.4f, %.4f], %s, "material": "%s"%s})", shape.c_str(), c.x, c.y, c.z,
                  shape == "sphere" ? ("\"radius\": " + std::to_string(r)).c_str()
                  : shape == "box"  ? ("\"halfExtents\": [" + std::to_string(r) + ", " + std::to_string(0.6f * r) + ", " + std::to_string(1.3f * r) + "]").c_str()
                                    : ("\"size\": [" + std::to_string(2 * r) + ", " + std::to_string(3 * r) + "], \"normal\": [0.3, 1, 0.2]").c_str(),
                  k % 2 ? "red" : "lamp", k % 4 == 1 ? R"(, "animation": {"orbit": {"center": [0, 0, 0], "axis": [0.2, 1, 0], "period": 5}})" : "");
    objects += buf;
  }
  prism::Scene scene = prism::parseScene(R"({"camera": {"position": [0, 1, 6], "target": [0, 0, 0]},
      "environment": {"file": ")" + (prism::assetDirectory() / "env" / "studio_small_03_1k.hdr").string() + R"("},
      "materials": {"glass": {"roughness": 0, "ior": 1.5, "transmission": 1}, "red": {"baseColor": [0.8, 0.1, 0.1], "roughness": 0.4},
                    "lamp": {"baseColor": [0, 0, 0], "emissive": [3, 2, 1]}, "veil": {"baseColor": [0.2, 0.9, 0.3], "roughness": 0.3}},
      "objects": [)" + objects + R"(],
      "lights": [{"type": "directional", "direction": [-0.3, -1, -0.2]}], "probe": {"size": )" + std::to_string(probeSize) + "}}",
                                         "test", ".");
  prism::test::blendMaterial(scene, "veil", 0.5f);
  return scene;
}
}  // namespace

TEST_F(GpuTest, ProbeRaysTestingTheirTilesObjectsGiveTheProbeOfEveryObject) {
  // The tiles list each object conservatively (engine/passes/probe_tiles.h): every texel of the
  // probe is the same to the bit as where the rays test every object (the loop a shape) or walk the
  // top level, radiance and distance, after frames that move objects, in either phase, on the
  // shipped scenes and on a crowd of every shape, at sizes whose faces end inside a tile.
  std::vector<std::pair<std::string, prism::Scene>> scenes = prism::test::shippedScenes();
  scenes.emplace_back("crowd, 20^2", crowdAroundTheProbe(20));
  scenes.emplace_back("crowd, 64^2", crowdAroundTheProbe(64));
  prism::Scene sliced = crowdAroundTheProbe(32);
  sliced.probe.update = prism::ProbeSettings::Update::TimeSliced;
  sliced.probe.facesPerFrame = 3;
  scenes.emplace_back("crowd, time-sliced", sliced);
  for (const auto& [name, scene] : scenes) {
    if (!prism::probeUsesTiles(scene)) continue;  // (the hero alone: the classic scene)
    for (prism::ProbePass::Phases phases : {prism::ProbePass::Phases::TraceThenShadeHits, prism::ProbePass::Phases::OnePass}) {
      SCOPED_TRACE(name + (phases == prism::ProbePass::Phases::OnePass ? ", one pass" : ", rays first"));
      bool tiled = false, untiled = true;
      const auto with = probeAfter(*ctx, *runner, scene, phases, 3, nullptr, true, &tiled);
      const auto without = probeAfter(*ctx, *runner, scene, phases, 3, nullptr, false, &untiled);
      EXPECT_TRUE(tiled);
      EXPECT_FALSE(untiled);
      size_t differ = 0, hits = 0;
      for (uint32_t face = 0; face < 6; ++face) {
        ASSERT_EQ(with[face].pixels.size(), without[face].pixels.size());
        for (size_t i = 0; i < with[face].pixels.size(); ++i) differ += with[face].pixels[i] != without[face].pixels[i];
        for (size_t i = 3; i < with[face].pixels.size(); i += 4) hits += with[face].pixels[i] < float(PRISM_MISS_DISTANCE);
      }
      EXPECT_EQ(differ, 0u);
      EXPECT_GT(hits, 0u);
    }
  }
}

namespace {
// Six faces of level 0 of the probe of `r`, read back.
std::vector<prism::ImageData> probeFaces(const prism::Context& ctx, prism::CommandRunner& runner, const prism::Renderer& r) {
  std::vector<prism::ImageData> faces;
  for (uint32_t face = 0; face < 6; ++face)
    faces.push_back(prism::readbackImage(ctx, runner, r.probe().cube(), prism::ProbePass::kReadyState, 0, face));
  return faces;
}
}  // namespace

TEST_F(GpuTest, ProbeKeepsOnlyTexelsNothingThatMovedCanReachAndGivesTheWholeRendersCube) {
  // The probe render renders again only the rows of texels whose ray or shadow rays may meet
  // something that moved since its last render, told from each texel's hit distance then
  // (frame/probe_history.h; RenderSettings::probeKeepsTexels): frame after frame, every texel of
  // level 0, radiance and distance, is the same to the bit as where every texel is rendered every
  // frame. On the dynamic demo (a directional light), the same with a point and a spot light, and
  // a crowd with a BLEND veil (the rays go on through it: everything is rendered); and the image
  // shaded with it. The frames move the objects by a sixtieth of a second, then hold still (the
  // probe is neither rendered nor filtered: Renderer::keptProbes), then jump
  // by 0.15 s (their bounds then and now apart), then by a second (what moved covers more than a
  // quarter of the probe's view: everything is rendered).
  prism::Scene dynamic = prism::test::shippedScenes().front().second;
  prism::Scene lamps = dynamic;
  prism::Light point;
  point.type = prism::Light::Type::Point;
  point.position = glm::vec3(0.5f, 2.5f, 0.8f);
  point.intensity = 6.0f;
  prism::Light spot = point;
  spot.type = prism::Light::Type::Spot;
  spot.position = glm::vec3(-2.0f, 3.0f, -1.0f);
  spot.direction = glm::normalize(glm::vec3(0.6f, -1.0f, 0.3f));
  spot.outerConeAngle = 0.9f;
  lamps.lights = {point, spot};
  struct Case {
    std::string name;
    prism::Scene scene;
    bool keeps;  // some texels are kept
  };
  const std::vector<Case> cases = {{"dynamic", dynamic, true}, {"point and spot lights", lamps, true},
                                   {"crowd with a veil", crowdAroundTheProbe(32), false}};
  const std::vector<double> times = {0.25, 0.25 + 1.0 / 60, 0.25 + 2.0 / 60, 0.25 + 2.0 / 60, 0.43, 0.43 + 1.0 / 60, 1.45};
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    ASSERT_EQ(c.scene.probe.update, prism::ProbeSettings::Update::EveryFrame);
    prism::RenderSettings s;
    s.width = 64;
    s.height = 36;
    prism::RenderSettings every = s;
    every.probeKeepsTexels = false;
    prism::Renderer keeping(*ctx, c.scene, s), whole(*ctx, c.scene, every);
    ASSERT_EQ(keeping.probe().phases(), prism::ProbePass::Phases::TraceThenShadeHits);
    uint32_t moving = 0, keptBefore = 0;
    for (const prism::Object& o : c.scene.objects) moving += !o.hero && (o.orbit || o.spin);
    for (size_t f = 0; f < times.size(); ++f) {
      SCOPED_TRACE("frame " + std::to_string(f));
      keeping.renderFrame(times[f], prism::TimingClock::Timestamps);
      whole.renderFrame(times[f], prism::TimingClock::Timestamps);
      const auto a = probeFaces(*ctx, *runner, keeping), b = probeFaces(*ctx, *runner, whole);
      size_t differ = 0;
      for (uint32_t face = 0; face < 6; ++face) {
        ASSERT_EQ(a[face].pixels.size(), b[face].pixels.size());
        for (size_t i = 0; i < a[face].pixels.size(); ++i) differ += a[face].pixels[i] != b[face].pixels[i];
      }
      EXPECT_EQ(differ, 0u);
      // And all that is filtered from it and shaded with it: the image, to the bit.
      const prism::ImageData da = keeping.readHdr(), db = whole.readHdr();
      ASSERT_EQ(da.pixels.size(), db.pixels.size());
      size_t imageDiffers = 0;
      for (size_t i = 0; i < da.pixels.size(); ++i) imageDiffers += da.pixels[i] != db.pixels[i];
      EXPECT_EQ(imageDiffers, 0u);
      const uint32_t kept = keeping.probeShadedRows(), all = whole.probeShadedRows();
      const bool jump = f + 1 == times.size();
      if (f == 0 || jump) EXPECT_EQ(keeping.probeChangedObjects(), -1);
      if (f == 0 || jump || !c.keeps) {  // the first render, a jump, or coverage: every row with a hit
        EXPECT_EQ(kept, all);
        continue;
      }
      const bool still = times[f] == times[f - 1];
      EXPECT_EQ(keeping.probeChangedObjects(), int(moving));  // (a still frame: the render before it)
      EXPECT_GT(all, 0u);
      // A still frame neither renders nor filters the probe (nothing it depends on changed).
      EXPECT_EQ(keeping.keptProbes(), still ? keptBefore + 1 : keptBefore);
      keptBefore = keeping.keptProbes();
      if (!still) EXPECT_LT(kept, all / 2);
    }
  }
}
