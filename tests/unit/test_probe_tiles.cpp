// The probe's tiles (engine/passes/probe_tiles.h): every ray from the probe through a texel centre
// that meets an object's ball lies in the texels listed for it (conservative), and the listing is
// not much wider than what the rays meet (tight enough to be worth it).
#include <gtest/gtest.h>

#include <random>

#include "cube_map.h"
#include "passes/probe_tiles.h"
#include "passes/shadow_grids.h"
#include "scene/scene.h"
#include "shared.h"

namespace {
using prism::TexelRect;

// Whether the ray from the origin along d (unit) meets the ball (centre c, radius r) at t > 0.
bool meets(glm::dvec3 d, glm::dvec3 c, double r) {
  const double b = glm::dot(c, d), cc = glm::dot(c, c) - r * r;
  if (cc <= 0.0) return true;  // the origin inside
  return b > 0.0 && b * b - cc >= 0.0;
}

glm::dvec3 texelRay(uint32_t face, int x, int y, uint32_t n) {
  return glm::dvec3(glm::normalize(prism::gpu::cubeDirection(face, (glm::vec2(x, y) + 0.5f) / float(n))));
}

void expectConservative(glm::vec4 ball, glm::vec3 probe, uint32_t n, int& met) {
  const glm::dvec3 c = glm::dvec3(glm::vec3(ball)) - glm::dvec3(probe);
  for (uint32_t face = 0; face < 6; ++face) {
    const TexelRect rect = prism::ballTexels(ball, probe, face, n);
    for (int y = 0; y < int(n); ++y)
      for (int x = 0; x < int(n); ++x) {
        if (!meets(texelRay(face, x, y, n), c, ball.w)) continue;
        ++met;
        const bool inside = !rect.empty() && x >= rect.x0 && x <= rect.x1 && y >= rect.y0 && y <= rect.y1;
        ASSERT_TRUE(inside) << "ball (" << ball.x << ", " << ball.y << ", " << ball.z << ") r " << ball.w << " face " << face
                            << " texel " << x << ", " << y << " of " << n << " is met but not listed";
      }
  }
}
}  // namespace

TEST(ProbeTiles, EveryTexelWhoseRayMeetsABallIsListed) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), unit(0.0f, 1.0f);
  int met = 0;
  for (uint32_t n : {5u, 16u, 37u}) {
    for (int k = 0; k < 300; ++k) {
      // Near and far, small and large, some around the probe, some across faces' edges.
      const glm::vec3 probe(u(rng), u(rng), u(rng));
      const float distance = k % 5 == 0 ? 0.5f * unit(rng) : 0.5f + 20.0f * unit(rng) * unit(rng);
      glm::vec3 dir(u(rng), u(rng), u(rng));
      if (k % 7 == 0) dir = glm::vec3(1.0f, 1.0f, u(rng) * 0.05f);  // near an edge of two faces
      if (k % 11 == 0) dir = glm::vec3(1.0f, 1.0f, 1.0f);           // at a corner of three
      const glm::vec3 c = probe + distance * glm::normalize(dir);
      const float r = (k % 3 == 0 ? 0.02f : 0.3f) * (0.1f + 2.0f * unit(rng)) * std::max(distance, 0.1f);
      expectConservative(glm::vec4(c, r), probe, n, met);
      if (HasFatalFailure()) return;
    }
  }
  EXPECT_GT(met, 100000);  // (the rays that meet a ball: the test tests something)
}

TEST(ProbeTiles, ABallFarInsideAFaceIsListedForLittleMoreThanTheTexelsItCovers) {
  // A ball of angular radius 0.1 straight ahead on +Z, 2 units away: it covers a disk of about
  // 0.2 n face units across; the listing is its bounding square and a texel each side.
  const uint32_t n = 128;
  const glm::vec4 ball(0.0f, 0.0f, 2.0f, 2.0f * std::sin(0.1f));
  const TexelRect rect = prism::ballTexels(ball, glm::vec3(0.0f), 4, n);
  const double half = std::tan(0.1) * 0.5 * n;  // texels from the centre to the cone's edge
  EXPECT_NEAR(rect.x1 - rect.x0 + 1, 2.0 * half + 2.0, 2.5);
  EXPECT_NEAR(rect.y1 - rect.y0 + 1, 2.0 * half + 2.0, 2.5);
  for (uint32_t face : {0u, 1u, 2u, 3u, 5u}) EXPECT_TRUE(prism::ballTexels(ball, glm::vec3(0.0f), face, n).empty()) << face;
}

TEST(ProbeTiles, TheBufferListsTheObjectsByShapeWithoutTheHeroAndSetsTheirTiles) {
  const prism::Scene scene = prism::parseScene(R"({
    "environment": {"color": [1, 1, 1]},
    "materials": {"m": {"baseColor": [0.5, 0.5, 0.5]}},
    "objects": [
      {"type": "box", "center": [0, 0, 5], "halfExtents": [0.2, 0.2, 0.2], "material": "m"},
      {"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m", "hero": true},
      {"type": "sphere", "center": [5, 0, 0], "radius": 0.3, "material": "m"}
    ],
    "probe": {"size": 32, "position": [0, 0, 0]}})", "tiles", std::filesystem::path("/"));
  ASSERT_TRUE(prism::probeUsesTiles(scene));
  const prism::ProbeTiles tiles(scene, 32);
  const prism::ProbeTileLayout l = tiles.layout();
  EXPECT_EQ(l.tileSide, uint32_t(PRISM_PROBE_TILE_SIDE(32u)));
  EXPECT_EQ(l.tilesPerSide, 4u);
  EXPECT_EQ(l.entries, 2u);
  EXPECT_EQ(l.wordsPerTile, 1u);
  std::vector<uint32_t> words(l.words(), 0xdeadbeefu);
  tiles.write(scene, 0.0, glm::vec3(0.0f), words);
  // Ends: spheres, boxes, planes, meshes; the list: the sphere (object 2), then the box (object 0).
  EXPECT_EQ(words[PRISM_OBJECT_SPHERE], 1u);
  EXPECT_EQ(words[PRISM_OBJECT_BOX], 2u);
  EXPECT_EQ(words[PRISM_OBJECT_PLANE], 2u);
  EXPECT_EQ(words[PRISM_OBJECT_MESH], 2u);
  EXPECT_EQ(words[4], 2u);
  EXPECT_EQ(words[5], 0u);
  // The sphere straight along +X lies in the centre tiles of face 0 only; the box along +Z in face 4's.
  auto bits = [&](uint32_t face, uint32_t tx, uint32_t ty) { return words[4 + 2 + (face * 4 + ty) * 4 + tx]; };
  for (uint32_t face = 0; face < 6; ++face)
    for (uint32_t ty = 0; ty < 4; ++ty)
      for (uint32_t tx = 0; tx < 4; ++tx) {
        const bool centre = (tx == 1 || tx == 2) && (ty == 1 || ty == 2);
        const uint32_t expected = centre && face == 0 ? 1u : centre && face == 4 ? 2u : 0u;
        EXPECT_EQ(bits(face, tx, ty), expected) << "face " << face << " tile " << tx << ", " << ty;
      }
}

// A directional light's shadow grid (engine/passes/shadow_grids.h): every shadow ray (from p towards
// the light) that meets an object's ball finds that object in its cell's bits, or p is off the
// grid only where no ball lies along its ray.
TEST(ShadowGrids, EveryShadowRayThatMeetsABallFindsItInItsCell) {
  std::mt19937 rng(9);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f), unit(0.0f, 1.0f);
  std::string objects;
  for (int k = 0; k < 40; ++k) {
    char buf[200];
    std::snprintf(buf, sizeof buf, R"(%s{"type": "%s", "center": [%.3f, %.3f, %.3f], %s, "material": "m"})", k ? ", " : "",
                  k % 2 ? "sphere" : "box", 5 * u(rng), 2 * u(rng), 5 * u(rng),
                  k % 2 ? "\"radius\": 0.4" : "\"halfExtents\": [0.3, 0.5, 0.2]");
    objects += buf;
  }
  const prism::Scene scene = prism::parseScene(R"({"environment": {"color": [1, 1, 1]}, "materials": {"m": {}},
    "objects": [)" + objects + R"(],
    "lights": [{"type": "point", "position": [0, 5, 0]}, {"type": "directional", "direction": [-0.3, -1, -0.4]},
               {"type": "directional", "direction": [0, 0, 1]}]})", "grids", std::filesystem::path("/"));
  ASSERT_TRUE(prism::sceneUsesShadowGrids(scene));
  prism::ShadowGrids grids(scene);
  const prism::ShadowGridLayout l = grids.layout();
  EXPECT_EQ(l.gridded, 2u);
  std::vector<uint32_t> words(l.words(), 0xdeadbeefu);
  grids.write(scene, 0.0, words);
  EXPECT_EQ(prism::shadowGridCell(words, 0, glm::vec3(0.0f)), glm::ivec2(-1, -1));  // (the point light has none)
  int met = 0;
  for (uint32_t light : {1u, 2u}) {
    const glm::vec3 L = -glm::normalize(scene.lights[light].direction);
    const uint32_t* head = words.data() + 4 + l.entries + light * PRISM_SHADOW_GRID_HEAD;
    for (int k = 0; k < 20000; ++k) {
      const glm::vec3 p(6 * u(rng), 3 * u(rng), 6 * u(rng));
      const glm::ivec2 cell = prism::shadowGridCell(words, light, p);
      for (uint32_t e = 0; e < l.entries; ++e) {
        const glm::vec4 ball = prism::objectBall(scene, scene.objects[words[4 + e]], 0.0);
        const glm::dvec3 oc = glm::dvec3(glm::vec3(ball)) - glm::dvec3(p);
        const double b = glm::dot(oc, glm::dvec3(L)), d2 = glm::dot(oc, oc) - b * b;
        if (!(d2 <= double(ball.w) * ball.w && (b > 0.0 || glm::dot(oc, oc) <= double(ball.w) * ball.w))) continue;
        ++met;
        ASSERT_NE(cell.x, -1) << "light " << light << ": p off the grid, but its ray meets entry " << e;
        const uint32_t bits = words[4 + head[10] + (cell.y * PRISM_SHADOW_GRID + cell.x) * l.wordsPerCell + e / 32];
        ASSERT_TRUE(bits & (1u << (e % 32))) << "light " << light << ": entry " << e << " not in its ray's cell";
      }
    }
  }
  EXPECT_GT(met, 1000);
}
