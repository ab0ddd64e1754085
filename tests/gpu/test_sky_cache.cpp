// The sky of a still camera, drawn once and copied in at the start of each later frame
// (ShadingOptions::keepStillSky, SkyCache): the image the user reads is the one drawn every frame,
// to the bit, through a sequence that holds the camera still, moves it, and changes each input of
// the sky (the exposure, the environment's intensity) in turn; and the cache is used where it may
// be, and only there.
#include <string>

#include "frame/renderer.h"
#include "gpu/gpu_test.h"
#include "scene/scene.h"

using prism::test::GpuTest;

namespace {

size_t valuesDiffering(const prism::ImageData& a, const prism::ImageData& b) {
  EXPECT_EQ(a.pixels.size(), b.pixels.size());
  size_t n = 0;
  for (size_t i = 0; i < a.pixels.size() && i < b.pixels.size(); ++i) n += a.pixels[i] != b.pixels[i] ? 1u : 0u;
  return n;
}

}  // namespace

TEST_F(GpuTest, AStillCamerasSkyCopiedInIsTheSkyDrawnEveryFrame) {
  const prism::Scene demo = prism::test::shippedScenes().front().second;
  prism::Scene blended = demo;  // over the sky copied in: the HDR target (BLEND is "over" in radiance)
  prism::test::blendMaterial(blended, "red", 0.5f);
  struct Case {
    const char* name;
    prism::Scene scene;
    bool fuse;
  };
  for (Case& c : std::vector<Case>{{"the demo, the tone map fused", demo, true}, {"the demo, HDR", demo, false},
                                   {"a BLEND sphere (HDR)", blended, true}}) {
    SCOPED_TRACE(c.name);
    prism::Scene& scene = c.scene;  // both renderers read it; the sequence below edits it between frames
    prism::RenderSettings s;
    s.width = 160;
    s.height = 90;
    s.fuseTonemap = c.fuse;
    prism::RenderSettings drawing = s;
    drawing.shading.keepStillSky = false;
    prism::Renderer kept(*ctx, scene, s), drawn(*ctx, scene, drawing);
    // Frame by frame: what changes before it, and whether the kept renderer's sky is then drawn where
    // no object is, drawn into the cache and copied in (the camera as the frame before's), or copied in.
    enum class Sky { Drawn, Filled, Copied };
    struct Frame {
      const char* change;
      Sky sky;
    };
    const Frame frames[] = {{"none (the first frame)", Sky::Drawn},
                            {"none", Sky::Filled},
                            {"none", Sky::Copied},
                            {"the camera moves", Sky::Drawn},
                            {"none", Sky::Filled},
                            {"none", Sky::Copied},
                            {"the exposure", Sky::Drawn},
                            {"none", Sky::Filled},
                            {"the environment's intensity", Sky::Drawn},
                            {"none", Sky::Filled},
                            {"the camera turns", Sky::Drawn},
                            {"none", Sky::Filled},
                            {"none", Sky::Copied}};
    uint64_t fills = 0, copies = 0;
    for (size_t f = 0; f < std::size(frames); ++f) {
      const std::string change = frames[f].change;
      SCOPED_TRACE("frame " + std::to_string(f) + ", changed before it: " + change);
      if (change == "the camera moves") scene.camera.position += glm::vec3(0.3f, 0.1f, 0.0f);
      if (change == "the exposure") scene.camera.exposure *= 1.5f;
      if (change == "the environment's intensity") scene.environment.intensity *= 0.7f;
      if (change == "the camera turns") scene.camera.target += glm::vec3(0.0f, 0.2f, 0.0f);
      const double time = f / 60.0;  // (the objects move every frame: the sky is theirs to cover)
      kept.renderFrame(time, prism::TimingClock::Fenced);
      drawn.renderFrame(time, prism::TimingClock::Fenced);
      fills += frames[f].sky == Sky::Filled ? 1u : 0u;
      copies += frames[f].sky != Sky::Drawn ? 1u : 0u;
      EXPECT_EQ(kept.skyCache().fills(), fills);
      EXPECT_EQ(kept.skyCache().copies(), copies);
      EXPECT_EQ(drawn.skyCache().copies(), 0u);
      ASSERT_EQ(kept.fusedTonemap(), drawn.fusedTonemap());
      const prism::ImageData a = kept.fusedTonemap() ? kept.readDisplay() : kept.readHdr();
      const prism::ImageData b = drawn.fusedTonemap() ? drawn.readDisplay() : drawn.readHdr();
      EXPECT_EQ(valuesDiffering(a, b), 0u) << "of " << a.pixels.size() << " channel values";
      if (!kept.fusedTonemap()) EXPECT_EQ(valuesDiffering(kept.readDisplay(), drawn.readDisplay()), 0u) << "the display image";
    }
  }
}
