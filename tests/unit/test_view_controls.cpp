// prism-view's logic without a window: keys, material presets, the orbit camera, title timings.
#include <gtest/gtest.h>

#include "controls.h"
#include "frame_stats.h"
#include "orbit_camera.h"

namespace prism::view {
namespace {

KeyPress press(int key) { return {key, false}; }

TEST(ViewControls, ModeKeysAndCycles) {
  ShadingOptions s;
  uint32_t preset = 0;
  EXPECT_EQ(applyKey(press(GLFW_KEY_1), s, nullptr, preset), KeyAction::Shading);
  EXPECT_EQ(s.mode, ShadingOptions::Mode::Reflection);
  applyKey(press(GLFW_KEY_2), s, nullptr, preset);
  EXPECT_EQ(s.mode, ShadingOptions::Mode::Refraction);
  applyKey(press(GLFW_KEY_3), s, nullptr, preset);
  EXPECT_EQ(s.mode, ShadingOptions::Mode::Mix);
  applyKey(press(GLFW_KEY_F), s, nullptr, preset);
  EXPECT_EQ(s.fresnel, ShadingOptions::Fresnel::Schlick);
  applyKey(press(GLFW_KEY_F), s, nullptr, preset);
  EXPECT_EQ(s.fresnel, ShadingOptions::Fresnel::Exact);
  for (auto want : {ShadingOptions::Correction::Box, ShadingOptions::Correction::March, ShadingOptions::Correction::Trace,
                    ShadingOptions::Correction::None}) {
    applyKey(press(GLFW_KEY_C), s, nullptr, preset);
    EXPECT_EQ(s.correction, want);
  }
  applyKey(press(GLFW_KEY_S), s, nullptr, preset);
  EXPECT_EQ(s.lookup, ShadingOptions::Lookup::SphereMap);
  const bool dispersion = s.dispersion;
  applyKey(press(GLFW_KEY_D), s, nullptr, preset);
  EXPECT_NE(s.dispersion, dispersion);
  EXPECT_EQ(applyKey({GLFW_KEY_D, true}, s, nullptr, preset), KeyAction::None) << "toggles ignore auto-repeat";
  EXPECT_TRUE(s.shadows);
  EXPECT_EQ(applyKey(press(GLFW_KEY_H), s, nullptr, preset), KeyAction::Shadows);
  EXPECT_FALSE(s.shadows);
  using T = ShadingOptions::ShadowTechnique;
  EXPECT_EQ(s.shadowTechnique, T::Auto);
  for (T next : {T::Rays, T::Map, T::Auto}) {
    EXPECT_EQ(applyKey(press(GLFW_KEY_G), s, nullptr, preset), KeyAction::Shadows);
    EXPECT_EQ(s.shadowTechnique, next);
  }
  EXPECT_EQ(applyKey(press(GLFW_KEY_ESCAPE), s, nullptr, preset), KeyAction::Quit);
  EXPECT_EQ(applyKey(press(GLFW_KEY_Q), s, nullptr, preset), KeyAction::Quit);
  EXPECT_EQ(applyKey(press(GLFW_KEY_P), s, nullptr, preset), KeyAction::ProbeSize);
  EXPECT_EQ(applyKey(press(GLFW_KEY_R), s, nullptr, preset), KeyAction::ReloadShaders);
}

TEST(ViewControls, MaterialPresetsAndSteps) {
  ShadingOptions s;
  Material m;
  m.metallic = 1.0f;
  m.roughness = 0.5f;
  uint32_t preset = 0;
  for (float ior : {1.33f, 1.52f, 1.77f, 2.42f, 1.33f}) {
    EXPECT_EQ(applyKey(press(GLFW_KEY_M), s, &m, preset), KeyAction::Material);
    EXPECT_FLOAT_EQ(m.ior, ior);
    EXPECT_EQ(m.transmission, 1.0f);
    EXPECT_EQ(m.metallic, 0.0f);
    EXPECT_EQ(m.roughness, 0.0f);
  }
  EXPECT_EQ(applyKey(press(GLFW_KEY_M), s, nullptr, preset), KeyAction::None) << "no material: nothing to edit";
  applyKey({GLFW_KEY_RIGHT_BRACKET, true}, s, &m, preset);  // repeats allowed
  EXPECT_NEAR(m.ior, 1.34f, 1e-5f);
  applyKey(press(GLFW_KEY_PERIOD), s, &m, preset);
  EXPECT_NEAR(m.roughness, 0.05f, 1e-6f);
  applyKey(press(GLFW_KEY_COMMA), s, &m, preset);
  applyKey(press(GLFW_KEY_COMMA), s, &m, preset);
  EXPECT_EQ(m.roughness, 0.0f) << "clamped at 0";
  m.ior = 1.0f;
  applyKey(press(GLFW_KEY_LEFT_BRACKET), s, &m, preset);
  EXPECT_EQ(m.ior, 1.0f) << "clamped at 1";
}

TEST(ViewControls, ProbeSizes) {
  EXPECT_EQ(nextProbeSize(64), 128u);
  EXPECT_EQ(nextProbeSize(128), 256u);
  EXPECT_EQ(nextProbeSize(256), 64u);
  EXPECT_EQ(nextProbeSize(512), 64u);
}

TEST(ViewOrbitCamera, ReproducesTheSceneCamera) {
  Camera c;
  c.position = {1.0f, 1.2f, 6.0f};
  c.target = {0.0f, 0.2f, 0.5f};
  OrbitCamera o = OrbitCamera::from(c);
  Camera back;
  o.apply(back);
  EXPECT_NEAR(glm::length(back.position - c.position), 0.0f, 1e-5f);
  EXPECT_EQ(back.target, c.target);

  o.zoom(1.0);
  o.apply(back);
  EXPECT_NEAR(glm::length(back.position - back.target), 0.9f * glm::length(c.position - c.target), 1e-4f);
  o.orbit(0.0, 1e6);  // far past the pole: clamped
  o.apply(back);
  EXPECT_LT(back.position.y - back.target.y, o.distance);
  EXPECT_GT(back.position.y, back.target.y);
}

TEST(ViewFrameStats, MeansAndPrefilterSum) {
  FrameStats stats;
  FrameTiming t;
  t.passes = {{"probe render", 4.0}, {"prefilter 0", 1.0}, {"prefilter 1", 2.0}, {"shade", 6.0}, {"sphere map", 0.0}};
  t.passes[4].skipped = true;
  stats.add(t, 20.0);
  t.passes[3].ms = 8.0;
  stats.add(t, 30.0);
  EXPECT_EQ(stats.summary(), "40.0 fps, frame 25.0 ms | probe render 4.0, prefilter 3.0, shade 7.0 ms");
}

}  // namespace
}  // namespace prism::view
