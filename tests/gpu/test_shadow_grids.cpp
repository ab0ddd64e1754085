// Directional lights' shadow grids (engine/passes/shadow_grids.h): where the rays walk the top
// level, a directional light's shadow rays test only their cell's objects. The lists are
// conservative, so the shading pass, the probe render and the reference give the images that the
// walk of the top level gives, to the bit, with glass, coverage, meshes, planes, a point light
// beside the directional ones, and moving objects.
#include <array>
#include <random>
#include <string>

#include "frame/renderer.h"
#include "gpu/gpu_test.h"
#include "io/paths.h"
#include "passes/shadow_grids.h"
#include "scene/scene.h"
#include "vk/transfer.h"

using prism::test::GpuTest;

namespace {
prism::Scene crowdOnAGround() {
  std::mt19937 rng(8);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::string objects = R"({"type": "sphere", "center": [0, 0.6, 0], "radius": 0.6, "material": "glass", "hero": true},
      {"type": "plane", "center": [0, 0, 0], "size": [9, 9], "material": "grey"},
      {"type": "sphere", "center": [1.5, 1.5, 0.5], "radius": 0.5, "material": "veil"},
      {"type": "mesh", "file": ")" + (prism::assetDirectory() / "meshes" / "spot" / "spot_triangulated.obj").string() +
                        R"(", "position": [-1.5, 0.7, 1.5], "rotation": [0, 140, 0], "scale": 0.7, "material": "red"})";
  for (int k = 0; k < 24; ++k) {
    const float x = 3.5f * u(rng), y = 0.4f + 2.0f * std::abs(u(rng)), z = 3.5f * u(rng), r = 0.15f + 0.2f * std::abs(u(rng));
    char buf[320];
    if (k % 3 == 0)
      std::snprintf(buf, sizeof buf, R"(, {"type": "box", "center": [%.3f, %.3f, %.3f], "halfExtents": [%.3f, %.3f, %.3f], "rotation": [10, %d, 0], "material": "%s"})",
                    x, y, z, r, 0.7f * r, 1.2f * r, 20 * k, k % 2 ? "red" : "tinted");
    else
      std::snprintf(buf, sizeof buf, R"(, {"type": "sphere", "center": [%.3f, %.3f, %.3f], "radius": %.3f, "material": "%s"%s})", x, y, z, r,
                    k % 4 == 1 ? "tinted" : "red", k % 5 == 2 ? R"(, "animation": {"orbit": {"center": [0, 0, 0], "axis": [0, 1, 0], "period": 4}})" : "");
    objects += buf;
  }
  prism::Scene scene = prism::parseScene(R"({"camera": {"position": [0, 4, 8], "target": [0, 0.5, 0], "fovY": 45},
      "environment": {"file": ")" + (prism::assetDirectory() / "env" / "studio_small_03_1k.hdr").string() + R"("},
      "materials": {"glass": {"baseColor": [0.9, 1, 0.9], "roughness": 0, "ior": 1.5, "transmission": 1},
                    "tinted": {"baseColor": [0.5, 0.7, 1], "roughness": 0.1, "ior": 1.4, "transmission": 0.8},
                    "red": {"baseColor": [0.8, 0.1, 0.05], "roughness": 0.5},
                    "grey": {"baseColor": [0.5, 0.5, 0.5], "roughness": 0.8},
                    "veil": {"baseColor": [0.2, 0.9, 0.3], "roughness": 0.4}},
      "objects": [)" + objects + R"(],
      "lights": [{"type": "directional", "direction": [-0.3, -1, -0.4], "intensity": 2},
                 {"type": "point", "position": [2, 3, 2], "intensity": 6},
                 {"type": "directional", "direction": [0.8, -0.5, 0.1], "intensity": 0.7}],
      "probe": {"size": 24}})",
                                         "test", ".");
  prism::test::blendMaterial(scene, "veil", 0.5f);
  return scene;
}

size_t valuesApart(const prism::ImageData& a, const prism::ImageData& b) { return prism::test::valuesApart(a, b).count; }
}  // namespace

TEST_F(GpuTest, ShadowRaysTestingTheirGridCellsObjectsChangeNoPixel) {
  const prism::Scene scene = crowdOnAGround();
  ASSERT_TRUE(prism::sceneUsesShadowGrids(scene));
  for (bool reference : {false, true}) {
    SCOPED_TRACE(reference ? "the reference" : "the frame");
    std::array<prism::ImageData, 2> images;
    std::array<std::vector<prism::ImageData>, 2> probes;
    for (int k = 0; k < 2; ++k) {
      prism::RenderSettings s;
      s.width = reference ? 48 : 160;
      s.height = reference ? 27 : 90;
      s.reference = reference;
      s.referenceSamples = 4;
      s.shading.shadowTechnique = prism::ShadingOptions::ShadowTechnique::Rays;
      s.shading.shadowGrids = k == 0;
      prism::Renderer r(*ctx, scene, s);
      for (double t : {0.0, 0.7}) r.renderFrame(t, prism::TimingClock::Fenced);
      images[k] = r.readHdr();
      EXPECT_EQ(r.tracedShadowGrids(), k == 0);  // (the constant reached the pipelines, or not)
      if (!reference)
        for (uint32_t face = 0; face < 6; ++face)
          probes[k].push_back(prism::readbackImage(*ctx, *runner, r.probe().cube(), prism::ProbePass::kReadyState, 0, face));
    }
    EXPECT_EQ(valuesApart(images[0], images[1]), 0u) << "of " << images[0].pixels.size() << " channel values";
    for (size_t face = 0; face < probes[0].size(); ++face) EXPECT_EQ(valuesApart(probes[0][face], probes[1][face]), 0u) << "probe face " << face;
  }
}

TEST_F(GpuTest, ShadowGridsAreFixedForARenderersLife) {
  // The tracers are specialized on them: a running renderer refuses to change them, as it refuses
  // to turn shadows on or off, and takes the same options again.
  prism::RenderSettings s;
  s.width = 32;
  s.height = 18;
  prism::Renderer r(*ctx, crowdOnAGround(), s);
  prism::ShadingOptions options = r.settings().shading;
  EXPECT_NO_THROW(r.setShading(options));
  options.shadowGrids = !options.shadowGrids;
  EXPECT_THROW(r.setShading(options), prism::Error);
}

// Shadow rays that can meet only opaque surfaces stop at their first hit, the hit's surface and
// material never made (ShadingOptions::opaqueShadowHits): in the shading pass the draws whose
// casters are all opaque (PRISM_VARIANT_OPAQUE_CASTERS), in the probe render and the reference a
// scene whose rays meet no surface that lets light through. The same image, with glass, a
// transmitting tint and a BLEND veil that cast shadows through themselves, and a mesh: the probe
// and the reference to the bit; the frame, whose draws change pipelines, within llvmpipe's rounding
// of a pipeline's other code (measured: 5 of 57 600 channel values, one fp16 step; with the shadows
// wrongly cut off where they fall through the tint or the veil, 2 615 values, up to 14 % apart).
TEST_F(GpuTest, ShadowRaysStoppedAtTheirFirstOpaqueHitChangeNoPixel) {
  const prism::Scene crowd = crowdOnAGround();
  prism::Scene opaque = crowd;  // but for the hero's glass, which the probe never meets
  for (prism::Material& m : opaque.materials)
    if (m.name != "glass") {
      m.transmission = 0.0f;
      m.alphaMode = prism::Material::AlphaMode::Opaque;
    }
  prism::Scene allOpaque = opaque;
  for (prism::Material& m : allOpaque.materials) m.transmission = 0.0f;
  struct Case {
    const char* name;
    const prism::Scene* scene;
    bool reference;
    bool probeStops;  // the probe's shadow rays stop at their first hit
    bool traced;      // trace correction: a traced lookup shades what it meets anywhere (its draw's rays never stop)
  };
  for (const Case& c : {Case{"the crowd", &crowd, false, false, false}, Case{"opaque but the hero", &opaque, false, true, false},
                        Case{"traced lookups", &opaque, false, true, true}, Case{"the reference, all opaque", &allOpaque, true, true, false}}) {
    SCOPED_TRACE(c.name);
    std::array<prism::ImageData, 2> images;
    std::array<std::vector<prism::ImageData>, 2> probes;
    std::array<uint32_t, 2> stopping{};
    for (int k = 0; k < 2; ++k) {
      prism::RenderSettings s;
      s.width = c.reference ? 48 : 160;
      s.height = c.reference ? 27 : 90;
      s.reference = c.reference;
      s.referenceSamples = 4;
      s.shading.shadowTechnique = prism::ShadingOptions::ShadowTechnique::Rays;
      s.shading.opaqueShadowHits = k == 0;
      if (c.traced) s.shading.correction = prism::ShadingOptions::Correction::Trace;
      prism::Renderer r(*ctx, *c.scene, s);
      for (double t : {0.0, 0.7}) r.renderFrame(t, prism::TimingClock::Fenced);
      images[k] = r.readHdr();
      stopping[k] = r.opaqueCasterDraws();
      EXPECT_EQ(r.probeStopsShadowRaysAtTheirFirstHit(), k == 0 && c.probeStops);
      if (!c.reference)
        for (uint32_t face = 0; face < 6; ++face)
          probes[k].push_back(prism::readbackImage(*ctx, *runner, r.probe().cube(), prism::ProbePass::kReadyState, 0, face));
    }
    if (!c.reference) {
      // Some of the objects' shadow rays stop at their first hit (not those under the see-through
      // ones, nor, with traced lookups, those whose lookups trace: the rough ones do not).
      EXPECT_GT(stopping[0], 0u);
      EXPECT_LT(stopping[0], uint32_t(c.scene->objects.size()));
      EXPECT_EQ(stopping[1], 0u);
    }
    if (c.reference)
      EXPECT_EQ(valuesApart(images[0], images[1]), 0u) << "of " << images[0].pixels.size() << " channel values";
    else
      prism::test::expectWithinRounding(images[0], images[1]);
    for (size_t face = 0; face < probes[0].size(); ++face) EXPECT_EQ(valuesApart(probes[0][face], probes[1][face]), 0u) << "probe face " << face;
  }
}

TEST_F(GpuTest, ARendererWhoseMaterialsTurnGlassIsOutdated) {
  // Its tracers were specialized on what the materials had (coverage, transmission: constants 3
  // and 6, and so what stops a shadow ray); a viewer's edit that gives a material glass makes them wrong.
  prism::Scene scene = crowdOnAGround();
  for (prism::Material& m : scene.materials) {
    m.transmission = 0.0f;
    m.alphaMode = prism::Material::AlphaMode::Opaque;
  }
  prism::RenderSettings s;
  s.width = 32;
  s.height = 18;
  prism::Renderer r(*ctx, scene, s);
  EXPECT_FALSE(r.tracersOutdatedByMaterials());
  scene.materials.back().transmission = 1.0f;
  EXPECT_TRUE(r.tracersOutdatedByMaterials());
  scene.materials.back().transmission = 0.0f;
  EXPECT_FALSE(r.tracersOutdatedByMaterials());
  scene.materials.front().alphaMode = prism::Material::AlphaMode::Blend;
  EXPECT_TRUE(r.tracersOutdatedByMaterials());
}
