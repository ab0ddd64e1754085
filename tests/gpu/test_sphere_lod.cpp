// Shading-pass speed-ups that must change no pixel. The shading pass draws each sphere at the tessellation its size on the screen asks for
// (sphereLodFor), or as its outline's octagon where nothing comes near it (drawsSilhouette); the sphere is shaded analytically along the ray through each pixel's centre, so
// the polygon drawn changes no pixel where spheres do not meet: the image is the one the
// finest tessellation gives, to the bit.
#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstring>

#include "frame/renderer.h"
#include "gpu/gpu_test.h"
#include "io/paths.h"
#include "passes/scene_gpu.h"
#include "passes/shade_pass.h"
#include "scene/scene.h"

using prism::test::GpuTest;

namespace {
// The HDR images of `scene` rendered by two renderers, the settings of the k-th set by set(s, k).
template <class Set>
std::array<prism::ImageData, 2> renderTwice(const prism::Context& ctx, const prism::Scene& scene, prism::RenderSettings s, Set set) {
  std::array<prism::ImageData, 2> images;
  for (int k = 0; k < 2; ++k) {
    set(s, k);
    prism::Renderer r(ctx, scene, s);
    r.renderFrame(0.0, prism::TimingClock::Fenced);
    images[k] = r.readHdr();
  }
  return images;
}
// How many channel values of the two images differ at all.
size_t valuesApart(const std::array<prism::ImageData, 2>& images) {
  EXPECT_EQ(images[0].pixels.size(), images[1].pixels.size());
  size_t differ = 0;
  for (size_t i = 0; i < std::min(images[0].pixels.size(), images[1].pixels.size()); ++i) differ += images[0].pixels[i] != images[1].pixels[i];
  return differ;
}
}  // namespace

TEST_F(GpuTest, ASpheresTessellationChangesNoPixelOfIt) {
  const prism::Scene scene = prism::parseScene(R"({"camera": {"position": [0, 0.6, 6], "target": [0, 0, 0], "fovY": 40},
      "environment": {"file": ")" + (prism::assetDirectory() / "env" / "studio_small_03_1k.hdr").string() + R"("},
      "materials": {"mirror": {"baseColor": [1, 1, 1], "metallic": 1, "roughness": 0},
                    "glass": {"baseColor": [1, 1, 1], "roughness": 0, "ior": 1.52, "transmission": 1},
                    "red": {"baseColor": [0.8, 0.1, 0.05], "roughness": 0.4}},
      "objects": [{"type": "sphere", "radius": 1, "material": "glass", "hero": true},
                  {"type": "sphere", "center": [2.2, 0.2, 0.5], "radius": 0.5, "material": "mirror"},
                  {"type": "sphere", "center": [-2.5, 0, -8], "radius": 0.7, "material": "red"},
                  {"type": "box", "center": [0, -1.6, 0], "halfExtents": [6, 0.5, 6], "material": "red"}],
      "lights": [{"type": "directional", "direction": [-0.4, -1, -0.3], "intensity": 1}],
      "probe": {"size": 32}})",
                                               "test", ".");
  const uint32_t w = 320, h = 180;
  // The spheres are drawn coarser than the finest here (else this would compare nothing).
  uint32_t coarser = 0;
  for (const prism::Object& o : scene.objects)
    if (o.type == prism::Object::Type::Sphere) coarser += prism::sphereLodFor(scene, o, 0.0, h).segments < PRISM_SPHERE_SEGMENTS;
  ASSERT_EQ(coarser, 3u);
  prism::Scene finest = scene;
  finest.geometry.sphereLods.clear();  // every sphere at its own range: the finest
  prism::RenderSettings s;
  s.width = w;
  s.height = h;
  std::array<prism::ImageData, 2> images;
  for (int k = 0; k < 2; ++k) {
    prism::Renderer r(*ctx, k == 0 ? scene : finest, s);
    r.renderFrame(0.0, prism::TimingClock::Fenced);
    images[k] = r.readHdr();
  }
  EXPECT_EQ(valuesApart(images), 0u) << "of " << images[0].pixels.size() << " channel values";
}

// A sphere that nothing else comes near is drawn as the octagon around its outline
// (ShadingOptions::sphereSilhouettes, drawsSilhouette): the image is the one its tessellation
// gives, to the bit, seen in perspective and orthographic, with shadow rects splitting the draws
// (the spheres shadow the ground), a sphere sunk into a box and a BLEND sphere (both tessellated:
// with the box ignored, its octagon shows the box in front of it, 111 values apart).
TEST_F(GpuTest, SpheresDrawnAsTheirOutlinesChangeNoPixel) {
  prism::Scene scene = prism::parseScene(R"({"camera": {"position": [0.5, 1.8, 6], "target": [0, 0.2, 0], "fovY": 45},
      "environment": {"file": ")" + (prism::assetDirectory() / "env" / "rooitou_park_1k.hdr").string() + R"("},
      "materials": {"glass": {"baseColor": [0.9, 1, 0.9], "roughness": 0, "ior": 1.5, "transmission": 1},
                    "mirror": {"baseColor": [0.9, 0.9, 0.9], "metallic": 1, "roughness": 0},
                    "red": {"baseColor": [0.8, 0.1, 0.05], "roughness": 0.4},
                    "gold": {"baseColor": [1, 0.8, 0.3], "metallic": 1, "roughness": 0.3},
                    "veil": {"baseColor": [0.2, 0.4, 0.9]},
                    "grey": {"baseColor": [0.5, 0.5, 0.5], "roughness": 0.8}},
      "objects": [{"type": "sphere", "center": [0, 0.5, 0], "radius": 0.8, "material": "glass", "hero": true},
                  {"type": "sphere", "center": [1.9, 0.7, 0.6], "radius": 0.45, "material": "mirror"},
                  {"type": "sphere", "center": [-1.7, 1.4, -0.4], "radius": 0.35, "material": "red"},
                  {"type": "sphere", "center": [-1.6, -0.25, 1.2], "radius": 0.4, "material": "gold"},
                  {"type": "box", "center": [-1.6, -0.8, 1.2], "halfExtents": [0.5, 0.3, 0.5], "material": "grey"},
                  {"type": "sphere", "center": [1.4, 1.9, -1.5], "radius": 0.3, "material": "veil"},
                  {"type": "box", "center": [0, -1.6, 0], "halfExtents": [6, 0.3, 6], "material": "grey"}],
      "lights": [{"type": "directional", "direction": [-0.3, -1, -0.2], "intensity": 2}],
      "probe": {"size": 32}})",
                                         "test", ".");
  prism::test::blendMaterial(scene, "veil", 0.5f);
  for (bool orthographic : {false, true}) {
    SCOPED_TRACE(orthographic ? "orthographic" : "perspective");
    prism::Scene seen = scene;
    seen.camera.orthographic = orthographic;
    seen.camera.ymag = 2.2f;
    prism::RenderSettings s;
    s.width = 240;
    s.height = 135;
    s.shading.shadowTechnique = prism::ShadingOptions::ShadowTechnique::Rays;
    std::array<uint32_t, 2> outlines{};
    std::array<prism::ImageData, 2> images;
    for (int k = 0; k < 2; ++k) {
      s.shading.sphereSilhouettes = k == 0;
      prism::Renderer r(*ctx, seen, s);
      r.renderFrame(0.0, prism::TimingClock::Fenced);
      images[k] = r.readHdr();
      outlines[k] = r.silhouetteSpheres();
    }
    EXPECT_EQ(outlines[0], 3u);  // the glass, the mirror and the red sphere
    EXPECT_EQ(outlines[1], 0u);
    EXPECT_EQ(valuesApart(images), 0u) << "of " << images[0].pixels.size() << " channel values";
  }
}

// Shadow rays only from objects something can shadow (ShadingOptions::cullShadowRays,
// shadowReceivers): the image is the one every object's rays give, to the bit, with objects of
// both kinds in view under a sun (skipped: the glass sphere, a box and a sphere with nothing
// between them and the light; tracing: the box under the glass, tinted, and the ground,
// everything's; a mesh's own shadow: ShadowReceivers.TellsTheGroundFromWhatRestsOnIt).
TEST_F(GpuTest, ShadowRaysLeftOutWhereNothingCanCastChangeNoPixel) {
  const prism::Scene scene = prism::parseScene(R"({"camera": {"position": [0, 3, 7], "target": [0, 0, 0], "fovY": 45},
      "environment": {"color": [0.3, 0.35, 0.4]},
      "materials": {"glass": {"baseColor": [0.9, 1, 0.9], "roughness": 0, "ior": 1.5, "transmission": 1},
                    "red": {"baseColor": [0.8, 0.1, 0.05], "roughness": 0.5},
                    "grey": {"baseColor": [0.5, 0.5, 0.5], "roughness": 0.8}},
      "objects": [{"type": "sphere", "center": [-1.5, 1.2, 0], "radius": 0.5, "material": "glass", "hero": true},
                  {"type": "box", "center": [-1.5, 0, 0], "halfExtents": [0.6, 0.3, 0.6], "material": "red"},
                  {"type": "box", "center": [2.5, 0.5, 1.5], "halfExtents": [0.3, 0.3, 0.3], "material": "red"},
                  {"type": "sphere", "center": [2.0, 2.2, -1.0], "radius": 0.4, "material": "red"},
                  {"type": "sphere", "center": [0, -50.3, 0], "radius": 50, "material": "grey"}],
      "lights": [{"type": "directional", "direction": [-0.3, -1, -0.2], "intensity": 2}],
      "probe": {"size": 16}})",
                                               "test", ".");
  std::vector<uint8_t> receives;
  std::vector<glm::vec4> balls;
  prism::shadowReceivers(scene, 0.0, receives, balls);
  EXPECT_EQ(std::vector<uint8_t>(receives.begin(), receives.end()), (std::vector<uint8_t>{0, 1, 0, 0, 1}));
  prism::RenderSettings s;
  s.width = 160;
  s.height = 90;
  s.shading.shadowTechnique = prism::ShadingOptions::ShadowTechnique::Rays;
  const auto images = renderTwice(*ctx, scene, s, [](prism::RenderSettings& s, int k) { s.shading.cullShadowRays = k == 0; });
  EXPECT_EQ(valuesApart(images), 0u) << "of " << images[0].pixels.size() << " channel values";
}

// A shadowed sphere or box is drawn with shadow rays inside its shadow rects and by the variant
// without them over the rest (splitShadowRays): the image is the one a single draw with shadow
// rays everywhere gives, to the bit (the second draw's depth test leaves what the first drew, and
// no shadow falls outside the rects), with glass, a rotated box and a sphere ground receiving.
TEST_F(GpuTest, ShadowRectsSplitADrawAndChangeNoPixel) {
  const prism::Scene scene = prism::parseScene(R"({"camera": {"position": [0, 2.5, 6], "target": [0, 0, 0], "fovY": 45},
      "environment": {"file": ")" + (prism::assetDirectory() / "env" / "studio_small_03_1k.hdr").string() + R"("},
      "materials": {"glass": {"baseColor": [0.9, 1, 0.9], "roughness": 0, "ior": 1.5, "transmission": 1},
                    "red": {"baseColor": [0.8, 0.1, 0.05], "roughness": 0.5},
                    "grey": {"baseColor": [0.5, 0.5, 0.5], "roughness": 0.8}},
      "objects": [{"type": "sphere", "center": [0, 0.6, 0], "radius": 0.6, "material": "glass", "hero": true},
                  {"type": "box", "center": [1.6, 0.3, 0.4], "halfExtents": [0.5, 0.3, 0.4], "material": "red", "rotation": [10, 35, 5]},
                  {"type": "sphere", "center": [0.5, 2.4, 0.8], "radius": 0.3, "material": "red"},
                  {"type": "box", "center": [-3.5, 0.5, -3], "halfExtents": [0.3, 0.3, 0.3], "material": "grey"},
                  {"type": "sphere", "center": [0, -50, 0], "radius": 50, "material": "grey"}],
      "lights": [{"type": "directional", "direction": [-0.3, -1, -0.4], "intensity": 2}],
      "probe": {"size": 16}})",
                                               "test", ".");
  const uint32_t w = 240, h = 135;
  // The ground (a sphere) is split, by rects that leave out most of the image; the glass hero,
  // shadowed by the sphere above it, is drawn either way.
  std::vector<uint8_t> receives;
  std::vector<glm::vec4> balls;
  prism::shadowReceivers(scene, 0.0, receives, balls);
  ASSERT_TRUE(receives[0] && receives[4]);
  std::vector<VkRect2D> rects;
  ASSERT_TRUE(prism::shadowRects(scene, 4, prism::viewProjection(scene.camera, float(w) / h), w, h, balls, rects));
  double area = 0.0;
  for (const VkRect2D& r : rects) area += double(r.extent.width) * r.extent.height;
  EXPECT_GT(area, 0.0);
  EXPECT_LT(area, 0.5 * w * h);
  prism::RenderSettings s;
  s.width = w;
  s.height = h;
  s.shading.shadowTechnique = prism::ShadingOptions::ShadowTechnique::Rays;
  const auto images = renderTwice(*ctx, scene, s, [](prism::RenderSettings& s, int k) { s.shading.splitShadowRays = k == 0; });
  EXPECT_EQ(valuesApart(images), 0u) << "of " << images[0].pixels.size() << " channel values";
}

// A draw's shadow rays test only the spheres, boxes and planes whose shadow can fall where it draws
// (cullShadowCasters, drawCasters: an object's casters, and in each shadow rect those whose capsule's
// rect meets it): the image is the one rays through every object give, to the bit, with the draws
// split into shadow rects and not. The scenes: the demo at t = 1 s (its ground's rects each hold
// fewer than all of its casters: checked) and three casters (glass, a rotated box, a sphere) whose
// shadows overlap on a plane ground and on a sphere ground.
TEST_F(GpuTest, ShadowRaysTestingTheirDrawsCastersAloneChangeNoPixel) {
  const prism::Scene demo = prism::loadScene(prism::assetDirectory() / "scenes" / "dynamic.json");
  auto stack = [](const std::string& ground) {
    return prism::parseScene(R"({"camera": {"position": [0, 2.5, 6], "target": [0, 0, 0], "fovY": 45},
      "environment": {"file": ")" + (prism::assetDirectory() / "env" / "studio_small_03_1k.hdr").string() + R"("},
      "materials": {"glass": {"baseColor": [0.9, 1, 0.9], "roughness": 0, "ior": 1.5, "transmission": 1},
                    "red": {"baseColor": [0.8, 0.1, 0.05], "roughness": 0.5},
                    "grey": {"baseColor": [0.5, 0.5, 0.5], "roughness": 0.8}},
      "objects": [{"type": "sphere", "center": [0, 1.6, 0], "radius": 0.5, "material": "glass", "hero": true},
                  {"type": "box", "center": [0.4, 0.6, 0.3], "halfExtents": [0.5, 0.2, 0.4], "material": "red", "rotation": [10, 35, 5]},
                  {"type": "sphere", "center": [-0.6, 0.4, -0.2], "radius": 0.35, "material": "red"},
                  )" + ground + R"(],
      "lights": [{"type": "directional", "direction": [-0.3, -1, -0.4], "intensity": 2}],
      "probe": {"size": 16}})",
                             "test", ".");
  };
  const std::vector<std::pair<std::string, prism::Scene>> scenes = {
      {"demo", demo},
      {"stack on a plane", stack(R"({"type": "plane", "center": [0, 0, 0], "size": [8, 8], "material": "grey"})")},
      {"stack on a sphere", stack(R"({"type": "sphere", "center": [0, -50, 0], "radius": 50, "material": "grey"})")}};
  const uint32_t w = 240, h = 135;
  {
    // The demo's ground (object 5) is split, and no rect of it lists every caster of the ground.
    std::vector<uint8_t> receives;
    std::vector<glm::vec4> balls;
    std::vector<uint32_t> casters, rectCasters;
    prism::shadowReceivers(demo, 1.0, receives, balls, &casters);
    std::vector<VkRect2D> rects;
    ASSERT_TRUE(prism::shadowRects(demo, 5, prism::viewProjection(demo.camera, float(w) / h), w, h, balls, rects, &rectCasters));
    ASSERT_EQ(rectCasters.size(), rects.size());
    for (uint32_t c : rectCasters) EXPECT_LT(std::popcount(c & casters[5]), std::popcount(casters[5])) << std::hex << c;
  }
  for (const auto& [name, scene] : scenes)
    for (bool split : {true, false}) {
      SCOPED_TRACE(name + (split ? ", split" : ", one draw"));
      prism::RenderSettings s;
      s.width = w;
      s.height = h;
      s.shading.shadowTechnique = prism::ShadingOptions::ShadowTechnique::Rays;
      s.shading.splitShadowRays = split;
      std::array<prism::ImageData, 2> images;
      for (int k = 0; k < 2; ++k) {
        s.shading.cullShadowCasters = k == 0;
        prism::Renderer r(*ctx, scene, s);
        r.renderFrame(1.0, prism::TimingClock::Fenced);
        images[k] = r.readHdr();
      }
      EXPECT_EQ(valuesApart(images), 0u) << "of " << images[0].pixels.size() << " channel values";
    }
}

// The shading pass's fragment shaders read the objects as a uniform block where they fit
// (sceneFitsUniformBlocks: llvmpipe reads a storage buffer lane by lane), and so the lights and
// materials: the image is the one
// the storage buffer gives, within llvmpipe's rounding (a cube lookup's last bit can change with
// what its neighbouring lanes do), in a scene whose shadow rays, glass walk and analytic spheres
// read every field of the objects: a rotated box, spheres, a glass hero, a ground, shadow rays.
TEST(TraceFeatures, TransmissionIsOfWhatTheRaysMeet) {
  // Constant 6 (a material the rays can meet transmits) leaves a traced hit's transmission out of
  // the code where it is off: the probe leaves its hero out, so glass that only the hero wears
  // turns it off in the probe's rays but not in the camera's; a glass object beside it turns it
  // on in both; so does a glass material no object wears (a viewer may give it to one).
  auto scene = [](bool glassBeside) {
    return prism::parseScene(std::string(R"({"camera": {"position": [0, 1, 5], "target": [0, 0, 0]},
        "environment": {"color": [1, 1, 1]},
        "materials": {"glass": {"roughness": 0, "ior": 1.5, "transmission": 1},
                      "grey": {"baseColor": [0.5, 0.5, 0.5], "roughness": 0.8}},
        "objects": [{"type": "sphere", "center": [0, 0, 0], "radius": 1, "material": "glass", "hero": true},
                    {"type": "sphere", "center": [2, 0, 0], "radius": 0.5, "material": ")") +
                                 (glassBeside ? "glass" : "grey") + R"("}]})",
                             "test", ".");
  };
  EXPECT_FALSE(prism::traceFeatures(scene(false), true, true).transmission);
  EXPECT_TRUE(prism::traceFeatures(scene(false), false, true).transmission);
  EXPECT_TRUE(prism::traceFeatures(scene(true), true, true).transmission);
  EXPECT_TRUE(prism::traceFeatures(scene(true), false, true).transmission);
  prism::Scene unworn = scene(false);
  unworn.objects[0].material = unworn.objects[1].material;  // grey: the glass on no object
  EXPECT_TRUE(prism::traceFeatures(unworn, true, true).transmission);
  EXPECT_TRUE(prism::traceFeatures(unworn, false, true).transmission);
  for (prism::Material& m : unworn.materials) m.transmission = 0.0f;
  EXPECT_FALSE(prism::traceFeatures(unworn, true, true).transmission);
  EXPECT_FALSE(prism::traceFeatures(unworn, false, true).transmission);
}

TEST_F(GpuTest, ObjectsLightsAndMaterialsReadAsUniformBlocksShadeAsFromStorageBuffers) {
  const prism::Scene scene = prism::parseScene(R"({"camera": {"position": [0, 2.5, 6], "target": [0, 0, 0], "fovY": 45},
      "environment": {"file": ")" + (prism::assetDirectory() / "env" / "studio_small_03_1k.hdr").string() + R"("},
      "materials": {"glass": {"baseColor": [0.9, 1, 0.9], "roughness": 0, "ior": 1.5, "transmission": 1},
                    "red": {"baseColor": [0.8, 0.1, 0.05], "roughness": 0.5},
                    "gold": {"baseColor": [1, 0.8, 0.3], "metallic": 1, "roughness": 0.3},
                    "grey": {"baseColor": [0.5, 0.5, 0.5], "roughness": 0.8}},
      "objects": [{"type": "sphere", "center": [0, 0.6, 0], "radius": 0.6, "material": "glass", "hero": true},
                  {"type": "box", "center": [1.6, 0.3, 0.4], "halfExtents": [0.5, 0.3, 0.4], "material": "red",
                   "rotation": [10, 35, 5]},
                  {"type": "sphere", "center": [-1.5, 1.4, -0.5], "radius": 0.4, "material": "gold"},
                  {"type": "sphere", "center": [0, -50, 0], "radius": 50, "material": "grey"}],
      "lights": [{"type": "directional", "direction": [-0.3, -1, -0.4], "intensity": 2},
                 {"type": "point", "position": [1.5, 2.5, 1.5], "intensity": 6},
                 {"type": "spot", "position": [-1, 3, 1], "direction": [0.3, -1, -0.2], "intensity": 8, "outerConeAngle": 40}],
      "probe": {"size": 16}})",
                                               "test", ".");
  const prism::TraceFeatures features = prism::traceFeatures(scene, false, true);
  EXPECT_EQ(features.lightCount, 3u);
  EXPECT_EQ(features.materialCount, 4u);
  ASSERT_TRUE(prism::sceneFitsUniformBlocks(*ctx, features));
  const uint32_t range = ctx->limits().maxUniformBufferRange;
  for (int tooMany = 0; tooMany < 4; ++tooMany) {  // no object, or one more than the range holds of each
    prism::TraceFeatures f = features;
    if (tooMany == 0) f.objectCount = 0;
    if (tooMany == 1) f.objectCount = uint32_t(range / sizeof(prism::gpu::GpuObject) + 1);
    if (tooMany == 2) f.lightCount = uint32_t(range / sizeof(prism::gpu::GpuLight) + 1);
    if (tooMany == 3) f.materialCount = uint32_t(range / sizeof(prism::gpu::GpuMaterial) + 1);
    EXPECT_FALSE(prism::sceneFitsUniformBlocks(*ctx, f)) << tooMany;
  }
  prism::RenderSettings s;
  s.width = 160;
  s.height = 90;
  s.shading.shadowTechnique = prism::ShadingOptions::ShadowTechnique::Rays;
  const auto images = renderTwice(*ctx, scene, s, [](prism::RenderSettings& s, int k) { s.shading.uniformObjects = k == 0; });
  ASSERT_EQ(images[0].pixels.size(), images[1].pixels.size());
  prism::test::expectWithinRounding(images[0], images[1]);
}

// Objects wholly outside the view are not drawn (cullOutsideView, outsideView): the image is the
// one every draw gives, to the bit, where objects lie behind the camera, beside and above the view,
// beyond its far plane and across its edges (drawn), and where the ones left out still cast
// shadows into it and are seen in the probe; a BLEND sphere behind the camera (the HDR target).
TEST_F(GpuTest, ObjectsOutsideTheViewLeftUndrawnChangeNoPixel) {
  prism::Scene scene = prism::parseScene(R"({"camera": {"position": [0, 1, 0], "target": [0, 1, -5], "fovY": 50},
      "environment": {"file": ")" + (prism::assetDirectory() / "env" / "rooitou_park_1k.hdr").string() + R"("},
      "materials": {"glass": {"baseColor": [0.9, 1, 0.9], "roughness": 0, "ior": 1.5, "transmission": 1},
                    "red": {"baseColor": [0.8, 0.1, 0.05], "roughness": 0.5},
                    "veil": {"baseColor": [0.2, 0.4, 0.9]},
                    "mirror": {"baseColor": [0.9, 0.9, 0.9], "metallic": 1, "roughness": 0.1},
                    "grey": {"baseColor": [0.5, 0.5, 0.5], "roughness": 0.8}},
      "objects": [{"type": "sphere", "center": [0, 1, -5], "radius": 1, "material": "glass", "hero": true},
                  {"type": "box", "center": [4.4, 0.5, -5], "halfExtents": [0.6, 0.5, 0.5], "material": "red", "rotation": [0, 30, 0]},
                  {"type": "sphere", "center": [-4.8, 1.2, -5.5], "radius": 0.7, "material": "mirror"},
                  {"type": "sphere", "center": [0.5, 1.5, 4], "radius": 0.8, "material": "red"},
                  {"type": "box", "center": [0, 1.2, 3], "halfExtents": [0.4, 0.4, 0.4], "material": "mirror"},
                  {"type": "sphere", "center": [-1, 1, 2.5], "radius": 0.6, "material": "veil"},
                  {"type": "sphere", "center": [9, 1, -4], "radius": 0.5, "material": "red"},
                  {"type": "torus", "center": [0, 9, -3], "majorRadius": 1, "minorRadius": 0.3, "material": "mirror"},
                  {"type": "sphere", "center": [0, 1, -2000], "radius": 5, "material": "grey"},
                  {"type": "plane", "center": [0, 0, 0], "size": [40, 40], "material": "grey"}],
      "lights": [{"type": "directional", "direction": [0.2, -1, -0.9], "intensity": 2}],
      "probe": {"size": 32}})",
                                         "test", ".");
  prism::test::blendMaterial(scene, "veil", 0.5f);
  prism::RenderSettings s;
  s.width = 200;
  s.height = 120;
  std::array<uint32_t, 2> culled{};
  std::array<prism::ImageData, 2> images;
  for (int k = 0; k < 2; ++k) {
    s.shading.cullOutsideView = k == 0;
    prism::Renderer r(*ctx, scene, s);
    ASSERT_FALSE(r.fusedTonemap());  // (BLEND: the HDR target)
    r.renderFrame(0.0, prism::TimingClock::Fenced);
    images[k] = r.readHdr();
    culled[k] = r.culledObjects();
  }
  // Behind the camera: the red sphere, the mirror box and the BLEND veil; beside, above and beyond
  // the far plane: one each. The box and the mirror sphere across the view's sides (their centres
  // outside it: at z = -5 the sides are x = +-3.89) are drawn.
  EXPECT_EQ(culled[0], 6u);
  EXPECT_EQ(culled[1], 0u);
  EXPECT_EQ(valuesApart(images), 0u) << "of " << images[0].pixels.size() << " channel values";
}
