// The shading pass's shadow maps against its shadow rays (which are exact for punctual lights):
// a black box above a white floor under a black sky, seen from straight above, lit by each kind of
// light a map handles differently (a directional light's orthographic view, a narrow spot's one
// perspective view, a point light's and a wide spot's six). Per pixel, the fraction of the light
// that reaches the floor (shadows on over off) must match the rays' wherever the rays' own shadow
// is not within a pixel of its edge (at the edge, the map's texels and the pixel's footprint
// decide differently, by design). And which technique `auto` picks.
#include <algorithm>
#include <cmath>
#include <string>

#include "gpu/gpu_test.h"
#include "frame/renderer.h"
#include "passes/shadow_map_pass.h"
#include "scene/scene.h"

using prism::test::GpuTest;
using Technique = prism::ShadingOptions::ShadowTechnique;

namespace {

constexpr uint32_t kSize = 64;

prism::Scene boxScene(const std::string& light, const std::string& boxMaterial = "black") {
  return prism::parseScene(R"({
    "camera": {"position": [0, 6, 0], "target": [0, 0, 0], "up": [0, 0, -1], "fovY": 40},
    "environment": {"color": [0, 0, 0]},
    "materials": {"floor": {"baseColor": [0.8, 0.8, 0.8], "roughness": 1.0},
                  "black": {"baseColor": [0, 0, 0], "metallic": 1.0, "roughness": 1.0},
                  "glass": {"baseColor": [1, 1, 1], "roughness": 0.0, "ior": 1.5, "transmission": 1.0}},
    "objects": [{"type": "plane", "size": [8, 8], "material": "floor", "hero": true},
                {"type": "box", "center": [0, 1, 0], "halfExtents": [0.5, 0.5, 0.5], "rotation": [0, 30, 0], "material": ")" +
                               boxMaterial + R"("},
                {"type": "sphere", "center": [-1.5, 0.6, 1.2], "radius": 0.4, "material": "black"}],
    "lights": [)" + light + R"(],
    "probe": {"position": [0, 3, 0], "size": 16}
  })",
                           "shadow_maps.json", PRISM_TEST_DATA);
}

// Maps of 256 texels by default: two texels of the 8-unit floor per pixel, so that the normal
// offset (1.5 texels) moves a shadow's edge by under a pixel and a misplacement of a pixel (two
// texels) shows in the pixels compared.
prism::ImageData render(const prism::Context& ctx, const prism::Scene& scene, bool shadows, Technique technique,
                        Technique* used = nullptr, uint32_t mapSize = 256) {
  prism::RenderSettings s;
  s.width = s.height = kSize;
  s.shading.shadows = shadows;
  s.shading.shadowTechnique = technique;
  s.shading.shadowMapSize = mapSize;
  prism::Renderer r(ctx, scene, s);
  r.renderFrame(0.0, prism::TimingClock::Fenced);
  if (used) *used = r.settings().shading.shadowTechnique;
  return r.readHdr();
}

}  // namespace

TEST_F(GpuTest, ShadowMapsMatchShadowRaysAwayFromTheShadowsEdges) {
  const char* lights[] = {
      R"({"type": "directional", "direction": [1, -1.2, 0.4], "intensity": 3})",
      R"({"type": "point", "position": [-1.0, 2.8, -0.6], "intensity": 20})",
      R"({"type": "spot", "position": [-1.2, 3.0, 0.2], "direction": [0.4, -1, 0], "intensity": 20, "outerConeAngle": 45})",
      R"({"type": "spot", "position": [-1.2, 3.0, 0.2], "direction": [0.4, -1, 0], "intensity": 20, "outerConeAngle": 85})",
      // Two lights, the first (one view) lighting nothing on the floor (from below): the point
      // light's six views must follow it in the list.
      R"({"type": "directional", "direction": [0.3, 1, 0.2], "intensity": 3},
         {"type": "point", "position": [1.1, 2.6, 0.7], "intensity": 20})",
  };
  for (const char* light : lights) {
    SCOPED_TRACE(light);
    const prism::Scene scene = boxScene(light);
    const prism::ImageData off = render(*ctx, scene, false, Technique::Rays), rays = render(*ctx, scene, true, Technique::Rays),
                           map = render(*ctx, scene, true, Technique::Map);
    // What of the light reaches each floor pixel (-1 where the pixel is not lit floor: the
    // black box and sphere, or beyond the light's reach).
    auto fraction = [&](const prism::ImageData& on, int x, int y) {
      const float o = off.at(uint32_t(x), uint32_t(y), 1);
      return o > 1e-3f ? on.at(uint32_t(x), uint32_t(y), 1) / o : -1.0f;
    };
    int compared = 0, shadowed = 0, lit = 0;
    for (int y = 1; y + 1 < int(kSize); ++y)
      for (int x = 1; x + 1 < int(kSize); ++x) {
        const float r = fraction(rays, x, y);
        if (r < 0.0f) continue;
        // Away from the edge: the rays give this pixel and its 8 neighbours the same answer.
        bool interior = true;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx) {
            const float n = fraction(rays, x + dx, y + dy);
            interior = interior && n >= 0.0f && std::abs(n - r) < 0.01f && (r < 0.01f || r > 0.99f);
          }
        if (!interior) continue;
        ++compared;
        (r < 0.5f ? shadowed : lit) += 1;
        EXPECT_NEAR(fraction(map, x, y), r, 0.01f) << "pixel (" << x << ", " << y << ")";
      }
    EXPECT_GT(shadowed, 40);  // the box's and the sphere's shadows are in view
    EXPECT_GT(lit, 1000);
    EXPECT_GT(compared, 2000);
  }
}

TEST_F(GpuTest, AutoPicksShadowMapsOnlyWhereEveryObjectIsOpaque) {
  // All opaque: maps (and they shadow: the box's shadow at x in [1, 2] under a light along
  // (1, -1, 0) keeps under 1 % of the light). A glass box: rays, which let its light through.
  const char* light = R"({"type": "directional", "direction": [1, -1, 0], "intensity": 3})";
  const prism::Scene opaque = boxScene(light), glass = boxScene(light, "glass");
  EXPECT_TRUE(prism::shadowMapsSuffice(opaque));
  EXPECT_FALSE(prism::shadowMapsSuffice(glass));
  Technique used = Technique::Auto;
  const prism::ImageData on = render(*ctx, opaque, true, Technique::Auto, &used);
  EXPECT_EQ(used, Technique::Map);
  render(*ctx, glass, true, Technique::Auto, &used);
  EXPECT_EQ(used, Technique::Rays);
  render(*ctx, glass, true, Technique::Map, &used);
  EXPECT_EQ(used, Technique::Map);  // asked for: kept
  const prism::ImageData off = render(*ctx, opaque, false, Technique::Auto);
  // The floor point (1.5, 0, 0) is in the box's shadow; from above it is at pixel (32 + 1.5 p, 32).
  const float pixelsPerUnit = 32.0f / (6.0f * std::tan(glm::radians(20.0f)));
  const uint32_t px = uint32_t(32.0f + 1.5f * pixelsPerUnit);
  ASSERT_GT(off.at(px, 32, 1), 0.1f);
  EXPECT_LT(on.at(px, 32, 1), 0.01f * off.at(px, 32, 1));
}

TEST(ShadowViews, CoverTheCastersWithOneOrSixViewsPerLight) {
  // Every caster's bounds fall inside its light's view (x, y in [-1, 1], depth in [0, 1]); a
  // ground 100 times the others' size does not widen the directional footprint (its texels stay
  // under 1/200 of the ground's width), but is inside the depth range.
  const prism::Scene scene = prism::parseScene(R"({
    "camera": {"position": [0, 6, 0], "target": [0, 0, 0]},
    "environment": {"color": [0, 0, 0]},
    "materials": {"m": {"baseColor": [0.5, 0.5, 0.5]}},
    "objects": [{"type": "sphere", "center": [0, -101, 0], "radius": 100, "material": "m"},
                {"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"},
                {"type": "box", "center": [2, 0, 1], "halfExtents": [0.5, 0.5, 0.5], "material": "m"}],
    "lights": [{"type": "directional", "direction": [-0.4, -1, -0.3]},
               {"type": "point", "position": [0, 4, 0]},
               {"type": "spot", "position": [0, 4, 0], "direction": [0, -1, 0], "outerConeAngle": 50},
               {"type": "spot", "position": [0, 4, 0], "direction": [0, -1, 0], "outerConeAngle": 70}]
  })",
                                               "views.json", PRISM_TEST_DATA);
  const std::vector<prism::gpu::GpuShadowView> views = prism::shadowViews(scene, 0.0, 1024);
  ASSERT_EQ(views.size(), 1u + 6u + 1u + 6u);
  EXPECT_EQ(views[0].info.z, 1.0f);
  EXPECT_EQ(views[1].info.z, 6.0f);
  EXPECT_EQ(views[7].info.z, 1.0f);
  EXPECT_EQ(views[8].info.z, 6.0f);
  EXPECT_LT(views[0].info.x * 1024.0f, 10.0f);  // the footprint: the small objects' few units, not the ground's 200
  auto inside = [](const prism::gpu::GpuShadowView& v, glm::vec3 p) {
    glm::vec4 c = v.viewProj * glm::vec4(p, 1.0f);
    glm::vec3 n = glm::vec3(c) / c.w;
    return c.w > 0.0f && std::abs(n.x) <= 1.0f && std::abs(n.y) <= 1.0f && n.z >= 0.0f && n.z <= 1.0f;
  };
  for (size_t i = 1; i < scene.objects.size(); ++i) {
    const auto b = prism::objectBounds(scene, scene.objects[i], 0.0);
    for (int k = 0; k < 8; ++k) {
      const glm::vec3 corner(k & 1 ? b[1].x : b[0].x, k & 2 ? b[1].y : b[0].y, k & 4 ? b[1].z : b[0].z);
      EXPECT_TRUE(inside(views[0], corner)) << "object " << i << " corner " << k;
      // The point light's cube: the face of the corner's major axis from the light.
      const glm::vec3 d = corner - glm::vec3(0, 4, 0), a = glm::abs(d);
      const int axis = a.x >= a.y && a.x >= a.z ? 0 : a.y >= a.z ? 1 : 2;
      EXPECT_TRUE(inside(views[1 + 2 * axis + (d[axis] < 0.0f ? 1 : 0)], corner)) << "object " << i << " corner " << k;
    }
  }
  // The ground's depth range: its top below the objects, its far side inside the directional depth.
  EXPECT_TRUE(inside(views[0], glm::vec3(0.0f, -1.0f, 0.0f)));
  glm::vec4 far = views[0].viewProj * glm::vec4(0.0f, -201.0f, 0.0f, 1.0f);
  EXPECT_LE(far.z / far.w, 1.0f);
}
