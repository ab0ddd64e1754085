// The sky of a still camera, drawn once and copied in at the start of each later frame
// (ShadingOptions::keepStillSky, SkyCache): the image the user reads is the one drawn every frame,
// to the bit, through a sequence that holds the camera still, moves it and moves it back to the
// cached view, changes each input of the sky (the exposure, the environment's intensity) in turn and
// turns the cache off and on; with the frame in one submission and a pass each; and the cache is
// filled and copied where it may be, and only there.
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
    prism::TimingClock clock;  // (timestamps: the frame in one submission, fenced: a pass each)
  };
  for (Case& c : std::vector<Case>{{"the demo, the tone map fused", demo, true, prism::TimingClock::Timestamps},
                                   {"the demo, HDR", demo, false, prism::TimingClock::Fenced},
                                   {"a BLEND sphere, HDR", blended, false, prism::TimingClock::Fenced}}) {
    SCOPED_TRACE(c.name);
    prism::Scene& scene = c.scene;  // both renderers read it; the sequence below edits it between frames
    prism::RenderSettings s;
    s.width = 160;
    s.height = 90;
    s.fuseTonemap = c.fuse;
    prism::RenderSettings drawing = s;
    drawing.shading.keepStillSky = false;
    prism::Renderer kept(*ctx, scene, s), drawn(*ctx, scene, drawing);
    ASSERT_EQ(kept.fusedTonemap(), c.fuse);
    // Frame by frame: what changes before it, and whether the kept renderer's sky is then drawn where
    // no object is, drawn into the cache and copied in (the inputs as the frame before's), or copied
    // in (the inputs the cache's). The HDR image does not depend on the exposure.
    enum class Sky { Drawn, Filled, Copied };
    const Sky afterExposure = c.fuse ? Sky::Drawn : Sky::Copied, stillAfterExposure = c.fuse ? Sky::Filled : Sky::Copied;
    const glm::vec3 step(0.3f, 0.1f, 0.0f);
    const std::vector<std::pair<std::string, Sky>> frames = {{"none (the first frame)", Sky::Drawn},
                                                             {"none", Sky::Filled},
                                                             {"none", Sky::Copied},
                                                             {"the camera moves", Sky::Drawn},
                                                             {"the camera moves back", Sky::Copied},  // (the cache's view)
                                                             {"the camera moves", Sky::Drawn},
                                                             {"none", Sky::Filled},
                                                             {"none", Sky::Copied},
                                                             {"the exposure", afterExposure},
                                                             {"none", stillAfterExposure},
                                                             {"the environment's intensity", Sky::Drawn},
                                                             {"none", Sky::Filled},
                                                             {"the cache turned off", Sky::Drawn},
                                                             {"the cache turned on", Sky::Filled},
                                                             {"the camera turns", Sky::Drawn},
                                                             {"none", Sky::Filled},
                                                             {"none", Sky::Copied}};
    uint64_t fills = 0, copies = 0;
    for (size_t f = 0; f < frames.size(); ++f) {
      const auto& [change, sky] = frames[f];
      SCOPED_TRACE("frame " + std::to_string(f) + ", changed before it: " + change);
      if (change == "the camera moves") scene.camera.position += step;
      if (change == "the camera moves back") scene.camera.position -= step;
      if (change == "the exposure") scene.camera.exposure *= 1.5f;
      if (change == "the environment's intensity") scene.environment.intensity *= 0.7f;
      if (change == "the camera turns") scene.camera.target += glm::vec3(0.0f, 0.2f, 0.0f);
      if (change == "the cache turned off" || change == "the cache turned on") {
        prism::ShadingOptions o = kept.settings().shading;
        o.keepStillSky = change == "the cache turned on";
        kept.setShading(o);
      }
      const double time = f / 60.0;  // (the objects move every frame: the sky is theirs to cover)
      kept.renderFrame(time, c.clock);
      drawn.renderFrame(time, c.clock);
      fills += sky == Sky::Filled ? 1u : 0u;
      copies += sky != Sky::Drawn ? 1u : 0u;
      EXPECT_EQ(kept.skyCache().fills(), fills);
      EXPECT_EQ(kept.skyCache().copies(), copies);
      EXPECT_EQ(drawn.skyCache().copies(), 0u);
      const prism::ImageData a = c.fuse ? kept.readDisplay() : kept.readHdr();
      const prism::ImageData b = c.fuse ? drawn.readDisplay() : drawn.readHdr();
      EXPECT_EQ(valuesDiffering(a, b), 0u) << "of " << a.pixels.size() << " channel values";
      if (!c.fuse) EXPECT_EQ(valuesDiffering(kept.readDisplay(), drawn.readDisplay()), 0u) << "the display image";
    }
  }
}
