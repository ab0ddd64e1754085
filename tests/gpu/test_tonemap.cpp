// The tone map fused into the shading pass (RenderSettings::fuseTonemap, ShadePass::Target::Display)
// against the tone-mapping pass: the display image the user reads, both ways, on the shipped scenes,
// at another exposure and with the camera inside the glass hero; and where fusing is refused.
#include <algorithm>
#include <cmath>
#include <string>

#include "frame/renderer.h"
#include "gpu/gltf_quad.h"
#include "gpu/gpu_test.h"
#include "io/paths.h"
#include "scene/scene.h"

using prism::test::GpuTest;

namespace {

struct Difference {
  double largestSteps = 0.0;  // the largest channel difference, in 8-bit steps
  size_t pixels = 0;          // pixels where some channel differs at all
};

Difference compareDisplays(const prism::ImageData& a, const prism::ImageData& b) {
  Difference d;
  for (uint32_t y = 0; y < a.height; ++y)
    for (uint32_t x = 0; x < a.width; ++x) {
      bool differs = false;
      for (int c = 0; c < 3; ++c) {
        const double steps = std::abs(double(a.at(x, y, c)) - double(b.at(x, y, c))) * 255.0;
        d.largestSteps = std::max(d.largestSteps, steps);
        differs = differs || steps > 0.0;
      }
      d.pixels += differs ? 1u : 0u;
    }
  return d;
}

// The display image of `scene`'s frame `frames - 1` (at 1/60 s a frame) at 160 x 90, the tone map
// fused or in its own pass; `fused` says which ran.
prism::ImageData display(const prism::Context& ctx, const prism::Scene& scene, bool fuse, uint32_t frames, bool* fused = nullptr) {
  prism::RenderSettings s;
  s.width = 160;
  s.height = 90;
  s.fuseTonemap = fuse;
  prism::Renderer r(ctx, scene, s);
  for (uint32_t i = 0; i < frames; ++i) r.renderFrame(i / 60.0, prism::TimingClock::Timestamps);
  if (fused) *fused = r.fusedTonemap();
  return r.readDisplay();
}

}  // namespace

TEST_F(GpuTest, FusedToneMapWritesTheToneMappingPassesImage) {
  // Every pixel within one 8-bit step of the pass's, on any device (the fused pass cuts radiance to
  // fp16 before the curve as the HDR target does; a device may round that target to nearest
  // instead, and the curve moves less than a step for fp16's 2^-11). On lavapipe, whose target
  // rounds toward zero as the fused pass does, the same to the bit. The scenes: every shipped
  // one (glass, meshes, textures and MASK, a point light), the demo at exposure 3.7 (a fused pass
  // that ignored the camera's exposure fails), and with the camera inside the glass hero.
  std::vector<std::pair<std::string, prism::Scene>> scenes = prism::test::shippedScenes();
  prism::Scene bright = scenes.front().second;
  bright.camera.exposure = 3.7f;
  scenes.emplace_back("dynamic at exposure 3.7", bright);
  prism::Scene inside = scenes.front().second;
  inside.camera.position = glm::vec3(0.1f, 0.2f, 0.3f);  // inside the hero (radius 1 at the origin)
  scenes.emplace_back("dynamic from inside the hero", inside);
  const bool lavapipe = ctx->deviceName().find("llvmpipe") != std::string::npos;
  for (const auto& [name, scene] : scenes) {
    SCOPED_TRACE(name);
    bool fused = false;
    const prism::ImageData withPass = display(*ctx, scene, false, 2), fusedImage = display(*ctx, scene, true, 2, &fused);
    ASSERT_TRUE(fused) << "nothing in it blends: the tone map should be fused";
    const Difference d = compareDisplays(fusedImage, withPass);
    EXPECT_LE(d.largestSteps, 1.001);  // (the read-back holds k / 255 as float)
    EXPECT_LE(d.pixels, lavapipe ? 0u : size_t(0.01 * 160 * 90)) << d.pixels << " pixels differ";
  }
  // The exposure reaches the fused pass: at 3.7 the demo is brighter than at its own 0.8.
  const Difference exposure = compareDisplays(display(*ctx, bright, true, 2), display(*ctx, scenes.front().second, true, 2));
  EXPECT_GT(exposure.pixels, size_t(0.9 * 160 * 90));
}

TEST_F(GpuTest, FusedToneMapIsRefusedWhereSomethingBlends) {
  // glTF's BLEND is "over" in linear radiance, which the display target cannot do: the renderer
  // keeps the tone-mapping pass (and its HDR image), and the shading pass itself refuses the
  // display target for such a scene with a message naming the material.
  prism::test::QuadSpec q;
  q.baseColor = glm::vec4(0.5f, 0.5f, 0.5f, 0.25f);
  q.alphaMode = "BLEND";
  const prism::Scene blended = prism::test::loadQuad(prism::test::writeQuad("tonemap_blend.gltf", q));
  prism::RenderSettings s;
  s.width = 32;
  s.height = 32;
  s.fuseTonemap = true;
  EXPECT_FALSE(prism::fusesTonemap(blended, s));
  prism::Renderer r(*ctx, blended, s);
  r.renderFrame(0.0, prism::TimingClock::Timestamps);
  EXPECT_FALSE(r.fusedTonemap());
  EXPECT_EQ(r.readHdr().width, 32u);
  prism::ShadePass pass(*ctx, 32, 32, prism::ShadePass::Target::Display);
  try {
    pass.prepare(blended, s.shading);
    FAIL() << "a display target with a BLEND material was prepared";
  } catch (const prism::Error& e) {
    EXPECT_NE(std::string(e.what()).find("BLEND material"), std::string::npos) << e.what();
  }
  // A fused renderer has no HDR image, and says so.
  const prism::Scene demo = prism::loadScene(prism::assetDirectory() / "scenes" / "dynamic.json");
  prism::Renderer fused(*ctx, demo, s);
  fused.renderFrame(0.0, prism::TimingClock::Timestamps);
  ASSERT_TRUE(fused.fusedTonemap());
  EXPECT_THROW(fused.readHdr(), prism::Error);
}
