// prism capture --profile: a Chrome trace with one complete event per frame and per pass run,
// nested in time, each naming its clock.
#include <nlohmann/json.hpp>

#include <cstdio>
#include <fstream>

#include "tools/capture.h"
#include "frame/clock_check.h"
#include "tools/floor_bench.h"
#include "gpu/gpu_test.h"

namespace fs = std::filesystem;

TEST(Profile, CaptureWritesAChromeTraceOfEveryFrameAndPass) {
  fs::path dir = fs::temp_directory_path() / ("prism_profile_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  fs::path scene = dir / "scene.json";
  std::ofstream(scene) << R"({"environment": {"color": [0.2, 0.3, 0.4]}, "materials": {"m": {"metallic": 1, "roughness": 0}},
      "objects": [{"type": "sphere", "material": "m", "hero": true}], "probe": {"size": 16, "update": "onChange"}})";
  for (prism::TimingClock clock : {prism::TimingClock::Fenced, prism::TimingClock::Timestamps}) {
    prism::CaptureOptions o;
    o.scene.scene = scene;
    o.out = dir / "frame.png";
    o.profile = dir / "trace.json";
    o.frames = 4;
    o.render = {32, 32};
    o.validate = true;
    o.clock = clock;
    prism::runCapture(o);
    nlohmann::json trace = nlohmann::json::parse(std::ifstream(o.profile));
    int frames = 0, passes = 0, probeRenders = 0;
    double lastFrameEnd = -1.0;
    std::vector<std::pair<double, double>> frameSpans;
    for (const auto& e : trace.at("traceEvents")) {
      if (e.at("ph") != "X") continue;
      double ts = e.at("ts"), dur = e.at("dur");
      EXPECT_GE(dur, 0.0);
      EXPECT_TRUE(e.at("args").contains("clock"));
      if (e.at("cat") == "frame") {
        EXPECT_GE(ts, lastFrameEnd) << "frames do not overlap";
        lastFrameEnd = ts + dur;
        frameSpans.push_back({ts, ts + dur});
        ++frames;
      } else {
        ++passes;
        if (e.at("name") == "probe render") ++probeRenders;
        const auto& span = frameSpans.at(e.at("args").at("frame").get<size_t>());
        if (clock == prism::TimingClock::Fenced) {  // the same clock: a pass lies inside its frame
          EXPECT_GE(ts, span.first);
          EXPECT_LE(ts + dur, span.second + 1.0);
        }
      }
    }
    EXPECT_EQ(frames, 4);
    EXPECT_EQ(probeRenders, 1) << "onChange: a static scene renders its probe once";
    // A mirror needs level 0 only and no irradiance: probe render, mips and level 0 once, then
    // the shading pass every frame, the tone map fused into it (a PNG capture).
    EXPECT_EQ(passes, 3 + 4 * 1);
  }
  fs::remove_all(dir);
}

using prism::test::GpuTest;

TEST_F(GpuTest, ClockCheckMeasuresAComputeDispatchAfterARenderPass) {
  // The check behind the default clock: a dispatch of real work after a render pass, read by both
  // clocks. lavapipe's compute timestamps do not measure it (the default is then the fenced clock).
  const prism::ClockCheck& c = prism::checkClocks(*ctx);
  std::printf("%s\n", prism::describe(c).c_str());
  EXPECT_GT(c.hostMs, 0.5);  // real work, not just a submit
  EXPECT_EQ(c.timestampsTrusted, c.timestampMs >= 0.5 * c.hostMs);
  EXPECT_EQ(prism::defaultClock(*ctx), c.timestampsTrusted ? prism::TimingClock::Timestamps : prism::TimingClock::Fenced);
  if (ctx->isCpuDevice()) {  // what the README and docs/BENCHMARKS.md say of lavapipe
    EXPECT_LT(c.timestampMs, 0.25 * c.hostMs) << "lavapipe's timestamps now measure the dispatch: revisit the default clock";
    EXPECT_EQ(prism::defaultClock(*ctx), prism::TimingClock::Fenced);
  }
  EXPECT_EQ(&prism::checkClocks(*ctx), &c);  // once per device
  // A second context on the same device gets the same answer without measuring again; the cache
  // is keyed by the device, not by the Context's address (which a new context may reuse).
  prism::Context other(prism::ContextOptions{});
  EXPECT_EQ(&prism::checkClocks(other), &c);
}

TEST_F(GpuTest, FloorsAreMeasuredOverEveryTexel) {
  // The bench's floors (tools/floor_bench) under validation and synchronization validation (the
  // layouts of the cube written and of the cube sampled, the descriptors each kind of work binds).
  // What each costs is the bench's to report; here, that every floor is there, over its count.
  const uint32_t n = 16;
  const auto rows = prism::measureComputeFloors(*ctx, n, 2, {1u, 5u});
  ASSERT_EQ(rows.size(), 6u);
  const char* kinds[] = {"submit", "dispatch", "texel store", "cube sample", "ray against 1 sphere", "ray against 5 spheres"};
  for (size_t i = 0; i < rows.size(); ++i) {
    EXPECT_EQ(rows[i].work.rfind(kinds[i], 0), 0u) << rows[i].work;
    EXPECT_GT(rows[i].ms, 0.0) << rows[i].work;
    EXPECT_GE(rows[i].nsPerItem, 0.0) << rows[i].work;
    if (i >= 2) {
      EXPECT_EQ(rows[i].count, 6u * n * n) << rows[i].work;
    }
  }
}
