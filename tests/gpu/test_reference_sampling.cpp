// The reference renderer's gather (issue 15, part 2): the environment's light is drawn where it
// is (a small sun found by every pixel, not by chance), each pixel's points are its own, and its
// default is converged on the demo scene to within the bench's resolution of error figures.
#include <cmath>
#include <cstdio>

#include "frame/renderer.h"
#include "gpu/gpu_test.h"
#include "io/image_compare.h"
#include "io/image_io.h"
#include "io/paths.h"
#include "passes/environment.h"
#include "passes/reference_pass.h"
#include "reference/prefilter_reference.h"
#include "scene/scene.h"
#include "vk/transfer.h"

namespace fs = std::filesystem;
using prism::test::GpuTest;

namespace {

// A lat-long of a dim sky (0.05) with a sun of 20 000 and 2.5 degrees of radius at 40 degrees
// of elevation: 0.048 % of the sky's solid angle, 99.5 % of its light (99.8 % of the irradiance
// on an upward plane).
prism::ImageData sunnySky() {
  prism::ImageData img;
  img.width = 512;
  img.height = 256;
  img.channels = 4;
  img.pixels.assign(size_t(img.width) * img.height * 4, 0.05f);
  const glm::vec3 sun = glm::normalize(glm::vec3(0.3f, std::tan(glm::radians(40.0f)), 0.8f));
  for (uint32_t y = 0; y < img.height; ++y)
    for (uint32_t x = 0; x < img.width; ++x) {
      const glm::vec3 d = glm::normalize(prism::gpu::latLongDirection(glm::vec2((x + 0.5f) / img.width, (y + 0.5f) / img.height)));
      const bool inSun = glm::dot(d, sun) > std::cos(glm::radians(2.5f));
      for (int c = 0; c < 3; ++c) img.at(x, y, c) = inSun ? 20000.0f : 0.05f;
      img.at(x, y, 3) = 1.0f;
    }
  return img;
}

}  // namespace

TEST_F(GpuTest, ReferenceFindsASmallSunEverywhere) {
  // A Lambertian plane (IOR 1: no specular lobe) under the sunny sky, seen from above: every pixel's
  // exact radiance is albedo / pi x E(+Y), E the irradiance of the environment the renderer holds
  // (its cube, integrated texel by texel on the CPU). At 32 rays per strategy the reference is
  // within 1 % of it on the mean and 4 % per pixel (RMS). Measured: -0.09 % and 2.8 %; drawing only
  // the BRDF's directions (the table off, the sun then blurred to each ray's footprint) gave
  // +0.37 % and 5.9 %.
  const fs::path dir = fs::temp_directory_path() / ("prism_reference_sampling_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  prism::writeImage(dir / "sky.exr", sunnySky());
  prism::Scene scene = prism::parseScene(R"({"camera": {"position": [0, 3, 4], "target": [0, 0, 0], "fovY": 30},
      "environment": {"file": "sky.exr"},
      "materials": {"white": {"baseColor": [0.8, 0.8, 0.8], "roughness": 1, "ior": 1}},
      "objects": [{"type": "plane", "center": [0, 0, 0], "normal": [0, 1, 0], "size": [100, 100], "material": "white"}]})",
                                         "sunny", dir);
  prism::RenderSettings rs;
  rs.width = 48;
  rs.height = 32;
  rs.reference = true;
  rs.referenceSamples = 32;
  prism::Renderer renderer(*ctx, scene, rs);
  renderer.renderFrame(0.0, prism::TimingClock::Fenced);
  const prism::ImageData hdr = renderer.readHdr();

  const prism::EnvironmentMap env = prism::loadEnvironment(*ctx, *runner, scene.environment);
  const prism::CubeImage cube = prism::readbackCube(*ctx, *runner, env.cube, prism::EnvironmentMap::kReadyState, 0);
  const double want = 0.8 / M_PI * prism::reference::irradiance(prism::reference::fromCube(cube), glm::dvec3(0, 1, 0)).g;
  double sum = 0.0, squares = 0.0;
  size_t pixels = 0;
  for (size_t k = 0; k < size_t(rs.width) * rs.height; ++k) {
    if (hdr.pixels[k * 4 + 3] != 1.0f) continue;  // the plane's pixels (alpha: 1 + object)
    const double e = (hdr.pixels[k * 4 + 1] - want) / want;
    sum += e;
    squares += e * e;
    ++pixels;
  }
  ASSERT_GT(pixels, size_t(rs.width) * rs.height / 2);
  const double meanError = sum / double(pixels), rms = std::sqrt(squares / double(pixels));
  std::printf("plane under a small sun: expected %.4f, mean relative error %.4f %%, per pixel %.4f %% RMS over %zu pixels\n", want,
              100.0 * meanError, 100.0 * rms, pixels);
  EXPECT_LE(std::abs(meanError), 0.01);
  EXPECT_LE(rms, 0.04);
  fs::remove_all(dir);
}

TEST_F(GpuTest, ReferenceDefaultIsConvergedOnTheDemo) {
  // The dynamic demo (a 69 000 sun, rough ground, glass, gold) at the bench's scene time, 96 x 54:
  // one run at the default rays against the mean of eight more, each with its own seed (an 8x run:
  // eight times the rays, independent). The noise estimated from two runs (sigma: their RMSE over
  // sqrt 2, what the bench's figure is made of) predicts the error against the mean of eight,
  // sigma sqrt(1 + 1/8), within 30 %: the runs' differences are noise, not a pattern. Display RMSE
  // at most 0.005 (issue 15).
  const prism::Scene scene = prism::loadScene(prism::assetDirectory() / "scenes" / "dynamic.json");
  prism::RenderSettings rs;
  rs.width = 96;
  rs.height = 54;
  rs.reference = true;
  prism::Renderer renderer(*ctx, scene, rs);
  std::vector<prism::ImageData> runs;
  for (int k = 0; k < 9; ++k) {
    renderer.renderFrame(1.0, prism::TimingClock::Fenced);
    runs.push_back(renderer.readDisplay());
  }
  prism::ImageData mean = runs[1];
  for (size_t p = 0; p < mean.pixels.size(); ++p) {
    double s = 0.0;
    for (int k = 1; k < 9; ++k) s += runs[k].pixels[p];
    mean.pixels[p] = float(s / 8.0);
  }
  const double error = prism::compareImages(runs[0], mean).rmse;
  const double sigma = prism::compareImages(runs[0], runs[1]).rmse / std::sqrt(2.0);
  std::printf("reference at %u rays per strategy: display RMSE %.5f against the mean of 8 runs; noise from two runs %.5f "
              "(predicts %.5f)\n", rs.referenceSamples, error, sigma, sigma * std::sqrt(1.125));
  // Measured 0.0040 (sigma 0.0036) at 320 rays per strategy; 0.0073 at 128.
  EXPECT_LE(error, 0.005);
  EXPECT_NEAR(error, sigma * std::sqrt(1.125), 0.3 * error);
  EXPECT_GT(sigma, 0.0);  // the runs are independent: their points differ
}

namespace {

// The reference of `scene` at w x h, its gather rays in `slices` dispatches to start with.
prism::ImageData referenceHdr(const prism::Context& ctx, const prism::Scene& scene, uint32_t w, uint32_t h, uint32_t samples,
                              uint32_t slices, uint32_t* slicesTaken) {
  prism::RenderSettings s;
  s.width = w;
  s.height = h;
  s.reference = true;
  s.referenceSamples = samples;
  s.referenceSlices = slices;
  prism::Renderer r(ctx, scene, s);
  r.renderFrame(0.5, prism::TimingClock::Fenced);
  *slicesTaken = r.referenceSlices();
  return r.readHdr();
}

}  // namespace

TEST_F(GpuTest, ReferenceInSlicesIsTheReferenceInOne) {
  // The dynamic demo (within the loop budget in one dispatch) with its gather rays in one dispatch
  // and in five (64 rays: slices of 13, the last of 12): the same rays, summed in another order, so
  // the same image to float rounding (fp16 output: at most a step of 2^-10 relative, measured 0).
  const prism::Scene scene = prism::loadScene(prism::assetDirectory() / "scenes" / "dynamic.json");
  uint32_t one = 0, five = 0;
  const prism::ImageData a = referenceHdr(*ctx, scene, 64, 36, 64, 1, &one);
  const prism::ImageData b = referenceHdr(*ctx, scene, 64, 36, 64, 5, &five);
  EXPECT_EQ(one, 1u);
  EXPECT_EQ(five, 5u);
  double worst = 0.0;
  for (size_t i = 0; i < a.pixels.size(); ++i)
    worst = std::max(worst, std::abs(double(a.pixels[i]) - b.pixels[i]) / std::max(1e-3, std::abs(double(a.pixels[i]))));
  std::printf("  one dispatch against five: largest relative difference %.2e\n", worst);
  EXPECT_LT(worst, 2e-3);
}

TEST_F(GpuTest, ReferenceOfMeshesTakesTheSlicesTheLoopBudgetNeeds) {
  // The meshes scene (Spot and the teapot: every gather ray walks their BVHs) at the default 320
  // rays: in one dispatch lavapipe's loop budget ran out in 14 % of the pixels (their gathers then
  // cut short, their rays' walks after one node), silently wrong. The renderer finds it
  // (loop_budget.glsl) and takes more slices until no invocation runs out; the image is then that
  // of twice the slices, to float rounding.
  const prism::Scene scene = prism::loadScene(prism::assetDirectory() / "scenes" / "meshes.json");
  uint32_t found = 0, twice = 0;
  const prism::ImageData a = referenceHdr(*ctx, scene, 48, 27, 320, 1, &found);
  std::printf("  the meshes' reference took its gather rays in %u dispatches\n", found);
  if (ctx->isCpuDevice()) EXPECT_GT(found, 1u);
  const prism::ImageData b = referenceHdr(*ctx, scene, 48, 27, 320, 2 * found, &twice);
  EXPECT_EQ(twice, 2 * found);
  double worst = 0.0;
  for (size_t i = 0; i < a.pixels.size(); ++i)
    worst = std::max(worst, std::abs(double(a.pixels[i]) - b.pixels[i]) / std::max(1e-3, std::abs(double(a.pixels[i]))));
  std::printf("  against twice the slices: largest relative difference %.2e\n", worst);
  EXPECT_LT(worst, 2e-3);
}
