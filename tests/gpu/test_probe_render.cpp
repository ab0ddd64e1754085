// The probe render in two dispatches (ProbePass::Phases::TraceThenShadeHits: the rays alone, the
// misses written, then only the rows of texels with a hit shaded) against one: every texel of the
// probe the same to the bit, radiance and distance, on the shipped scenes, a time-sliced one and
// a probe that sees nothing but the environment.
#include <algorithm>
#include <cmath>
#include <string>

#include "frame/renderer.h"
#include "gpu/gpu_test.h"
#include "io/paths.h"
#include "scene/scene.h"
#include "vk/transfer.h"

using prism::test::GpuTest;

namespace {

// The probe's level 0, all six faces, after `frames` frames of 1/60 s from t = 0.25 s.
std::vector<prism::ImageData> probeAfter(const prism::Context& ctx, prism::CommandRunner& runner, const prism::Scene& scene,
                                         prism::ProbePass::Phases phases, uint32_t frames, uint32_t* rows = nullptr) {
  prism::RenderSettings s;
  s.width = 64;
  s.height = 36;
  s.probePhases = phases;
  prism::Renderer r(ctx, scene, s);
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
  // Auto: two phases where the rays test the objects in turn, one where they walk the top level.
  for (const auto& [name, phases] : {std::pair{"dynamic", prism::ProbePass::Phases::TraceThenShadeHits},
                                     std::pair{"twelve spheres", prism::ProbePass::Phases::OnePass}}) {
    const auto it = std::find_if(scenes.begin(), scenes.end(), [&](const auto& s) { return s.first == name; });
    ASSERT_NE(it, scenes.end());
    prism::Renderer r(*ctx, it->second, {64, 36});
    EXPECT_EQ(r.probe().phases(), phases) << name;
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
