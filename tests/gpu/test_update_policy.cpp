// Probe update policies: a time-sliced probe (k faces a frame) publishes, at the end of each cycle,
// exactly the cube a full update renders at the cycle's first frame: no seams from content that
// moved between faces, and it is never ahead of that time. A probe whose sharp levels are filtered
// a slice of their faces a frame (ProbeSettings::filterSlices) holds, in each face of those levels,
// exactly what a whole filter gave at the frame that last filtered it, and everything else of the
// frame's own. (lavapipe keeps an image's contents through a transition from UNDEFINED too, so on it
// this does not tell whether the slice's barrier keeps the other faces: validation and a device
// that discards would.)
#include <algorithm>
#include <array>

#include "frame/renderer.h"
#include "gpu/gpu_test.h"
#include "scene/scene.h"
#include "vk/transfer.h"

using prism::test::GpuTest;

namespace {

prism::Scene movingScene(const std::string& update) {
  return prism::parseScene(R"({"camera": {"position": [0, 1, 5], "target": [0, 0, 0]},
      "environment": {"color": [0.2, 0.3, 0.5]},
      "materials": {"mirror": {"baseColor": [1, 1, 1], "metallic": 1, "roughness": 0},
                    "red": {"baseColor": [0.9, 0.1, 0.1], "roughness": 0.5}},
      "objects": [{"type": "sphere", "radius": 0.5, "material": "mirror", "hero": true},
                  {"type": "sphere", "center": [1.6, 0, 0], "radius": 0.4, "material": "red",
                   "animation": {"orbit": {"axis": [0, 1, 0], "period": 1}}}],
      "probe": {"size": 16, )" + update + "}}",
                           "test", ".");
}

prism::CubeImage level0(const prism::Context& ctx, prism::CommandRunner& runner, const prism::Renderer& r) {
  return prism::readbackCube(ctx, runner, r.probe().cube(), prism::ProbePass::kReadyState, 0);
}

}  // namespace

TEST_F(GpuTest, TimeSlicedProbePublishesTheCubeOfItsCyclesFirstFrame) {
  prism::Scene sliced = movingScene(R"("update": "timeSliced", "facesPerFrame": 2)");
  prism::Scene full = movingScene(R"("update": "everyFrame")");
  prism::RenderSettings s{32, 32};
  prism::Renderer a(*ctx, sliced, s);
  const double dt = 0.05;  // the red sphere moves 18 degrees a frame: faces of different frames disagree
  std::vector<prism::FrameTiming> t;
  for (int i = 0; i < 4; ++i) t.push_back(a.renderFrame(i * dt, prism::TimingClock::Fenced));
  // Frame 0 renders everything; frames 1..3 are one cycle (faces 0-1, 2-3, 4-5) at time 1 dt,
  // filtered and published on frame 3 only.
  auto ran = [&](int frame, const std::string& pass) {
    for (const auto& p : t[frame].passes)
      if (p.name == pass) return !p.skipped;
    return false;
  };
  // The mirror level is written by its own pass, or by the bright split when the split runs.
  auto mirror = [&](int frame) { return ran(frame, "prefilter 0") || ran(frame, "bright split"); };
  EXPECT_TRUE(ran(0, "probe render") && ran(0, "probe mips"));
  EXPECT_TRUE(ran(1, "probe render") && !ran(1, "probe mips") && !mirror(1));
  EXPECT_TRUE(ran(2, "probe render") && !ran(2, "probe mips") && !mirror(2));
  EXPECT_TRUE(ran(3, "probe render") && ran(3, "probe mips") && mirror(3));
  prism::CubeImage got = level0(*ctx, *runner, a);

  prism::Renderer b(*ctx, full, s);
  b.renderFrame(1 * dt, prism::TimingClock::Fenced);
  prism::CubeImage want = level0(*ctx, *runner, b);
  ASSERT_EQ(got.size, want.size);
  for (int f = 0; f < 6; ++f)
    for (size_t k = 0; k < want.faces[f].pixels.size(); ++k)
      ASSERT_EQ(got.faces[f].pixels[k], want.faces[f].pixels[k]) << "face " << f << " value " << k;

  // The same cube is not the one of the last frame's time (the content did move).
  prism::Renderer c(*ctx, full, s);
  c.renderFrame(3 * dt, prism::TimingClock::Fenced);
  prism::CubeImage later = level0(*ctx, *runner, c);
  double diff = 0.0;
  for (int f = 0; f < 6; ++f)
    for (size_t k = 0; k < later.faces[f].pixels.size(); ++k) diff += std::abs(later.faces[f].pixels[k] - got.faces[f].pixels[k]);
  EXPECT_GT(diff, 1.0);
}

TEST_F(GpuTest, SlicedSharpLevelsHoldEachFaceFromTheFrameThatFilteredIt) {
  const prism::Scene demo = prism::test::shippedScenes().front().second;  // the dynamic demo: 128^2, a sun, four moving objects
  prism::RenderSettings s;
  s.width = 64;
  s.height = 36;
  prism::RenderSettings slicing = s, whole = s;
  slicing.filterSlices = 3;
  whole.filterSlices = 1;
  prism::Renderer a(*ctx, demo, slicing), b(*ctx, demo, whole);
  ASSERT_EQ(a.filterSlices(), 3u);
  ASSERT_EQ(b.filterSlices(), 1u);
  std::vector<uint32_t> sliced, others;  // the computed levels above the mirror
  for (uint32_t level = 1; level < a.prefilter().levels(); ++level)
    if (a.prefilter().computes(level)) (a.slicedLevel(level) ? sliced : others).push_back(level);
  ASSERT_EQ(sliced, (std::vector<uint32_t>{1, 2, 3}));  // (levels of 64, 32 and 16 texels a side)
  ASSERT_FALSE(others.empty());
  const double dt = 1.0 / 30.0;
  std::vector<prism::CubeMips> wholeAt;  // b's levels, frame by frame
  std::array<int, 6> filteredAt{};       // the frame that last filtered each face of a's sharp levels
  size_t lagging = 0;                    // sharp-level values of a's that are not b's of the same frame
  for (int f = 0; f < 7; ++f) {
    SCOPED_TRACE("frame " + std::to_string(f));
    a.renderFrame(f * dt, prism::TimingClock::Fenced);
    b.renderFrame(f * dt, prism::TimingClock::Fenced);
    wholeAt.push_back(b.prefilter().read(*runner));
    const prism::CubeMips got = a.prefilter().read(*runner);
    // Frame 0 filters every face; then faces 0-1, 2-3, 4-5 in turn.
    if (f == 0) filteredAt.fill(0);
    else for (int face = 2 * ((f - 1) % 3); face < 2 * ((f - 1) % 3) + 2; ++face) filteredAt[face] = f;
    for (uint32_t level = 0; level < a.prefilter().levels(); ++level) {
      if (level > 0 && !a.prefilter().computes(level)) continue;
      const bool isSliced = std::find(sliced.begin(), sliced.end(), level) != sliced.end();
      for (int face = 0; face < 6; ++face) {
        const std::vector<float>& want = wholeAt[isSliced ? filteredAt[face] : f].levels.at(level).faces[face].pixels;
        const std::vector<float>& now = wholeAt[f].levels.at(level).faces[face].pixels;
        const std::vector<float>& mine = got.levels.at(level).faces[face].pixels;
        ASSERT_EQ(mine.size(), want.size());
        size_t apart = 0;
        for (size_t k = 0; k < mine.size(); ++k) {
          apart += mine[k] != want[k] ? 1u : 0u;
          lagging += mine[k] != now[k] ? 1u : 0u;
        }
        EXPECT_EQ(apart, 0u) << "level " << level << ", face " << face << " (filtered at frame " << filteredAt[face] << ")";
      }
    }
  }
  // The objects moved: the faces filtered frames ago are not this frame's (the test sees the lag).
  EXPECT_GT(lagging, 1000u);
}
