// Boxes, planes and meshes on the device: the probe's ray tracing sees each at its analytic
// distance (or where a CPU traversal of the same BVH does), a mirror box rasterized in a constant
// environment vanishes, and an animated object changes only the probe texels that see it.
#include <unistd.h>

#include <array>
#include <cmath>
#include <fstream>
#include <functional>
#include <iostream>
#include <random>

#include <glm/gtc/matrix_transform.hpp>

#include "cube_map.h"
#include "frame/renderer.h"
#include "gpu/gpu_test.h"
#include "scene/bvh.h"
#include "scene/scene.h"
#include "vk/transfer.h"

using prism::test::GpuTest;

namespace {

const glm::vec3 kSky(0.25f, 0.5f, 1.0f);  // exactly representable in fp16
const glm::vec3 kEmission(3, 2, 1);
const std::filesystem::path kMeshes = std::filesystem::path(PRISM_TEST_DATA) / ".." / ".." / "assets" / "meshes";

prism::Scene sceneWith(const std::string& objects,
                       const std::string& extra = R"(, "probe": {"size": 16, "position": [0, 0, 0]})") {
  return prism::parseScene(R"({"camera": {"position": [0, 0, 4], "target": [0, 0, 0], "fovY": 40},
      "environment": {"color": [0.25, 0.5, 1.0]},
      "materials": {"mirror": {"baseColor": [1, 1, 1], "metallic": 1, "roughness": 0},
                    "plastic": {"baseColor": [0.5, 0.5, 0.5], "metallic": 0, "roughness": 0.5},
                    "lamp": {"baseColor": [0, 0, 0], "emissive": [3, 2, 1]}},
      "objects": [)" + objects +
                               "]" + extra + "}",
                           "test", std::filesystem::temp_directory_path());
}

using Faces = std::array<prism::ImageData, 6>;

// Level 0 of the probe: rgb radiance, alpha the hit distance.
Faces probeFaces(const prism::Context& ctx, prism::CommandRunner& runner, const prism::Renderer& renderer) {
  Faces f;
  for (uint32_t face = 0; face < 6; ++face)
    f[face] = prism::readbackImage(ctx, runner, renderer.probe().cube(), prism::ProbePass::kReadyState, 0, face);
  return f;
}

glm::vec3 texelDirection(uint32_t face, uint32_t i, uint32_t j, uint32_t n) {
  return glm::normalize(prism::gpu::cubeDirection(face, (glm::vec2(i, j) + 0.5f) / float(n)));
}

// Entry distance of the ray o + t d into the box [lo, hi] (t > 0), or -1.
float rayBox(glm::vec3 o, glm::vec3 d, glm::vec3 lo, glm::vec3 hi) {
  glm::vec3 t0 = (lo - o) / d, t1 = (hi - o) / d;
  glm::vec3 a = glm::min(t0, t1), b = glm::max(t0, t1);
  float tNear = std::max({a.x, a.y, a.z}), tFar = std::min({b.x, b.y, b.z});
  if (tNear > tFar || tFar <= 0.0f) return -1.0f;
  return tNear > 0.0f ? tNear : tFar;
}

// How a ray meets a shape, robust to rounding at its outline: `hit` is the distance if the ray
// hits the shape shrunk by `margin` (relative), `clear` if it misses it grown by `margin`.
struct Expected {
  bool hit = false, clear = false;
  float t = 0.0f;
};

using Shape = std::function<Expected(glm::vec3 d, float margin)>;

// Every texel of every face: where the shape is hit, the emitter at the expected distance; where
// it is clear, the sky and a miss. Returns how many texels hit (so that a test can insist on some).
int expectProbeSees(const Faces& faces, Shape shape) {
  int hits = 0;
  for (uint32_t f = 0; f < 6; ++f) {
    const uint32_t n = faces[f].width;
    for (uint32_t j = 0; j < n; ++j)
      for (uint32_t i = 0; i < n; ++i) {
        glm::vec3 d = texelDirection(f, i, j, n);
        Expected e = shape(d, 0.01f);
        const auto& img = faces[f];
        if (e.hit) {
          ++hits;
          EXPECT_NEAR(img.at(i, j, 3), e.t, 2e-3f * e.t) << "face " << f << " texel " << i << "," << j;
          // Emission plus a Fresnel-weighted reflection of the sky (F <= 0.2 here).
          for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(img.at(i, j, c), kEmission[c] + 0.1f * kSky[c], 0.1f * kSky[c] + 2e-3f)
                << "face " << f << " texel " << i << "," << j;
        } else if (e.clear) {
          EXPECT_EQ(img.at(i, j, 3), float(PRISM_MISS_DISTANCE)) << "face " << f << " texel " << i << "," << j;
          for (int c = 0; c < 3; ++c)
            EXPECT_NEAR(img.at(i, j, c), kSky[c], 1e-3f * kSky[c]) << "face " << f << " texel " << i << "," << j;
        }
      }
  }
  return hits;
}

// An axis-aligned world box [lo, hi] seen from the origin.
Shape worldBox(glm::vec3 lo, glm::vec3 hi) {
  return [=](glm::vec3 d, float margin) {
    glm::vec3 c = 0.5f * (lo + hi), h = 0.5f * (hi - lo);
    Expected e;
    e.hit = rayBox(glm::vec3(0), d, c - h * (1.0f - margin), c + h * (1.0f - margin)) > 0.0f;
    e.clear = rayBox(glm::vec3(0), d, c - h * (1.0f + margin), c + h * (1.0f + margin)) < 0.0f;
    e.t = rayBox(glm::vec3(0), d, lo, hi);
    return e;
  };
}

}  // namespace

TEST_F(GpuTest, ProbeSeesARotatedScaledBoxAtItsDistance) {
  // Half extents (0.5, 0.25, 0.5) scaled by 2 then turned 90 degrees about Z: the world box is
  // x in [2.5, 3.5], y in [-1, 1], z in [-1, 1], hit distances in world units.
  prism::Scene scene = sceneWith(R"({"type": "box", "center": [3, 0, 0], "halfExtents": [0.5, 0.25, 0.5],
                                     "rotation": [0, 0, 90], "scale": 2, "material": "lamp"})");
  prism::Renderer renderer(*ctx, scene, {16, 16});
  renderer.renderFrame(0.0, prism::TimingClock::Timestamps);
  EXPECT_GT(expectProbeSees(probeFaces(*ctx, *runner, renderer), worldBox(glm::vec3(2.5f, -1, -1), glm::vec3(3.5f, 1, 1))), 20);
}

TEST_F(GpuTest, ProbeSeesAPlaneFromEitherSideAtItsDistance) {
  // A 6 x 4 square 2 m below the probe; its normal faces away from the probe (planes are two-sided).
  for (const char* normal : {"[0, 1, 0]", "[0, -1, 0]"}) {
    SCOPED_TRACE(normal);
    prism::Scene scene =
        sceneWith(std::string(R"({"type": "plane", "center": [0, -2, 0], "size": [6, 4], "normal": )") + normal +
                  R"(, "material": "lamp"})");
    prism::Renderer renderer(*ctx, scene, {16, 16});
    renderer.renderFrame(0.0, prism::TimingClock::Timestamps);
    auto plane = [](glm::vec3 d, float margin) {
      Expected e;
      if (d.y >= 0.0f) return Expected{false, true, 0.0f};
      e.t = -2.0f / d.y;
      glm::vec3 p = e.t * d;
      float x = std::abs(p.x) / 3.0f, z = std::abs(p.z) / 2.0f;
      e.hit = x < 1.0f - margin && z < 1.0f - margin;
      e.clear = x > 1.0f + margin || z > 1.0f + margin;
      return e;
    };
    EXPECT_GT(expectProbeSees(probeFaces(*ctx, *runner, renderer), plane), 100);
  }
}

TEST_F(GpuTest, ProbeSeesAScaledObjMeshAtItsDistance) {
  // A cube written as an OBJ (with face normals), scaled to x in [-0.5, 0.5], y in [-1, 1],
  // z in [2.5, 3.5]: traced through its BVH, distances in world units despite the scale.
  std::filesystem::path obj = std::filesystem::temp_directory_path() / ("prism_cube_" + std::to_string(::getpid()) + ".obj");
  std::ofstream(obj) << "v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1\n"
                        "vn 0 0 -1\nvn 0 0 1\nvn -1 0 0\nvn 1 0 0\nvn 0 -1 0\nvn 0 1 0\n"
                        "f 1//1 4//1 3//1 2//1\nf 5//2 6//2 7//2 8//2\nf 1//3 5//3 8//3 4//3\n"
                        "f 2//4 3//4 7//4 6//4\nf 1//5 2//5 6//5 5//5\nf 4//6 8//6 7//6 3//6\n";
  prism::Scene scene = sceneWith(R"({"type": "mesh", "file": ")" + obj.string() +
                                 R"(", "position": [0, 0, 3], "scale": [0.5, 1, 0.5], "material": "lamp"})");
  std::filesystem::remove(obj);
  prism::Renderer renderer(*ctx, scene, {16, 16});
  renderer.renderFrame(0.0, prism::TimingClock::Timestamps);
  EXPECT_GT(expectProbeSees(probeFaces(*ctx, *runner, renderer), worldBox(glm::vec3(-0.5f, -1, 2.5f), glm::vec3(0.5f, 1, 3.5f))), 20);
}

TEST_F(GpuTest, ProbeOfSpotMatchesTheCpuTraversalOfItsBvh) {
  // Spot turned, scaled and moved in front of the probe: every texel's hit distance is the CPU
  // traversal's of the same BVH (the ray taken into object space by the same transform), but for
  // a few grazing rays at the outline.
  prism::Scene scene =
      sceneWith(R"({"type": "mesh", "file": ")" + (kMeshes / "spot" / "spot_triangulated.obj").string() +
                    R"(", "position": [0.3, -0.2, 2.2], "rotation": [10, 150, 0], "scale": 1.3, "material": "lamp"})",
                R"(, "probe": {"size": 48, "position": [0, 0, 0]})");
  prism::Renderer renderer(*ctx, scene, {16, 16});
  renderer.renderFrame(0.0, prism::TimingClock::Timestamps);
  Faces faces = probeFaces(*ctx, *runner, renderer);
  const uint32_t n = faces[0].width;
  prism::Mesh spot = prism::loadObj(kMeshes / "spot" / "spot_triangulated.obj");
  std::vector<prism::gpu::GpuBvhNode> nodes = prism::buildBvh(spot);
  const glm::mat4 toObject = glm::inverse(prism::objectTransform(scene.objects[0], 0.0));
  int hits = 0, disagree = 0;
  for (uint32_t f = 0; f < 6; ++f)
    for (uint32_t j = 0; j < n; ++j)
      for (uint32_t i = 0; i < n; ++i) {
        glm::vec3 d = texelDirection(f, i, j, n);
        auto cpu = prism::traceBvh(nodes, spot, glm::vec3(toObject * glm::vec4(0, 0, 0, 1)), glm::mat3(toObject) * d);
        float gpu = faces[f].at(i, j, 3);
        bool gpuHit = gpu < float(PRISM_MISS_DISTANCE);
        hits += cpu.has_value();
        if (cpu.has_value() != gpuHit || (cpu && std::abs(gpu - cpu->t) > 2e-3f * cpu->t)) ++disagree;
      }
  EXPECT_GT(hits, 300);
  EXPECT_LE(disagree, hits / 100) << "of " << hits << " texels that see Spot";
  std::cout << hits << " texels see Spot, " << disagree << " disagree with the CPU\n";
}

TEST_F(GpuTest, MirrorShapesInConstantEnvironmentVanish) {
  // A perfect mirror reflects the constant environment: a turned box (the hero), a floor and Spot
  // are invisible, edges and silhouettes included. Each drawn alone in plastic shows, so the
  // mirrors vanish because they reflect, not because nothing was drawn.
  const std::string spot = (kMeshes / "spot" / "spot_triangulated.obj").string();
  auto objects = [&](const char* material, int only) {
    const std::string shapes[3] = {
        R"({"type": "box", "halfExtents": [0.6, 0.45, 0.5], "rotation": [25, 35, 0], "material": "M", "hero": true})",
        R"({"type": "plane", "center": [0, -1.2, 0], "size": [6, 6], "material": "M"})",
        R"({"type": "mesh", "file": ")" + spot + R"(", "position": [1.4, 0.2, 0.5], "scale": 0.6, "material": "M"})"};
    std::string list;
    for (int k = 0; k < 3; ++k) {
      if (only >= 0 && k != only) continue;
      std::string s = shapes[k];
      s.replace(s.find("\"M\""), 3, std::string("\"") + material + "\"");
      list += (list.empty() ? "" : ", ") + s;
    }
    return list;
  };
  auto render = [&](const prism::Scene& scene) {
    prism::Renderer renderer(*ctx, scene, {96, 64});
    renderer.renderFrame(0.0, prism::TimingClock::Fenced);
    return renderer.readHdr();
  };
  prism::ImageData mirrors = render(sceneWith(objects("mirror", -1), R"(, "probe": {"size": 32})"));
  for (uint32_t y = 0; y < mirrors.height; ++y)
    for (uint32_t x = 0; x < mirrors.width; ++x)
      for (int c = 0; c < 3; ++c) ASSERT_NEAR(mirrors.at(x, y, c), kSky[c], 2e-3f * kSky[c]) << x << "," << y;
  for (int k = 0; k < 3; ++k) {
    prism::ImageData shown =
        render(sceneWith(objects("plastic", k), R"(, "probe": {"size": 32, "position": [0, 0, 0]})"));
    int differ = 0;
    for (uint32_t i = 0; i < shown.width * shown.height; ++i) differ += std::abs(shown.pixels[4 * i] - kSky.r) > 0.02f;
    EXPECT_GT(differ, 100) << "object " << k << " drew almost nothing";
  }
}

TEST_F(GpuTest, RasterAndRayCastAgreeOnEveryPixel) {
  // Emissive box, floor and Spot rasterized; each pixel centre's camera ray cast on the CPU
  // (the same objectTransform, Spot through its BVH) hits something exactly where the raster drew
  // an object, but for a few pixels on outlines.
  const auto spotFile = kMeshes / "spot" / "spot_triangulated.obj";
  prism::Scene scene =
      sceneWith(R"({"type": "box", "center": [-0.9, 0.3, 0], "halfExtents": [0.5, 0.4, 0.3],
                                     "rotation": [20, 40, 10], "material": "lamp"},
                                    {"type": "plane", "center": [0, -1, 0], "normal": [0, 1, 0.2], "size": [3, 2], "material": "lamp"},
                                    {"type": "mesh", "file": ")" +
                spotFile.string() +
                R"(", "position": [0.9, 0, 0.3], "rotation": [0, -60, 0], "scale": 0.8, "material": "lamp"})");
  const uint32_t w = 96, h = 64;
  prism::Renderer renderer(*ctx, scene, {w, h});
  renderer.renderFrame(0.0, prism::TimingClock::Fenced);
  prism::ImageData hdr = renderer.readHdr();
  // The renderer's camera: look-at, reversed-Z perspective, Vulkan's downward y.
  const prism::Camera& cam = scene.camera;
  glm::mat4 proj = glm::perspectiveRH_ZO(glm::radians(cam.fovY), float(w) / float(h), 1000.0f, 0.05f);
  proj[1][1] *= -1.0f;
  const glm::mat4 invViewProj = glm::inverse(proj * glm::lookAt(cam.position, cam.target, cam.up));
  prism::Mesh spot = prism::loadObj(spotFile);
  std::vector<prism::gpu::GpuBvhNode> nodes = prism::buildBvh(spot);
  auto hitsSomething = [&](glm::vec3 o, glm::vec3 d) {
    for (const prism::Object& obj : scene.objects) {
      glm::mat4 toObject = glm::inverse(prism::objectTransform(obj, 0.0));
      glm::vec3 oo(toObject * glm::vec4(o, 1.0f)), od = glm::mat3(toObject) * d;
      if (obj.type == prism::Object::Type::Box && rayBox(oo, od, glm::vec3(-1), glm::vec3(1)) > 0.0f) return true;
      if (obj.type == prism::Object::Type::Plane) {
        float t = -oo.y / od.y;
        glm::vec3 p = oo + t * od;
        if (t > 0.0f && std::abs(p.x) <= 1.0f && std::abs(p.z) <= 1.0f) return true;
      }
      if (obj.type == prism::Object::Type::Mesh && prism::traceBvh(nodes, spot, oo, od)) return true;
    }
    return false;
  };
  int drawn = 0, disagree = 0;
  for (uint32_t y = 0; y < h; ++y)
    for (uint32_t x = 0; x < w; ++x) {
      glm::vec2 ndc((x + 0.5f) / w * 2.0f - 1.0f, (y + 0.5f) / h * 2.0f - 1.0f);
      glm::vec4 nearP = invViewProj * glm::vec4(ndc, 1.0f, 1.0f), farP = invViewProj * glm::vec4(ndc, 0.5f, 1.0f);
      glm::vec3 o = glm::vec3(nearP) / nearP.w, d = glm::normalize(glm::vec3(farP) / farP.w - o);
      bool raster = hdr.at(x, y, 0) > 1.5f;  // emission 3 against a sky of 0.25
      drawn += raster;
      disagree += raster != hitsSomething(o, d);
    }
  std::cout << drawn << " pixels drawn, " << disagree << " disagree with the CPU ray cast\n";
  EXPECT_GT(drawn, 1000);
  EXPECT_LE(disagree, drawn / 200);
}

namespace {

// Whether the ray from the origin along d meets the object at `time`: the cube [-1, 1]^3 of its
// own space grown (margin > 0) or shrunk (margin < 0).
bool seesBox(const prism::Object& box, double time, glm::vec3 d, float margin) {
  glm::mat4 toObject = glm::inverse(prism::objectTransform(box, time));
  glm::vec3 o(toObject * glm::vec4(0, 0, 0, 1));
  float s = 1.0f + margin;
  return rayBox(o, glm::mat3(toObject) * d, glm::vec3(-s), glm::vec3(s)) > 0.0f;
}

// Two probes of one scene at two times: texels that see the moving box (objects[0]) at neither
// time are bit-identical, texels that see it at one time only have changed.
void expectOnlyTheMoverChanges(const prism::Context& ctx, prism::CommandRunner& runner, const prism::Scene& scene,
                               double t0, double t1) {
  prism::Renderer renderer(ctx, scene, {16, 16});
  renderer.renderFrame(t0, prism::TimingClock::Timestamps);
  Faces a = probeFaces(ctx, runner, renderer);
  renderer.renderFrame(t1, prism::TimingClock::Timestamps);
  Faces b = probeFaces(ctx, runner, renderer);
  const prism::Object& box = scene.objects[0];
  int same = 0, changed = 0;
  for (uint32_t f = 0; f < 6; ++f) {
    const uint32_t n = a[f].width;
    for (uint32_t j = 0; j < n; ++j)
      for (uint32_t i = 0; i < n; ++i) {
        glm::vec3 d = texelDirection(f, i, j, n);
        bool near0 = seesBox(box, t0, d, 0.02f), near1 = seesBox(box, t1, d, 0.02f);
        bool in0 = seesBox(box, t0, d, -0.02f), in1 = seesBox(box, t1, d, -0.02f);
        bool differs = false;
        for (int c = 0; c < 4; ++c) differs = differs || a[f].at(i, j, c) != b[f].at(i, j, c);
        if (!near0 && !near1) {
          ++same;
          EXPECT_FALSE(differs) << "face " << f << " texel " << i << "," << j << " never sees the box";
        } else if ((in0 && !near1) || (in1 && !near0)) {
          ++changed;
          EXPECT_TRUE(differs) << "face " << f << " texel " << i << "," << j << " sees the box at one time only";
        }
      }
  }
  EXPECT_GT(same, 1000);
  EXPECT_GT(changed, 10);
}

// The mover first; a lamp, a floor and Spot stay put (and must not change).
std::string withStaticObjects(const std::string& mover) {
  return mover + R"(, {"type": "sphere", "center": [-3, 0.5, 0], "radius": 0.7, "material": "plastic"},
                    {"type": "plane", "center": [0, -2, 0], "size": [3, 3], "material": "plastic"},
                    {"type": "mesh", "file": ")" +
         (kMeshes / "spot" / "spot_triangulated.obj").string() +
         R"(", "position": [0, 0.5, -3], "material": "plastic"})";
}

}  // namespace

TEST_F(GpuTest, KeyframedBoxChangesOnlyTheTexelsThatSeeIt) {
  prism::Scene scene =
      sceneWith(withStaticObjects(R"({"type": "box", "halfExtents": [0.4, 0.5, 0.3], "material": "lamp",
      "animation": {"keyframes": [{"time": 0, "position": [3, 0, 1]}, {"time": 2, "position": [3, 0, -1]}]}})"),
                R"(, "probe": {"size": 24, "position": [0, 0, 0]})");
  expectOnlyTheMoverChanges(*ctx, *runner, scene, 0.25, 1.5);
}

TEST_F(GpuTest, SpinningBoxChangesOnlyTheTexelsThatSeeIt) {
  prism::Scene scene =
      sceneWith(withStaticObjects(R"({"type": "box", "center": [3, 0, 0], "halfExtents": [0.2, 0.6, 1.0],
      "material": "lamp", "animation": {"spin": {"axis": [0, 1, 0], "period": 4}}})"),
                R"(, "probe": {"size": 24, "position": [0, 0, 0]})");
  expectOnlyTheMoverChanges(*ctx, *runner, scene, 0.0, 1.0);
}

namespace {
// `count` spheres and boxes around the probe, in alternating order: every texel sees the nearest of
// them at its distance, or the sky, as a test of every object in turn finds (texels at some
// object's outline left out), on a probe of probeSize². Returns the texels hit.
int probeSeesTheNearestOf(const prism::Context& ctx, prism::CommandRunner& runner, int count, int probeSize) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::string objects;
  std::vector<Shape> shapes;
  for (int k = 0; k < count; ++k) {
    glm::vec3 c;
    do c = 7.0f * glm::vec3(u(rng), u(rng), u(rng));
    while (glm::length(c) < 2.5f || glm::length(c) > 7.0f);
    const float r = 0.35f + 0.25f * u(rng);
    char buf[256];
    if (k % 2) {
      std::snprintf(buf, sizeof buf, R"(%s{"type": "sphere", "center": [%.4f, %.4f, %.4f], "radius": %.4f, "material": "lamp"})",
                    objects.empty() ? "" : ", ", c.x, c.y, c.z, r);
      shapes.push_back([=](glm::vec3 d, float margin) {
        auto t = [&](float radius) {  // the near root from the origin (outside every sphere)
          const float b = glm::dot(c, d), disc = b * b - (glm::dot(c, c) - radius * radius);
          return disc < 0.0f || b - std::sqrt(disc) <= 0.0f ? -1.0f : b - std::sqrt(disc);
        };
        return Expected{t(r * (1.0f - margin)) > 0.0f, t(r * (1.0f + margin)) < 0.0f, t(r)};
      });
    } else {
      const glm::vec3 h(r, 0.7f * r, 1.2f * r);
      std::snprintf(buf, sizeof buf, R"(%s{"type": "box", "center": [%.4f, %.4f, %.4f], "halfExtents": [%.4f, %.4f, %.4f], "material": "lamp"})",
                    objects.empty() ? "" : ", ", c.x, c.y, c.z, h.x, h.y, h.z);
      shapes.push_back(worldBox(c - h, c + h));
    }
    objects += buf;
  }
  prism::Scene scene = sceneWith(objects, R"(, "probe": {"size": )" + std::to_string(probeSize) + R"(, "position": [0, 0, 0]})");
  prism::Renderer renderer(ctx, scene, {16, 16});
  renderer.renderFrame(0.0, prism::TimingClock::Timestamps);
  auto nearest = [&](glm::vec3 d, float margin) {
    Expected all{false, true, 3.0e38f};
    for (const Shape& s : shapes) {
      const Expected e = s(d, margin);
      if (!e.hit && !e.clear) return Expected{false, false, 0.0f};  // at an outline: either may be right
      if (e.hit) all = Expected{true, false, std::min(all.t, e.t)};
    }
    return all;
  };
  return expectProbeSees(probeFaces(ctx, runner, renderer), nearest);
}
}  // namespace

TEST_F(GpuTest, ProbeSeesEachOfManyObjectsThroughTheTopLevel) {
  static_assert(48 > PRISM_FLAT_OBJECTS);  // rays walk the top level over the objects
  EXPECT_GT(probeSeesTheNearestOf(*ctx, *runner, 48, 32), 500);
}

TEST_F(GpuTest, ProbeSeesEachOfAFewObjectsByShape) {
  // At most PRISM_FLAT_OBJECTS: a loop a shape over the objects listed by shape (the list is not
  // the objects' order: spheres are the odd ones).
  static_assert(8 <= PRISM_FLAT_OBJECTS);
  EXPECT_GT(probeSeesTheNearestOf(*ctx, *runner, 8, 64), 80);
}
