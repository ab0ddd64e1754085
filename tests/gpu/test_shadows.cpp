// Direct lights cast shadows, in the shading pass, the reference renderer and the probe render,
// against computed expectations: a box above a white floor, lit by one directional light at 45
// degrees under a black sky, seen from straight above. Where the box hides the light, an opaque
// box leaves nothing; a clear glass box lets through what Fresnel leaves at its two faces, tinted.
#include <algorithm>
#include <cmath>
#include <string>

#include "gpu/gltf_quad.h"
#include "gpu/gpu_test.h"
#include "frame/renderer.h"
#include "optics.h"
#include "scene/scene.h"

using prism::test::GpuTest;

namespace {

// The floor is the hero (left out of the probe), so the probe sees only the box against the
// black sky: a black metal box (f0 = 0) or clear glass, both black there, so the floor gets no
// indirect light and all it shows is the light's. The light travels along (1, -1, 0): the box
// ([-0.5, 0.5] x [0.5, 1.5] x [-0.5, 0.5]) shadows the floor over x in [0, 2], |z| < 0.5; from
// above, x in [1, 1.8] of it is in view beside the box. `floorIsHero` false: the probe at (0, 3, 0)
// sees the floor too.
prism::Scene shadowScene(const std::string& box, bool floorIsHero = true) {
  const std::string json = R"({
    "camera": {"position": [0, 6, 0], "target": [0, 0, 0], "up": [0, 0, -1], "fovY": 40},
    "environment": {"color": [0, 0, 0]},
    "materials": {"floor": {"baseColor": [0.8, 0.8, 0.8], "roughness": 1.0},
                  "black": {"baseColor": [0, 0, 0], "metallic": 1.0, "roughness": 1.0},
                  "glass": {"baseColor": [1.0, 0.6, 0.3], "roughness": 0.0, "ior": 1.5, "transmission": 1.0}},
    "objects": [{"type": "plane", "size": [8, 8], "material": "floor", "hero": )" +
                           std::string(floorIsHero ? "true" : "false") + R"(},
                {"type": "box", "center": [0, 1, 0], "halfExtents": [0.5, 0.5, 0.5], "material": ")" + box + R"("}],
    "lights": [{"type": "directional", "direction": [1, -1, 0], "intensity": 3.0}],
    "probe": {"position": [0, 3, 0], "size": 64}
  })";
  return prism::parseScene(json, "shadows.json", PRISM_TEST_DATA);
}

using Technique = prism::ShadingOptions::ShadowTechnique;

prism::ImageData render(const prism::Context& ctx, const prism::Scene& scene, bool reference, bool shadows,
                        Technique technique = Technique::Rays) {
  prism::RenderSettings s;
  s.width = s.height = 64;
  s.reference = reference;
  s.referenceSamples = 16;
  s.shading.shadows = shadows;
  s.shading.shadowTechnique = technique;
  prism::Renderer r(ctx, scene, s);
  r.renderFrame(0.0, prism::TimingClock::Fenced);
  return r.readHdr();
}

// Mean rgb of the floor at x in [x0, x1], |z| < 0.3, seen from above: 64 pixels span
// 2 x 6 tan(20 degrees) world units; x to the right, z down the image.
glm::vec3 floorMean(const prism::ImageData& img, float x0, float x1) {
  const float pixelsPerUnit = 32.0f / (6.0f * std::tan(glm::radians(20.0f)));
  glm::vec3 sum(0.0f);
  int n = 0;
  for (uint32_t y = 0; y < 64; ++y)
    for (uint32_t x = 0; x < 64; ++x) {
      const float wx = (float(x) + 0.5f - 32.0f) / pixelsPerUnit, wz = (float(y) + 0.5f - 32.0f) / pixelsPerUnit;
      if (wx < x0 || wx > x1 || std::abs(wz) > 0.3f) continue;
      sum += glm::vec3(img.at(x, y, 0), img.at(x, y, 1), img.at(x, y, 2));
      ++n;
    }
  EXPECT_GT(n, 20);
  return sum / float(std::max(n, 1));
}

// What a clear glass box lets through along the light: two crossings at 45 degrees (the side x =
// 0.5 in, the top y = 1.5 out), each 1 - F, tinted once.
glm::vec3 glassPass() {
  const float F = prism::gpu::fresnelDielectric(std::sqrt(0.5f), 1.0f / 1.5f);
  return (1.0f - F) * (1.0f - F) * glm::vec3(1.0f, 0.6f, 0.3f);
}

}  // namespace

TEST_F(GpuTest, OpaqueBoxShadowsTheFloor) {
  // The shadowed floor (x in [1, 1.8]) keeps under 1 % of what it gets with shadows off, where it
  // matches the unshadowed floor on the other side (x in [-1.8, -1], within 3 %: the view differs),
  // in the shading pass (by shadow rays and by shadow maps) and the reference.
  const prism::Scene s = shadowScene("black");
  for (int run = 0; run < 3; ++run) {
    const bool reference = run == 2;
    const Technique technique = run == 1 ? Technique::Map : Technique::Rays;
    SCOPED_TRACE(reference ? "reference renderer" : run == 1 ? "shading pass, shadow maps" : "shading pass, shadow rays");
    const prism::ImageData on = render(*ctx, s, reference, true, technique), off = render(*ctx, s, reference, false);
    const glm::vec3 shadowed = floorMean(on, 1.0f, 1.8f), unshadowed = floorMean(off, 1.0f, 1.8f),
                    lit = floorMean(on, -1.8f, -1.0f);
    ASSERT_GT(unshadowed.r, 0.1f);
    for (int c = 0; c < 3; ++c) {
      EXPECT_LT(shadowed[c], 0.01f * unshadowed[c]) << "channel " << c;
      EXPECT_NEAR(lit[c], unshadowed[c], 0.03f * unshadowed[c]) << "channel " << c;
    }
  }
}

TEST_F(GpuTest, GlassBoxLetsThroughWhatFresnelLeaves) {
  // Through clear glass (IOR 1.5, tinted (1, 0.6, 0.3)) the floor gets (1 - F(45 degrees))^2 x the
  // tint of its light: 0.902 x tint of what it gets with shadows off, per channel within 1 %, in
  // the shading pass and the reference.
  const prism::Scene s = shadowScene("glass");
  const glm::vec3 pass = glassPass();
  ASSERT_NEAR(pass.r, 0.902f, 0.001f);
  for (bool reference : {false, true}) {
    SCOPED_TRACE(reference ? "reference renderer" : "shading pass");
    const glm::vec3 on = floorMean(render(*ctx, s, reference, true), 1.0f, 1.8f),
                    off = floorMean(render(*ctx, s, reference, false), 1.0f, 1.8f);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(on[c], pass[c] * off[c], 0.01f * pass[c] * off[c]) << "channel " << c;
  }
}

TEST_F(GpuTest, ProbeRenderSeesTheShadows) {
  // The probe at (0, 3, 0) looking down its -Y face sees the floor: the shadowed part (x in
  // [1, 1.8]) under 1 % of the lit part (x in [-1.8, -1]) behind an opaque box, and 0.902 x the
  // tint of it behind the glass one (within 3 %: the two parts are seen from different angles).
  auto probeFloor = [&](const prism::Scene& scene, float x0, float x1) {
    return prism::test::meanOverPlane(prism::test::renderProbeFace(*ctx, *runner, scene, 3), 3, glm::vec3(0, 3, 0), 1,
                                      [&](glm::vec3 p) { return p.x >= x0 && p.x <= x1 && std::abs(p.z) <= 0.3f; }, 11);
  };
  const prism::Scene opaque = shadowScene("black", false), glass = shadowScene("glass", false);
  const glm::vec3 lit = probeFloor(opaque, -1.8f, -1.0f), shadowed = probeFloor(opaque, 1.0f, 1.8f);
  const glm::vec3 throughGlass = probeFloor(glass, 1.0f, 1.8f), pass = glassPass();
  ASSERT_GT(lit.r, 0.1f);
  for (int c = 0; c < 3; ++c) {
    EXPECT_LT(shadowed[c], 0.01f * lit[c]) << "channel " << c;
    EXPECT_NEAR(throughGlass[c], pass[c] * lit[c], 0.03f * pass[c] * lit[c]) << "channel " << c;
  }
}

TEST_F(GpuTest, SpotLightConeFollowsKhrLightsPunctual) {
  // A spot 2 above a white floor pointing straight down, inner cone 20 degrees, outer 30, against
  // a point light at the same place under a black sky: directly below (angle < 10 degrees) they
  // agree; on the ring at 25 degrees the spot gives t^2 of the point's, t = (cos 25 - cos 30) /
  // (cos 20 - cos 30) (the extension's smooth falloff, within 3 %); beyond 35 degrees nothing.
  auto scene = [](const std::string& light) {
    return prism::parseScene(R"({
      "camera": {"position": [0, 6, 0], "target": [0, 0, 0], "up": [0, 0, -1], "fovY": 40},
      "environment": {"color": [0, 0, 0]},
      "materials": {"floor": {"baseColor": [0.8, 0.8, 0.8], "roughness": 1.0}},
      "objects": [{"type": "plane", "size": [8, 8], "material": "floor", "hero": true}],
      "lights": [)" + light + R"(],
      "probe": {"position": [0, 3, 0], "size": 16}})",
                             "spot.json", PRISM_TEST_DATA);
  };
  const prism::Scene spot = scene(R"({"type": "spot", "position": [0, 2, 0], "direction": [0, -1, 0], "intensity": 10,
                                       "innerConeAngle": 20, "outerConeAngle": 30})");
  const prism::Scene point = scene(R"({"type": "point", "position": [0, 2, 0], "intensity": 10})");
  // Per pixel of the 64 x 64 view from above: the floor point's angle a from the spot's axis
  // (tan a = distance / 2) gives the falloff t(a)^2 the spot must show against the point light.
  const float pixelsPerUnit = 32.0f / (6.0f * std::tan(glm::radians(20.0f)));
  const float cosInner = std::cos(glm::radians(20.0f)), cosOuter = std::cos(glm::radians(30.0f));
  // (With shadow maps too: the floor casts into them, and must not shadow itself.)
  for (int run = 0; run < 3; ++run) {
    const bool reference = run == 2;
    const Technique technique = run == 1 ? Technique::Map : Technique::Rays;
    SCOPED_TRACE(reference ? "reference renderer" : run == 1 ? "shading pass, shadow maps" : "shading pass, shadow rays");
    const prism::ImageData s = render(*ctx, spot, reference, true, technique), p = render(*ctx, point, reference, true, technique);
    int inside = 0, ramp = 0, outside = 0;
    for (uint32_t y = 0; y < 64; ++y)
      for (uint32_t x = 0; x < 64; ++x) {
        const float wx = (float(x) + 0.5f - 32.0f) / pixelsPerUnit, wz = (float(y) + 0.5f - 32.0f) / pixelsPerUnit;
        const float a = glm::degrees(std::atan(std::sqrt(wx * wx + wz * wz) / 2.0f));
        const float got = s.at(x, y, 0), lit = p.at(x, y, 0);
        const float t = std::clamp((std::cos(glm::radians(a)) - cosOuter) / (cosInner - cosOuter), 0.0f, 1.0f);
        if (a < 18.0f) {
          EXPECT_NEAR(got, lit, 0.01f * lit) << "pixel (" << x << ", " << y << ") at " << a << " degrees";
          ++inside;
        } else if (a > 21.0f && a < 29.0f) {
          EXPECT_NEAR(got, t * t * lit, 0.03f * t * t * lit + 1e-4f) << "pixel (" << x << ", " << y << ") at " << a << " degrees";
          ++ramp;
        } else if (a > 31.0f && std::abs(wx) < 3.5f && std::abs(wz) < 3.5f) {
          EXPECT_LT(got, 1e-4f) << "pixel (" << x << ", " << y << ") at " << a << " degrees";
          EXPECT_GT(lit, 0.01f);
          ++outside;
        }
      }
    EXPECT_GT(inside, 50);
    EXPECT_GT(ramp, 50);
    EXPECT_GT(outside, 50);
  }
}
