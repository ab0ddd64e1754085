// The shading pass against the reference renderer (ray traced in compute, no probe), per pixel:
// a mirror sphere and a glass sphere alone in a distant environment (the probe then holds the
// environment, so every difference is the shading's), and the world-space lookup under a moving
// camera. Tolerances are on the tone-mapped display values (0..1) and on the linear RMSE.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "frame/renderer.h"
#include "gpu/gpu_test.h"
#include "io/image_compare.h"
#include "io/image_io.h"
#include "io/paths.h"
#include "scene/scene.h"

using prism::test::GpuTest;

namespace {

prism::Scene heroScene(const std::string& material, const std::string& camera, const std::string& env = "") {
  std::string environment =
      env.empty() ? R"({"file": ")" + (prism::assetDirectory() / "env" / "studio_small_03_1k.hdr").string() + R"("})" : env;
  return prism::parseScene(R"({"camera": )" + camera + R"(, "environment": )" + environment + R"(,
      "materials": {"mirror": {"baseColor": [1, 1, 1], "metallic": 1, "roughness": 0},
                    "glass": {"baseColor": [1, 1, 1], "roughness": 0, "ior": 1.52, "transmission": 1},
                    "diamond": {"baseColor": [1, 1, 1], "roughness": 0, "ior": 2.42, "transmission": 1}},
      "objects": [{"type": "sphere", "radius": 1, "material": ")" + material + R"(", "hero": true}],
      "probe": {"size": 256}})",
                           "test", ".");
}

const char* kCamera = R"({"position": [0, 0.3, 3.2], "target": [0, 0, 0], "fovY": 45})";

struct Pair {
  prism::ImageData probeDisplay, probeHdr, refDisplay, refHdr;
};

Pair renderBoth(const prism::Context& ctx, const prism::Scene& scene, uint32_t w, uint32_t h,
                prism::ShadingOptions options = {}) {
  Pair p;
  prism::RenderSettings s;
  s.width = w;
  s.height = h;
  s.shading = options;
  {
    prism::Renderer r(ctx, scene, s);
    r.renderFrame(0.0, prism::TimingClock::Fenced);
    p.probeDisplay = r.readDisplay();
    p.probeHdr = r.readHdr();
  }
  s.reference = true;
  prism::Renderer r(ctx, scene, s);
  r.renderFrame(0.0, prism::TimingClock::Fenced);
  p.refDisplay = r.readDisplay();
  p.refHdr = r.readHdr();
  return p;
}

// Fraction of pixels whose display value differs by more than `tol` in some channel.
double fractionOver(const prism::ImageData& a, const prism::ImageData& b, float tol) {
  return prism::compareImages(a, b, tol).fractionOver;
}

}  // namespace

TEST_F(GpuTest, MirrorSphereMatchesTheReferenceRendererPerPixel) {
  Pair p = renderBoth(*ctx, heroScene("mirror", kCamera), 160, 120);
  prism::ImageError display = prism::compareImages(p.probeDisplay, p.refDisplay, 4.0 / 255.0);
  prism::ImageError linear = prism::compareImages(p.probeHdr, p.refHdr);
  // Level 0 of a 256 probe against the reference's direct lookups of the 256 environment cube.
  EXPECT_LT(display.fractionOver, 0.002) << prism::formatImageError(display);
  EXPECT_LT(display.maxAbs, 0.1) << prism::formatImageError(display);
  EXPECT_LT(linear.relativeRmse, 0.005) << prism::formatImageError(linear);
}

TEST_F(GpuTest, GlassSphereMatchesTheReferenceRendererPerPixelRimsIncluded) {
  // Both interfaces, internal reflections and the grazing rim (where Fresnel goes to 1).
  for (const char* material : {"glass", "diamond"}) {
    Pair p = renderBoth(*ctx, heroScene(material, kCamera), 160, 120);
    prism::ImageError display = prism::compareImages(p.probeDisplay, p.refDisplay, 4.0 / 255.0);
    prism::ImageError linear = prism::compareImages(p.probeHdr, p.refHdr);
    EXPECT_LT(display.fractionOver, 0.01) << material << ": " << prism::formatImageError(display);
    EXPECT_LT(linear.relativeRmse, 0.02) << material << ": " << prism::formatImageError(linear);
    for (float v : p.probeHdr.pixels) ASSERT_TRUE(std::isfinite(v));
  }
}

TEST_F(GpuTest, SchlickCostsMeasurableErrorOnGlass) {
  // The fast option is worse than exact Fresnel against the exact reference, but close.
  prism::Scene scene = heroScene("diamond", kCamera);
  Pair exact = renderBoth(*ctx, scene, 96, 72);
  prism::ShadingOptions schlick;
  schlick.fresnel = prism::ShadingOptions::Fresnel::Schlick;
  Pair fast = renderBoth(*ctx, scene, 96, 72, schlick);
  prism::ImageError eExact = prism::compareImages(exact.probeHdr, exact.refHdr);
  prism::ImageError eFast = prism::compareImages(fast.probeHdr, fast.refHdr);
  std::printf("diamond sphere: exact Fresnel %s\n                Schlick       %s\n",
              prism::formatImageError(eExact).c_str(), prism::formatImageError(eFast).c_str());
  EXPECT_LT(4.0 * eExact.rmse, eFast.rmse);
  EXPECT_LT(eFast.relativeRmse, 0.25);
}

TEST_F(GpuTest, MovingTheCameraMovesReflectionsAsAWorldSpaceLookupMust) {
  // A mirror sphere seen from two sides: the pixel at the sphere's center reflects the direction
  // back to the camera, so it shows the environment behind the camera, different for each camera;
  // an eye-space lookup would show the same colour in both. Checked against the reference.
  const char* cameras[] = {R"({"position": [0, 0, 3.5], "target": [0, 0, 0], "fovY": 40})",
                           R"({"position": [3.5, 0, 0], "target": [0, 0, 0], "fovY": 40})"};
  // A direction-coded environment: each direction has its own colour (0.5 + 0.5 d).
  prism::ImageData coded{128, 64, 4, std::vector<float>(128 * 64 * 4, 1.0f)};
  for (uint32_t y = 0; y < 64; ++y)
    for (uint32_t x = 0; x < 128; ++x) {
      double phi = 2.0 * M_PI * (x + 0.5) / 128.0, theta = M_PI * (y + 0.5) / 64.0;
      glm::vec3 d(std::sin(theta) * std::sin(phi), std::cos(theta), std::sin(theta) * std::cos(phi));
      for (int c = 0; c < 3; ++c) coded.at(x, y, c) = 0.5f + 0.5f * d[c];
    }
  std::string file = ::testing::TempDir() + "prism_direction_coded.exr";
  prism::writeImage(file, coded);
  std::string env = R"({"file": ")" + file + R"("})";
  glm::vec3 centre[2];
  for (int i = 0; i < 2; ++i) {
    Pair p = renderBoth(*ctx, heroScene("mirror", cameras[i], env), 64, 64);
    for (int c = 0; c < 3; ++c) {
      centre[i][c] = p.probeDisplay.at(32, 32, c);
      EXPECT_NEAR(p.probeDisplay.at(32, 32, c), p.refDisplay.at(32, 32, c), 0.03f) << "camera " << i;
    }
    EXPECT_LT(fractionOver(p.probeDisplay, p.refDisplay, 8.0f / 255.0f), 0.03) << "camera " << i;
  }
  EXPECT_GT(glm::length(centre[0] - centre[1]), 0.1f);
}

TEST_F(GpuTest, LocalCorrectionReducesTheMirrorsErrorNearWalls) {
  // The local-reflection demo: a mirror sphere near the walls of a room, the probe at the room's
  // center. On the mirror's pixels (where the reference sees it) box projection, the distance
  // march and the scene trace all cut the error of the far-away assumption.
  prism::Scene scene = prism::loadScene(prism::assetDirectory() / "scenes" / "local.json");
  double rmse[4];
  for (int c = 0; c < 4; ++c) {
    prism::ShadingOptions o;
    o.correction = prism::ShadingOptions::Correction(c);
    Pair p = renderBoth(*ctx, scene, 160, 90, o);
    std::vector<uint8_t> mask = prism::ReferencePass::objectMask(p.refHdr, 0);  // object 0, the mirror
    prism::ImageError e = prism::compareImages(p.probeHdr, p.refHdr, 0.0, mask);
    ASSERT_GT(e.pixels, 100u);
    rmse[c] = e.relativeRmse;
    std::printf("correction %s: mirror %s\n", prism::name(o.correction), prism::formatImageError(e).c_str());
  }
  EXPECT_LT(rmse[1], 0.9 * rmse[0]);
  EXPECT_LT(rmse[2], 0.9 * rmse[0]);
  // Tracing the scene: issue 15's goal is at most a quarter of the uncorrected error (measured
  // here: about a tenth); box and march stay near 40 % (a proxy box or the probe's own view can
  // not show the walls as the mirror sees them, at grazing angles).
  EXPECT_LT(rmse[3], 0.25 * rmse[0]);
  EXPECT_LT(rmse[3], 0.5 * std::min(rmse[1], rmse[2]));
}

TEST_F(GpuTest, TraceCorrectionLetsTheTorusSeeItself) {
  // The lecture's mirror torus: its probe leaves it out, so every lookup misses the torus's own
  // inner ring; tracing the scene finds it (measured at 320 x 180 by the bench: 0.0887 -> 0.0332).
  prism::Scene scene = prism::loadScene(prism::assetDirectory() / "scenes" / "classic.json");
  uint32_t hero = 0;
  while (hero < scene.objects.size() && !scene.objects[hero].hero) ++hero;
  ASSERT_LT(hero, scene.objects.size());
  double rmse[2];
  for (int k = 0; k < 2; ++k) {
    prism::ShadingOptions o;
    o.correction = k ? prism::ShadingOptions::Correction::Trace : prism::ShadingOptions::Correction::None;
    Pair p = renderBoth(*ctx, scene, 160, 90, o);
    std::vector<uint8_t> mask = prism::ReferencePass::objectMask(p.refHdr, hero);
    prism::ImageError e = prism::compareImages(p.probeDisplay, p.refDisplay, 0.0, mask);
    ASSERT_GT(e.pixels, 100u);
    rmse[k] = e.rmse;
    std::printf("correction %s: torus, display %s\n", prism::name(o.correction), prism::formatImageError(e).c_str());
  }
  EXPECT_LT(rmse[1], 0.6 * rmse[0]);
}

TEST_F(GpuTest, SphereMapCostsErrorAgainstTheCubeAtEqualMemory) {
  // The lecture's (docs/CONVENTIONS.md, *Sources*) sphere map, made each frame from the probe for the current view, at the cube's
  // memory (s^2 = 6 n^2): finite everywhere, and measurably worse than the cube on a mirror (its
  // texels are spread unevenly and the rim, the directions behind the sphere, is singular).
  prism::Scene scene = heroScene("mirror", kCamera);
  Pair cube = renderBoth(*ctx, scene, 160, 120);
  prism::ShadingOptions o;
  o.lookup = prism::ShadingOptions::Lookup::SphereMap;
  Pair sphere = renderBoth(*ctx, scene, 160, 120, o);
  for (float v : sphere.probeHdr.pixels) ASSERT_TRUE(std::isfinite(v));
  prism::ImageError eCube = prism::compareImages(cube.probeHdr, cube.refHdr);
  prism::ImageError eSphere = prism::compareImages(sphere.probeHdr, sphere.refHdr);
  std::printf("mirror sphere: cube map   %s\n               sphere map %s\n", prism::formatImageError(eCube).c_str(),
              prism::formatImageError(eSphere).c_str());
  EXPECT_LT(eCube.rmse, eSphere.rmse);
  EXPECT_LT(eSphere.relativeRmse, 0.2);  // still a usable image of the same environment
  EXPECT_EQ(prism::SphereMapPass::sizeFor(256), 627u);  // round(256 sqrt 6)
}
