// The frame on lavapipe with analytic expectations: a graphics pass rendered offscreen and read
// back, the probe rendered in compute, and its mip chain.
#include <cmath>

#include "frame/renderer.h"
#include "io/paths.h"
#include "vk/pipeline.h"
#include "vk/transfer.h"
#include "gpu/gpu_test.h"
#include "scene/scene.h"

using prism::test::GpuTest;

namespace {

const glm::vec3 kSky(0.25f, 0.5f, 1.0f);  // exactly representable in fp16

prism::Scene sceneFrom(const std::string& objects, const std::string& extra = "") {
  return prism::parseScene(R"({"camera": {"position": [0, 0, 4], "target": [0, 0, 0], "fovY": 40},
      "environment": {"color": [0.25, 0.5, 1.0]},
      "materials": {"mirror": {"baseColor": [1, 1, 1], "metallic": 1, "roughness": 0},
                    "plastic": {"baseColor": [0.5, 0.5, 0.5], "metallic": 0, "roughness": 0.5, "ior": 1.5},
                    "lamp": {"baseColor": [0, 0, 0], "emissive": [3, 2, 1]}},
      "objects": [)" + objects + "]" + extra + "}",
                           "test", ".");
}

// Settings that run every pass whatever the scene needs (to test the probe of an empty scene).
prism::RenderSettings everything(uint32_t w, uint32_t h) {
  prism::RenderSettings s;
  s.width = w;
  s.height = h;
  s.everything = true;
  return s;
}

}  // namespace

TEST_F(GpuTest, SkyOnlyFrameIsTheEnvironmentEverywhere) {
  prism::Scene scene = sceneFrom("");
  prism::Renderer renderer(*ctx, scene, {64, 36});
  renderer.renderFrame(0.0, prism::TimingClock::Timestamps);
  prism::ImageData hdr = renderer.readHdr();
  ASSERT_EQ(hdr.width, 64u);
  for (uint32_t y = 0; y < hdr.height; ++y)
    for (uint32_t x = 0; x < hdr.width; ++x)
      // fp16 target: lavapipe's conversion may land one half-ulp (2^-11 relative) below.
      for (int c = 0; c < 3; ++c) ASSERT_NEAR(hdr.at(x, y, c), kSky[c], 1e-3f * kSky[c]) << x << "," << y;
}

TEST_F(GpuTest, MirrorSphereInConstantEnvironmentVanishesIncludingRims) {
  // A perfect mirror (F = 1 at every angle for f0 = 1) in a constant environment reflects the
  // constant: the sphere is invisible, grazing rims and silhouettes included (no black rim, no NaN).
  prism::Scene scene = sceneFrom(R"({"type": "sphere", "radius": 1.2, "material": "mirror", "hero": true})");
  prism::Renderer renderer(*ctx, scene, {96, 64});
  renderer.renderFrame(0.0, prism::TimingClock::Fenced);
  prism::ImageData hdr = renderer.readHdr();
  for (uint32_t y = 0; y < hdr.height; ++y)
    for (uint32_t x = 0; x < hdr.width; ++x)
      for (int c = 0; c < 3; ++c) ASSERT_NEAR(hdr.at(x, y, c), kSky[c], 2e-3f * kSky[c]) << x << "," << y;
}

TEST_F(GpuTest, DielectricSphereCenterMatchesFresnelAtNormalIncidence) {
  // At the center pixel N = V: F = f0 = ((1.5-1)/(1.5+1))^2 = 0.04, and the pixel is
  // sky * (F + (1 - F) * albedo) with no lights.
  prism::Scene scene = sceneFrom(R"({"type": "sphere", "radius": 1.0, "material": "plastic", "hero": true})");
  prism::Renderer renderer(*ctx, scene, {65, 65});
  renderer.renderFrame(0.0, prism::TimingClock::Timestamps);
  prism::ImageData hdr = renderer.readHdr();
  const float f0 = 0.04f, expected = f0 + (1.0f - f0) * 0.5f;
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(hdr.at(32, 32, c), kSky[c] * expected, 5e-3f * kSky[c]) << c;
}

TEST_F(GpuTest, ProbeOfConstantEnvironmentIsConstantInEveryLevel) {
  prism::Scene scene = sceneFrom("", R"(, "probe": {"size": 16})");
  prism::Renderer renderer(*ctx, scene, everything(16, 16));  // no object: the plan would skip the probe
  renderer.renderFrame(0.0, prism::TimingClock::Timestamps);
  const prism::Image& cube = renderer.probe().cube();
  ASSERT_EQ(renderer.probe().levels(), 5u);
  for (uint32_t mip = 0; mip < 5; ++mip)
    for (uint32_t face = 0; face < 6; ++face) {
      prism::ImageData img = prism::readbackImage(*ctx, *runner, cube, prism::ProbePass::kReadyState, mip, face);
      for (uint32_t i = 0; i < img.width * img.height; ++i) {
        // Trilinear environment lookups of a constant and solid-angle weighted means of equal values
        // leave a few float ulps.
        for (int c = 0; c < 3; ++c) ASSERT_NEAR(img.pixels[i * 4 + c], kSky[c], 1e-6f) << "mip " << mip << " face " << face;
        ASSERT_FLOAT_EQ(img.pixels[i * 4 + 3], float(PRISM_MISS_DISTANCE)) << "a miss stores PRISM_MISS_DISTANCE";
      }
    }
}

TEST_F(GpuTest, ProbeSeesAnObjectOnItsFaceAtItsDistance) {
  // An emissive sphere on +X seen from the origin lands in the centre of layer 0 (+X), at hit
  // distance 3 - 0.5; the opposite face sees only the environment.
  prism::Scene scene = sceneFrom(R"({"type": "sphere", "center": [3, 0, 0], "radius": 0.5, "material": "lamp"})",
                                 R"(, "probe": {"size": 16, "position": [0, 0, 0]})");
  prism::Renderer renderer(*ctx, scene, {16, 16});
  renderer.renderFrame(0.0, prism::TimingClock::Timestamps);
  const prism::Image& cube = renderer.probe().cube();
  prism::ImageData px = prism::readbackImage(*ctx, *runner, cube, prism::ProbePass::kReadyState, 0, 0);
  prism::ImageData nx = prism::readbackImage(*ctx, *runner, cube, prism::ProbePass::kReadyState, 0, 1);
  // Texel (7,7) looks along (1, 1/16, 1/16)-ish: inside the sphere's disc (half-angle 9.6 deg).
  // Its radiance is the emission plus the near-normal Fresnel reflection of the sky (F ~ f0 = 0.04
  // for a black dielectric of ior 1.5; Schlick at the hit's cos ~0.99 adds < 1e-6).
  const glm::vec3 emission(3, 2, 1);
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(px.at(7, 7, c), emission[c] + 0.04f * kSky[c], 2e-3f) << c;
  glm::vec3 d = glm::normalize(glm::vec3(1.0f, -(7.5f / 8.0f - 1.0f), -(7.5f / 8.0f - 1.0f)));
  // Ray-sphere distance along d for center (3,0,0), r = 0.5.
  float b = glm::dot(d, glm::vec3(3, 0, 0));
  float t = b - std::sqrt(b * b - (9.0f - 0.25f));
  EXPECT_NEAR(px.at(7, 7, 3), t, 2e-3f * t);
  EXPECT_EQ(px.at(0, 0, 0), kSky[0]);  // the corner of +X misses the small sphere
  EXPECT_EQ(nx.at(7, 7, 0), kSky[0]);
}

TEST_F(GpuTest, FramesAreDeterministic) {
  prism::Scene scene = sceneFrom(R"({"type": "sphere", "radius": 1.0, "material": "plastic", "hero": true},
      {"type": "sphere", "center": [2, 0, 0], "radius": 0.3, "material": "lamp",
       "animation": {"orbit": {"period": 3}}})");
  auto render = [&] {
    prism::Renderer renderer(*ctx, scene, {48, 32});
    for (int i = 0; i < 3; ++i) renderer.renderFrame(i / 60.0, prism::TimingClock::Timestamps);
    return renderer.readDisplay();
  };
  prism::ImageData a = render(), b = render();
  EXPECT_EQ(a.pixels, b.pixels);
}

TEST_F(GpuTest, SpecializingBeforeTheDriverChangesNoValueOfTheDemo) {
  // Every pipeline of the demo's frame (its probe passes, its shading variants: glass with
  // shadow rays, the split ground, the sky) with its constants applied by SPIRV-Tools, and by
  // the driver: the HDR image is the same, bit for bit.
  const prism::Scene scene = prism::loadScene(prism::assetDirectory() / "scenes" / "dynamic.json");
  auto render = [&](bool beforeDriver) {
    prism::setSpecializeBeforeDriver(beforeDriver);
    prism::Renderer renderer(*ctx, scene, {64, 36});
    for (int i = 0; i < 2; ++i) renderer.renderFrame(i / 60.0, prism::TimingClock::Fenced);
    prism::setSpecializeBeforeDriver(true);
    return renderer.readHdr();
  };
  const prism::ImageData before = render(true), driver = render(false);
  ASSERT_EQ(before.pixels.size(), driver.pixels.size());
  EXPECT_EQ(before.pixels, driver.pixels);
}

TEST_F(GpuTest, OnChangeProbeIsUpdatedOnlyWhenWhatItSeesMoves) {
  // A static scene: after the first frame the probe passes are skipped, and the image is the one
  // the every-frame policy gives. A moving object (not the hero) brings the updates back. The
  // every-frame policy skips them too where nothing the probe depends on changed
  // (RenderSettings::probeKeepsTexels, frame/probe_history.h), not with the option off.
  const std::string objects = R"({"type": "sphere", "radius": 1.0, "material": "mirror", "hero": true},
      {"type": "sphere", "center": [2, 0, 0], "radius": 0.3, "material": "lamp"})";
  auto run = [&](const std::string& objs, const char* update, std::vector<bool>* probeRan, bool keeps = true) {
    prism::Scene scene = sceneFrom(objs, std::string(R"(, "probe": {"size": 16, "update": ")") + update + "\"}");
    prism::RenderSettings settings{48, 32};
    settings.probeKeepsTexels = keeps;
    prism::Renderer renderer(*ctx, scene, settings);
    for (int i = 0; i < 3; ++i) {
      prism::FrameTiming t = renderer.renderFrame(i / 60.0, prism::TimingClock::Timestamps);
      for (const auto& p : t.passes)
        if (p.name == "probe render") probeRan->push_back(!p.skipped);
    }
    return renderer.readHdr();
  };
  std::vector<bool> ranOnChange, ranEvery, ranEveryTexel, ranMoving;
  prism::ImageData onChange = run(objects, "onChange", &ranOnChange);
  prism::ImageData every = run(objects, "everyFrame", &ranEvery);
  prism::ImageData everyTexel = run(objects, "everyFrame", &ranEveryTexel, false);
  EXPECT_EQ(ranOnChange, (std::vector<bool>{true, false, false}));
  EXPECT_EQ(ranEvery, (std::vector<bool>{true, false, false}));
  EXPECT_EQ(ranEveryTexel, (std::vector<bool>{true, true, true}));
  EXPECT_EQ(onChange.pixels, everyTexel.pixels);
  EXPECT_EQ(every.pixels, everyTexel.pixels);
  const std::string moving = R"({"type": "sphere", "radius": 1.0, "material": "mirror", "hero": true},
      {"type": "sphere", "center": [2, 0, 0], "radius": 0.3, "material": "lamp", "animation": {"orbit": {"period": 3}}})";
  run(moving, "onChange", &ranMoving);
  EXPECT_EQ(ranMoving, (std::vector<bool>{true, true, true}));
}

TEST_F(GpuTest, SixFaceEnvironmentKeepsFaceOrderAndOrientation) {
  // Six face images in layer order (+X, -X, +Y, -Y, +Z, -Z), each oriented as a Vulkan layer: a
  // probe of the same size renders each environment texel back at its own texel.
  namespace fs = std::filesystem;
  fs::path dir = fs::temp_directory_path() / ("prism_faces_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const uint32_t n = 8;
  std::string faces;
  for (uint32_t f = 0; f < 6; ++f) {
    prism::ImageData img;
    img.width = img.height = n;
    img.pixels.resize(n * n * 4);
    for (uint32_t j = 0; j < n; ++j)
      for (uint32_t i = 0; i < n; ++i) {
        img.at(i, j, 0) = float(f + 1);        // which face
        img.at(i, j, 1) = float(i + 1) / 8.0f;  // column (fp32 probe: exact)
        img.at(i, j, 2) = float(j + 1) / 8.0f;  // row
        img.at(i, j, 3) = 1.0f;
      }
    fs::path file = dir / ("face" + std::to_string(f) + ".exr");
    prism::writeImage(file, img);
    faces += (f ? ", \"" : "\"") + file.string() + "\"";
  }
  prism::Scene scene = prism::parseScene(R"({"environment": {"faces": [)" + faces + R"(]}, "probe": {"size": 8}})",
                                         "faces", dir);
  prism::Renderer renderer(*ctx, scene, everything(8, 8));  // no object: the plan would skip the probe
  renderer.renderFrame(0.0, prism::TimingClock::Timestamps);
  for (uint32_t f = 0; f < 6; ++f) {
    prism::ImageData got = prism::readbackImage(*ctx, *runner, renderer.probe().cube(), prism::ProbePass::kReadyState, 0, f);
    for (uint32_t j = 0; j < n; ++j)
      for (uint32_t i = 0; i < n; ++i) {
        ASSERT_NEAR(got.at(i, j, 0), float(f + 1), 1e-5f) << "face " << f;
        ASSERT_NEAR(got.at(i, j, 1), float(i + 1) / 8.0f, 1e-5f) << "face " << f << " texel " << i << "," << j;
        ASSERT_NEAR(got.at(i, j, 2), float(j + 1) / 8.0f, 1e-5f) << "face " << f << " texel " << i << "," << j;
      }
  }
  fs::remove_all(dir);
}

TEST_F(GpuTest, FramePlanDoesOnlyTheWorkTheSceneNeeds) {
  // Level l has roughness l/4 (16-texel probe, 5 levels): a mirror reads level 0, roughness 0.5
  // reads level 2, roughness 0.6 reads levels 2 and 3; only non-metals need irradiance.
  prism::Scene metals = sceneFrom(R"({"type": "sphere", "radius": 1, "material": "mirror", "hero": true},
      {"type": "sphere", "center": [2, 0, 0], "radius": 0.4, "material": "mirror"})",
                                  R"(, "probe": {"size": 16})");
  metals.materials.push_back({"rough", glm::vec3(0.9f), 1.0f, 0.6f});  // metallic, roughness 0.6
  metals.objects[1].material = uint32_t(metals.materials.size() - 1);
  prism::FramePlan plan = prism::framePlan(metals, 5);
  EXPECT_TRUE(plan.probe);
  EXPECT_EQ(plan.levels, (std::vector<bool>{true, false, true, true, false}));
  EXPECT_FALSE(plan.irradiance);
  prism::Scene plastic = sceneFrom(R"({"type": "sphere", "radius": 1, "material": "plastic", "hero": true})");
  EXPECT_EQ(prism::framePlan(plastic, 5).levels, (std::vector<bool>{false, false, true, false, false}));
  EXPECT_TRUE(prism::framePlan(plastic, 5).irradiance);
  EXPECT_FALSE(prism::framePlan(sceneFrom(""), 5).probe);

  // The derived plan renders the same image as the everything-on plan, with fewer passes.
  auto render = [&](const prism::Scene& scene, bool all, size_t* passes) {
    prism::RenderSettings s = everything(48, 32);
    s.everything = all;
    prism::Renderer renderer(*ctx, scene, s);
    *passes = renderer.renderFrame(0.0, prism::TimingClock::Timestamps).passes.size();
    return renderer.readHdr();
  };
  for (const prism::Scene* scene : {&metals, &plastic}) {
    size_t derived = 0, all = 0;
    prism::ImageData a = render(*scene, false, &derived), b = render(*scene, true, &all);
    EXPECT_EQ(a.pixels, b.pixels);
    EXPECT_LT(derived, all);
  }
}
