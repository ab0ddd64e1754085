// The sphere's tessellations (SceneGeometry::sphereLods) and the one the shading pass draws
// (sphereLodFor): the coarsest whose circumscribed polygon lies at most PRISM_SPHERE_LOD_PIXELS in
// front of the analytic sphere on the screen, its offset measured on the generated mesh itself.
// And which objects trace shadow rays at all (shadowReceivers).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "passes/shade_pass.h"
#include "scene/scene.h"
#include "shared.h"

namespace {

prism::Scene sphereAt(float distance, float radius) {
  return prism::parseScene(R"({"camera": {"position": [0, 0, )" + std::to_string(distance) + R"(], "target": [0, 0, 0], "fovY": 40},
      "environment": {"color": [0.2, 0.3, 0.5]},
      "materials": {"red": {"baseColor": [0.9, 0.1, 0.1]}},
      "objects": [{"type": "sphere", "radius": )" + std::to_string(radius) + R"(, "material": "red"},
                  {"type": "box", "center": [3, 0, 0], "material": "red"}]})",
                           "test", ".");
}

// How far in front of the sphere (radius r) the polygon of `lod` lies, in pixels at the sphere's
// point nearest the camera (distance d from its centre; fovY 40, h pixels high): the farthest of
// its vertices, pushed out as shade.vert circumscribes (1 / cos a, a a face's angular radius).
double offsetPixels(const prism::Scene& s, const prism::SphereLod& lod, double r, double d, uint32_t h) {
  const double a = std::sqrt(2.0) * M_PI / lod.segments;
  double farthest = 0.0;
  const uint32_t vertices = (lod.segments / 2 + 1) * (lod.segments + 1);  // a UV sphere's
  for (uint32_t v = 0; v < vertices; ++v) {
    const glm::vec3 p = s.geometry.vertices.at(lod.range.firstVertex + v).position;
    farthest = std::max(farthest, double(glm::length(p)) / std::cos(a));
  }
  return r * (farthest - 1.0) * 0.5 * h / ((d - r) * std::tan(20.0 * M_PI / 180.0));
}

}  // namespace

TEST(SphereLod, TheLoaderMakesEachTessellationOnceFinestFirst) {
  const prism::Scene s = sphereAt(6.0f, 1.0f);
  const auto& lods = s.geometry.sphereLods;
  ASSERT_EQ(lods.size(), size_t(PRISM_SPHERE_LODS));
  EXPECT_EQ(lods[0].segments, uint32_t(PRISM_SPHERE_SEGMENTS));
  EXPECT_EQ(lods[0].range.firstTriangle, s.objects[0].geometry.firstTriangle);  // the object's own range: the finest
  EXPECT_EQ(lods[0].range.triangleCount, s.objects[0].geometry.triangleCount);
  for (size_t k = 0; k < lods.size(); ++k) {
    const uint32_t n = lods[k].segments;
    if (k > 0) {
      EXPECT_EQ(n, lods[k - 1].segments / 2);
    }
    EXPECT_EQ(lods[k].range.triangleCount, 2 * n * (n / 2 - 1));  // a UV sphere of n segments, n / 2 rings
  }
}

TEST(SphereLod, TheCoarsestWithinAPixelIsDrawn) {
  const uint32_t h = 720;
  std::vector<uint32_t> chosen;
  for (float d : {1.5f, 3.0f, 6.0f, 12.0f, 25.0f, 50.0f, 100.0f}) {
    const prism::Scene s = sphereAt(d, 1.0f);
    const prism::SphereLod lod = prism::sphereLodFor(s, s.objects[0], 0.0, h);
    chosen.push_back(lod.segments);
    const auto& lods = s.geometry.sphereLods;
    const size_t k = size_t(std::find_if(lods.begin(), lods.end(), [&](const auto& l) { return l.segments == lod.segments; }) - lods.begin());
    ASSERT_LT(k, lods.size());
    EXPECT_EQ(lod.range.firstTriangle, lods[k].range.firstTriangle);
    // Within the bound (or the finest, which may exceed it close up), and the next coarser is not.
    if (k > 0) {
      EXPECT_LE(offsetPixels(s, lod, 1.0, d, h), PRISM_SPHERE_LOD_PIXELS) << "at distance " << d;
    }
    if (k + 1 < lods.size()) {
      EXPECT_GT(offsetPixels(s, lods[k + 1], 1.0, d, h), PRISM_SPHERE_LOD_PIXELS) << "at distance " << d;
    }
  }
  EXPECT_EQ(chosen.front(), uint32_t(PRISM_SPHERE_SEGMENTS));  // close: the finest
  EXPECT_EQ(chosen.back(), uint32_t(PRISM_SPHERE_SEGMENTS >> (PRISM_SPHERE_LODS - 1)));  // far: the coarsest
  EXPECT_TRUE(std::is_sorted(chosen.rbegin(), chosen.rend()));  // never finer farther away
}

TEST(SphereLod, InsideOrTexturedOrWithoutLodsTheFinest) {
  const prism::Scene inside = sphereAt(0.5f, 1.0f);  // the camera inside the sphere
  EXPECT_EQ(prism::sphereLodFor(inside, inside.objects[0], 0.0, 720).segments, uint32_t(PRISM_SPHERE_SEGMENTS));
  const prism::Scene far = sphereAt(100.0f, 1.0f);
  EXPECT_EQ(prism::sphereLodFor(far, far.objects[0], 0.0, 720, true).segments, uint32_t(PRISM_SPHERE_SEGMENTS));
  prism::Scene bare = far;
  bare.geometry.sphereLods.clear();  // a scene not made by the loader
  const prism::SphereLod lod = prism::sphereLodFor(bare, bare.objects[0], 0.0, 720);
  EXPECT_EQ(lod.segments, uint32_t(PRISM_SPHERE_SEGMENTS));
  EXPECT_EQ(lod.range.firstTriangle, bare.objects[0].geometry.firstTriangle);
  // A smaller image needs a coarser polygon no sooner than a larger one.
  const prism::Scene mid = sphereAt(12.0f, 1.0f);
  EXPECT_LE(prism::sphereLodFor(mid, mid.objects[0], 0.0, 180).segments, prism::sphereLodFor(mid, mid.objects[0], 0.0, 1440).segments);
}

// Which spheres may be drawn as the octagon around their outline (drawsSilhouette): only one whose
// ball of PRISM_SILHOUETTE_SCALE r meets no other object's bounds, with a uniform scale, wholly
// between the near and far planes.
TEST(SphereSilhouette, OnlyASphereNothingElseComesNear) {
  auto bounds = [](const prism::Scene& s) {
    std::vector<std::array<glm::vec3, 2>> b;
    for (const prism::Object& o : s.objects) b.push_back(prism::objectBounds(s, o, 0.0));
    return b;
  };
  prism::Scene s = sphereAt(10.0f, 1.0f);  // the box's bounds [2.5, 3.5] x [-0.5, 0.5]^2: 1.5 from the centre
  EXPECT_TRUE(prism::drawsSilhouette(s, 0, 0.0, bounds(s)));
  EXPECT_FALSE(prism::drawsSilhouette(s, 1, 0.0, bounds(s)));  // (a box)
  const float ball = float(PRISM_SILHOUETTE_SCALE);
  s.objects[1].center.x = 0.5f + ball - 0.01f;  // the box's near face 0.01 inside the ball
  EXPECT_FALSE(prism::drawsSilhouette(s, 0, 0.0, bounds(s)));
  s.objects[1].center.x = 0.5f + ball * 1.002f;  // just beyond it (and the margin for rounding)
  EXPECT_TRUE(prism::drawsSilhouette(s, 0, 0.0, bounds(s)));
  EXPECT_FALSE(prism::drawsSilhouette(s, 0, 0.0, {}));  // no bounds given
  prism::Scene squashed = s;
  squashed.objects[0].scale = glm::vec3(1.0f, 0.5f, 1.0f);
  EXPECT_FALSE(prism::drawsSilhouette(squashed, 0, 0.0, bounds(squashed)));
  prism::Scene scaled = s;
  scaled.objects[0].scale = glm::vec3(0.5f);  // uniform: still a sphere
  EXPECT_TRUE(prism::drawsSilhouette(scaled, 0, 0.0, bounds(scaled)));
  // The camera within the ball, or the ball across the near plane or behind the camera.
  for (float z : {1.05f, 0.05f + 0.99f * ball, -5.0f}) {
    prism::Scene near = s;
    near.camera.position.z = z;
    near.camera.target = glm::vec3(0.0f, 0.0f, z < 0.0f ? -10.0f : 0.0f);  // (behind: looking away)
    EXPECT_FALSE(prism::drawsSilhouette(near, 0, 0.0, bounds(near))) << z;
  }
  prism::Scene ahead = s;
  ahead.camera.position.z = 0.06f + ball * 1.01f;  // the ball just beyond the near plane (0.05)
  EXPECT_TRUE(prism::drawsSilhouette(ahead, 0, 0.0, bounds(ahead)));
  // Beyond the far plane of an orthographic camera.
  prism::Scene ortho = s;
  ortho.camera.orthographic = true;
  ortho.camera.zfar = 10.5f;
  EXPECT_FALSE(prism::drawsSilhouette(ortho, 0, 0.0, bounds(ortho)));
  ortho.camera.zfar = 12.0f;
  EXPECT_TRUE(prism::drawsSilhouette(ortho, 0, 0.0, bounds(ortho)));
  // Bounds that are not finite are near.
  std::vector<std::array<glm::vec3, 2>> b = bounds(s);
  b[1][0].x = std::numeric_limits<float>::quiet_NaN();
  EXPECT_FALSE(prism::drawsSilhouette(s, 0, 0.0, b));
}

// Which objects can receive a shadow (shadowReceivers): conservative, checked by brute force on
// random spheres under random suns, and on the cases it must tell apart.
TEST(ShadowReceivers, NoSkippedSphereHasAShadowRayThatHitsAnything) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  size_t skipped = 0, receiving = 0;
  for (int scene = 0; scene < 40; ++scene) {
    std::string objects;
    for (int k = 0; k < 12; ++k)
      objects += std::string(k ? ", " : "") + R"({"type": "sphere", "center": [)" + std::to_string(4 * u(rng)) + ", " +
                 std::to_string(4 * u(rng)) + ", " + std::to_string(4 * u(rng)) + R"(], "radius": )" +
                 std::to_string(0.2f + 0.6f * (u(rng) + 1.0f)) + R"(, "material": "m"})";
    const glm::vec3 dir = glm::normalize(glm::vec3(u(rng), -1.0f - u(rng), u(rng)));
    const prism::Scene s = prism::parseScene(R"({"environment": {"color": [1, 1, 1]}, "materials": {"m": {}},
        "objects": [)" + objects + R"(], "lights": [{"type": "directional", "direction": [)" + std::to_string(dir.x) + ", " +
                                                 std::to_string(dir.y) + ", " + std::to_string(dir.z) + "]}]}",
                                             "test", ".");
    std::vector<uint8_t> receives;
    std::vector<glm::vec4> balls;
    prism::shadowReceivers(s, 0.0, receives, balls);
    const glm::vec3 L = -glm::normalize(s.lights[0].direction);
    for (size_t i = 0; i < s.objects.size(); ++i) {
      (receives[i] ? receiving : skipped) += 1;
      if (receives[i]) continue;
      // Shadow rays from the lit half of sphere i towards the light: none meets another sphere.
      const glm::vec3 c = s.objects[i].center;
      const float r = s.objects[i].radius;
      for (int k = 0; k < 400; ++k) {
        glm::vec3 n = glm::normalize(glm::vec3(u(rng), u(rng), u(rng)));
        if (glm::dot(n, L) < 0.0f) n = -n;
        const glm::vec3 p = c + r * n;
        for (size_t j = 0; j < s.objects.size(); ++j) {
          if (j == i) continue;
          const glm::vec3 oc = p - s.objects[j].center;
          const float b = glm::dot(oc, L), q = glm::dot(oc, oc) - s.objects[j].radius * s.objects[j].radius;
          const bool hit = b * b - q >= 0.0f && (-b + std::sqrt(std::max(b * b - q, 0.0f))) > 0.0f;
          ASSERT_FALSE(hit) << "scene " << scene << ": sphere " << i << " skipped, but its shadow ray meets sphere " << j;
        }
      }
    }
  }
  EXPECT_GT(skipped, 40u);   // (both kinds occur: the test tests something)
  EXPECT_GT(receiving, 40u);
}

TEST(ShadowReceivers, TellsTheGroundFromWhatRestsOnIt) {
  const prism::Scene s = prism::parseScene(R"({"environment": {"color": [1, 1, 1]}, "materials": {"m": {}},
      "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m"},
                  {"type": "sphere", "center": [0, -101, 0], "radius": 100, "material": "m"},
                  {"type": "box", "center": [3, 0, 0], "halfExtents": [0.5, 0.5, 0.5], "material": "m"},
                  {"type": "sphere", "center": [3, 3, 0], "radius": 0.5, "material": "m"},
                  {"type": "torus", "center": [-4, 0, 0], "majorRadius": 0.5, "minorRadius": 0.2, "material": "m"}],
      "lights": [{"type": "directional", "direction": [-0.4, -1, -0.3]}]})",
                                           "test", ".");
  std::vector<uint8_t> receives;
  std::vector<glm::vec4> balls;
  std::vector<uint32_t> casters;
  prism::shadowReceivers(s, 0.0, receives, balls, &casters);
  // Each object's casters: what its shadow rays can meet by the bounding spheres' test (a torus
  // itself too, and the ground, whose ball reaches past its own).
  EXPECT_EQ(casters, (std::vector<uint32_t>{0u, 0b11101u, 0b01000u, 0u, 0b10010u}));
  EXPECT_FALSE(receives[0]) << "a sphere resting on the ground, nothing above it";
  EXPECT_TRUE(receives[1]) << "the ground, under everything";
  EXPECT_TRUE(receives[2]) << "the box, under the small sphere";
  EXPECT_FALSE(receives[3]) << "the small sphere, above the box";
  EXPECT_TRUE(receives[4]) << "a torus can shadow itself";
  prism::Scene lit = s;
  lit.lights = {prism::Light{prism::Light::Type::Point, {}, glm::vec3(0, 5, 0)}};  // a point light above the first sphere
  lit.objects.push_back(lit.objects[3]);
  lit.objects.back().center = glm::vec3(0, 3, 0);  // between it and the light
  prism::shadowReceivers(lit, 0.0, receives, balls);
  EXPECT_TRUE(receives[0]) << "a sphere under another, towards a point light";
}

TEST(ShadowReceivers, TellsWhoseShadowRaysCanMeetASurfaceThatLetsLightThrough) {
  // Light from straight above, a box under each of: glass, an opaque sphere, a metal that
  // "transmits" (metallic 1 lets nothing through), a MASK sphere, a BLEND box; a box under
  // nothing; a torus of glass (it can shadow itself, through itself); a glass box under an opaque
  // sphere (a ray that rounds to just inside it meets it).
  prism::Scene s = prism::parseScene(R"({"environment": {"color": [1, 1, 1]},
      "materials": {"m": {}, "glass": {"transmission": 1, "ior": 1.5}, "metal": {"metallic": 1, "transmission": 1},
                    "cutout": {}, "veil": {}},
      "objects": [{"type": "box", "center": [0, 0, 0], "halfExtents": [0.5, 0.5, 0.5], "material": "m"},
                  {"type": "sphere", "center": [0, 3, 0], "radius": 0.5, "material": "glass"},
                  {"type": "box", "center": [4, 0, 0], "halfExtents": [0.5, 0.5, 0.5], "material": "m"},
                  {"type": "sphere", "center": [4, 3, 0], "radius": 0.5, "material": "m"},
                  {"type": "box", "center": [8, 0, 0], "halfExtents": [0.5, 0.5, 0.5], "material": "m"},
                  {"type": "sphere", "center": [8, 3, 0], "radius": 0.5, "material": "metal"},
                  {"type": "box", "center": [12, 0, 0], "halfExtents": [0.5, 0.5, 0.5], "material": "m"},
                  {"type": "sphere", "center": [12, 3, 0], "radius": 0.5, "material": "cutout"},
                  {"type": "box", "center": [16, 0, 0], "halfExtents": [0.5, 0.5, 0.5], "material": "m"},
                  {"type": "box", "center": [16, 3, 0], "halfExtents": [0.5, 0.2, 0.5], "material": "veil"},
                  {"type": "box", "center": [20, 0, 0], "halfExtents": [0.5, 0.5, 0.5], "material": "m"},
                  {"type": "torus", "center": [24, 0, 0], "majorRadius": 0.5, "minorRadius": 0.2, "material": "glass"},
                  {"type": "box", "center": [28, 0, 0], "halfExtents": [0.5, 0.5, 0.5], "material": "glass"},
                  {"type": "sphere", "center": [28, 3, 0], "radius": 0.5, "material": "m"}],
      "lights": [{"type": "directional", "direction": [0, -1, 0]}]})",
                                     "test", ".");
  for (prism::Material& m : s.materials) {
    if (m.name == "cutout") m.alphaMode = prism::Material::AlphaMode::Mask;
    if (m.name == "veil") m.alphaMode = prism::Material::AlphaMode::Blend;
  }
  std::vector<uint8_t> receives, seeThrough;
  std::vector<glm::vec4> balls;
  prism::shadowReceivers(s, 0.0, receives, balls, nullptr, &seeThrough);
  const std::vector<uint8_t> expected{1, 0, 0, 0, 0, 0, 1, 0, 1, 0, 0, 1, 1, 0};
  EXPECT_EQ(seeThrough, expected) << "under glass, under an opaque sphere, under metal, under MASK, under BLEND, the torus, the glass box";
  for (size_t i : {0u, 2u, 4u, 6u, 8u, 11u, 12u}) EXPECT_TRUE(receives[i]) << i;
  EXPECT_FALSE(receives[10]) << "a box under nothing";
  prism::Material metal = s.materials.at(s.objects[5].material);
  EXPECT_FALSE(prism::seesThrough(metal)) << "metal";
  metal.metallicRoughnessTexture.image = 0;  // (its texture's blue channel can make it less than metal)
  EXPECT_TRUE(prism::seesThrough(metal)) << "metal by its factor, with a metallic texture";
  EXPECT_TRUE(prism::seesThrough(s.materials.at(s.objects[1].material))) << "glass";
}


// A draw's casters as the shader reads them (DrawPush.casterList, casterEnds): the spheres, boxes
// and planes of the mask, by shape and by index within a shape, 4 bits an index; each shape's end,
// 8 bits a shape (meshes not listed: the rays test all of them). A scene over PRISM_FLAT_OBJECTS
// objects walks the top level: nothing listed.
TEST(DrawCasters, ListTheMasksShapesInTheScenesOrder) {
  const prism::Scene s = prism::parseScene(R"({"environment": {"color": [1, 1, 1]}, "materials": {"m": {}},
      "objects": [{"type": "box", "material": "m"}, {"type": "sphere", "material": "m"}, {"type": "plane", "material": "m"},
                  {"type": "torus", "material": "m"}, {"type": "sphere", "material": "m"}, {"type": "box", "material": "m"}]})",
                                           "test", ".");
  const prism::DrawCasters c = prism::drawCasters(s, 0b110111u);  // all but the torus
  EXPECT_EQ(c.list, 1u | 4u << 4 | 0u << 8 | 5u << 12 | 2u << 16);
  EXPECT_EQ(c.ends, 2u | 4u << 8 | 5u << 16);
  const prism::DrawCasters some = prism::drawCasters(s, 0b010010u);  // the spheres alone
  EXPECT_EQ(some.list, 1u | 4u << 4);
  EXPECT_EQ(some.ends, 2u | 2u << 8 | 2u << 16);
  prism::Scene crowd = s;
  while (crowd.objects.size() <= PRISM_FLAT_OBJECTS) crowd.objects.push_back(s.objects[1]);
  EXPECT_EQ(prism::drawCasters(crowd, ~0u).list, 0u);
  EXPECT_EQ(prism::drawCasters(crowd, ~0u).ends, 0u);
}

namespace {
// Where sphere `receiver` is split by its shadow rects: every pixel of it (every one its ray meets,
// hidden or not), seen through the pixel's centre as the shading pass sees it, lit by light 0 (a
// sun), whose ray to the light passes through another object's bounding sphere, lies in one of
// them. Returns how many such pixels there were (0 where it is not split), the rects' area in `area`.
size_t expectRectsHold(const prism::Scene& scene, uint32_t receiver, uint32_t w, uint32_t h, double& area) {
  std::vector<uint8_t> receives;
  std::vector<glm::vec4> balls;
  prism::shadowReceivers(scene, 0.0, receives, balls);
  if (!receives[receiver]) return 0;
  const glm::mat4 viewProj = prism::viewProjection(scene.camera, float(w) / float(h));
  std::vector<VkRect2D> rects;
  if (!prism::shadowRects(scene, receiver, viewProj, w, h, balls, rects)) return 0;  // (drawn with rays everywhere)
  EXPECT_LE(rects.size(), prism::kMaxShadowRects);
  area = 0.0;
  for (const VkRect2D& r : rects) area += double(r.extent.width) * r.extent.height;
  const glm::dmat4 inv = glm::inverse(glm::dmat4(viewProj));
  const glm::dvec3 eye(scene.camera.position), C(balls[receiver]), L = -glm::normalize(glm::dvec3(scene.lights[0].direction));
  const double R = balls[receiver].w;
  size_t needed = 0;
  for (uint32_t y = 0; y < h; ++y)
    for (uint32_t x = 0; x < w; ++x) {
      const glm::dvec4 q = inv * glm::dvec4((x + 0.5) / w * 2.0 - 1.0, (y + 0.5) / h * 2.0 - 1.0, 0.5, 1.0);
      const glm::dvec3 dir = glm::normalize(glm::dvec3(q) / q.w - eye), oc = eye - C;
      const double b = glm::dot(oc, dir), disc = b * b - (glm::dot(oc, oc) - R * R);
      if (disc < 0.0) continue;
      const glm::dvec3 P = eye + (-b - std::sqrt(disc)) * dir;
      if (glm::dot(P - C, L) <= 0.0) continue;  // unlit: no shadow ray
      bool near = false;
      for (size_t j = 0; j < balls.size(); ++j) {
        if (j == receiver) continue;
        const glm::dvec3 c(balls[j]);
        const double t = std::max(glm::dot(c - P, L), 0.0);
        near = near || glm::length(c - (P + t * L)) <= balls[j].w;
      }
      if (!near) continue;
      ++needed;
      bool inside = false;
      for (const VkRect2D& r : rects)
        inside = inside || (int32_t(x) >= r.offset.x && x < r.offset.x + r.extent.width && int32_t(y) >= r.offset.y &&
                            y < r.offset.y + r.extent.height);
      EXPECT_TRUE(inside) << "object " << receiver << ": pixel " << x << ", " << y;
      if (!inside) return needed;
    }
  return needed;
}
}  // namespace

// The shading pass draws a shadowed sphere or box with shadow rays only inside its shadow rects
// (shadowRects): they hold every pixel of a ground sphere whose shadow ray can meet something,
// under several suns, with casters up in the air, resting on the ground and sunk into it, and they
// leave out most of the image (else they would split nothing).
TEST(ShadowRects, HoldEveryPixelOfAGroundWhoseShadowRayCanMeetSomething) {
  const uint32_t w = 320, h = 180;
  const char* lights[] = {"[-0.3, -1, -0.4]", "[0.8, -0.5, 0.1]", "[0, -1, 0]", "[-0.2, -0.25, -1]"};
  size_t tested = 0;
  for (const char* light : lights) {
    const prism::Scene scene = prism::parseScene(R"({"camera": {"position": [0, 2.5, 7], "target": [0, 0, 0], "fovY": 45},
        "environment": {"color": [0.2, 0.3, 0.5]},
        "materials": {"red": {"baseColor": [0.9, 0.1, 0.1]}},
        "objects": [{"type": "sphere", "center": [0, -50, 0], "radius": 50, "material": "red"},
                    {"type": "sphere", "center": [0, 0.6, 0], "radius": 0.6, "material": "red"},
                    {"type": "sphere", "center": [-2, 1.5, 1], "radius": 0.3, "material": "red"},
                    {"type": "sphere", "center": [2, 0, 2], "radius": 0.4, "material": "red"},
                    {"type": "box", "center": [1.5, 0.8, -1.5], "halfExtents": [0.6, 0.2, 0.3], "rotation": [20, 40, 0], "material": "red"}],
        "lights": [{"type": "directional", "direction": )" + std::string(light) + R"(, "intensity": 1}]})",
                                                 "test", ".");
    double area = 0.0;
    const size_t needed = expectRectsHold(scene, 0, w, h, area);
    EXPECT_GT(needed, 100u) << light;
    EXPECT_LT(area, 0.5 * w * h) << light;
    tested += needed;
  }
  EXPECT_GT(tested, 1000u);
}

// And of every sphere of random crowds of spheres and boxes, each sphere a receiver of the others.
TEST(ShadowRects, HoldEveryPixelOfEverySphereInARandomCrowd) {
  const uint32_t w = 240, h = 135;
  std::mt19937 rng(14);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  size_t tested = 0, split = 0;
  for (int trial = 0; trial < 6; ++trial) {
    std::string objects;
    for (int k = 0; k < 24; ++k) {
      const std::string at = "[" + std::to_string(4.0f * u(rng)) + ", " + std::to_string(1.0f + u(rng)) + ", " + std::to_string(3.0f * u(rng)) + "]";
      objects += (k % 4 == 3 ? R"({"type": "box", "halfExtents": [0.3, 0.2, 0.4], "rotation": [30, 20, 10], "center": )"
                             : R"({"type": "sphere", "radius": )" + std::to_string(0.45f + 0.35f * u(rng)) + R"(, "center": )") +
                 at + R"(, "material": "red"}, )";
    }
    const std::string light = "[" + std::to_string(u(rng)) + ", -1, " + std::to_string(u(rng)) + "]";
    const prism::Scene scene = prism::parseScene(R"({"camera": {"position": [0, 3, 11], "target": [0, 0, 0], "fovY": 45},
        "environment": {"color": [0.2, 0.3, 0.5]},
        "materials": {"red": {"baseColor": [0.9, 0.1, 0.1]}},
        "objects": [)" + objects + R"({"type": "sphere", "center": [0, -50, 0], "radius": 50, "material": "red"}],
        "lights": [{"type": "directional", "direction": )" + light + R"(, "intensity": 1}]})",
                                                 "test", ".");
    for (uint32_t i = 0; i < scene.objects.size(); ++i) {
      if (scene.objects[i].type != prism::Object::Type::Sphere) continue;
      double area = 0.0;
      const size_t needed = expectRectsHold(scene, i, w, h, area);
      tested += needed;
      split += needed > 0;
      if (HasFailure()) return;
    }
  }
  EXPECT_GT(tested, 2000u);
  EXPECT_GE(split, 6u);  // (the ground of each, at least: a crowd's spheres are mostly covered by their rects, drawn once)
  std::printf("%zu pixels of %zu split spheres checked\n", tested, split);
}

// Where a light is not directional, or a caster's capsule reaches behind the camera, there is no
// bound: shadowRects says so, and the object is drawn with shadow rays everywhere.
TEST(ShadowRects, NoBoundForAPointLightOrBehindTheCamera) {
  auto scene = [](const std::string& light, const std::string& camera) {
    return prism::parseScene(R"({"camera": )" + camera + R"(,
        "environment": {"color": [0.2, 0.3, 0.5]},
        "materials": {"red": {"baseColor": [0.9, 0.1, 0.1]}},
        "objects": [{"type": "sphere", "center": [0, -50, 0], "radius": 50, "material": "red"},
                    {"type": "sphere", "center": [0, 1, 0], "radius": 0.5, "material": "red"}],
        "lights": [)" + light + R"(]})",
                             "test", ".");
  };
  const std::string front = R"({"position": [0, 2, 6], "target": [0, 0, 0], "fovY": 45})";
  const std::string above = R"({"position": [0, 0.5, 0], "target": [0, 0.5, 5], "fovY": 45})";  // the caster behind it
  std::vector<VkRect2D> rects;
  for (const auto& [s, bounded] : {std::pair{scene(R"({"type": "directional", "direction": [0, -1, 0]})", front), true},
                                   std::pair{scene(R"({"type": "point", "position": [0, 4, 0]})", front), false},
                                   std::pair{scene(R"({"type": "directional", "direction": [0, -1, 0]})", above), false}}) {
    std::vector<uint8_t> receives;
    std::vector<glm::vec4> balls;
    prism::shadowReceivers(s, 0.0, receives, balls);
    EXPECT_EQ(prism::shadowRects(s, 0, prism::viewProjection(s.camera, 16.0f / 9.0f), 160, 90, balls, rects), bounded);
  }
}

// outsideView: a box is outside where all of its corners lie outside one plane of the view volume,
// in homogeneous clip space (so corners behind the camera count); across a plane, around the
// camera or unbounded, it is not.
TEST(OutsideView, BoxesWhollyBeyondOnePlaneOfTheViewVolume) {
  prism::Camera cam;
  cam.position = glm::vec3(0.0f, 0.0f, 0.0f);
  cam.target = glm::vec3(0.0f, 0.0f, -1.0f);
  cam.fovY = 60.0f;
  const glm::mat4 vp = prism::viewProjection(cam, 2.0f);
  auto box = [](glm::vec3 c, float h) { return std::array<glm::vec3, 2>{c - glm::vec3(h), c + glm::vec3(h)}; };
  EXPECT_FALSE(prism::outsideView(vp, box({0, 0, -5}, 1)));      // ahead
  EXPECT_TRUE(prism::outsideView(vp, box({0, 0, 5}, 1)));        // behind
  EXPECT_TRUE(prism::outsideView(vp, box({0, 0, 0.5f}, 0.2f)));  // just behind, nearer than the near plane's
  EXPECT_FALSE(prism::outsideView(vp, box({0, 0, 0}, 0.5f)));    // around the camera
  // The half-angles: 30 degrees up, atan(2 tan 30) = 49.1 degrees aside.
  const float up = std::tan(30.0f * float(M_PI) / 180.0f), side = 2.0f * up;
  EXPECT_TRUE(prism::outsideView(vp, box({0, 11 * up + 1.05f, -10}, 1)));  // (its nearest corner above the top at z = -11)
  EXPECT_FALSE(prism::outsideView(vp, box({0, 10 * up + 0.9f, -10}, 1)));  // across the top
  EXPECT_TRUE(prism::outsideView(vp, box({-(11 * side + 1.05f), 0, -10}, 1)));
  EXPECT_FALSE(prism::outsideView(vp, box({-(10 * side + 0.9f), 0, -10}, 1)));
  EXPECT_TRUE(prism::outsideView(vp, box({0, 0, -1010}, 5)));   // beyond the far plane (1000)
  EXPECT_FALSE(prism::outsideView(vp, box({0, 0, -1000}, 5)));  // across it
  // A box beyond two planes at once but across each (a corner of the view): outside one? No: drawn.
  EXPECT_FALSE(prism::outsideView(vp, box({10 * side, 10 * up, -10}, 0.5f)));
  const float inf = std::numeric_limits<float>::infinity();
  EXPECT_FALSE(prism::outsideView(vp, {glm::vec3(-inf), glm::vec3(inf)}));
  EXPECT_FALSE(prism::outsideView(vp, {glm::vec3(0, 0, 5), glm::vec3(NAN, 1, 6)}));
}
