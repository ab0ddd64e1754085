// What a user reads of a baked file, at the file's own pixels, against the source's own integral:
// prism bake of real HDRs (rooitou_park_1k.hdr: a 69 000 sun; the studio; Kerner's), read with OpenEXR's
// functions at OpenEXR's pixel directions (Imf::CubeMap::direction: edge pixels on the cube's
// edges), each level against the brute-force GGX integral (N = V = R, alpha = roughness^2 from the
// file's `roughness` attribute) over every pixel of the lat-long with its exact solid angle
// (reference::prefilterGGX), and the irradianceSH attribute against the lat-long's SH projection
// and its irradiance integral. The same for `capture --dump-probe`, against the probe's own cube.
#include <ImfEnvmap.h>
#include <ImfEnvmapAttribute.h>
#include <ImfStandardAttributes.h>
#include <ImfFloatVectorAttribute.h>
#include <ImfHeader.h>
#include <ImfTiledRgbaFile.h>
#include <ImathBox.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "gpu/gpu_test.h"
#include "io/image_io.h"
#include "io/paths.h"
#include "reference/prefilter_reference.h"
#include "tools/bake.h"
#include "tools/capture.h"
#include "vk/transfer.h"

namespace fs = std::filesystem;
using prism::test::GpuTest;

namespace {

struct FileLevel {
  int size = 0;                 // face size
  Imath::Box2i window;          // the level's data window
  std::vector<Imf::Rgba> px;    // row-major over the window
  glm::dvec3 at(Imf::CubeMapFace face, int x, int y) const {
    Imath::V2f p = Imf::CubeMap::pixelPosition(face, window, Imath::V2f(float(x), float(y)));
    const Imf::Rgba& c = px[size_t(std::lround(p.y) - window.min.y) * size_t(window.max.x - window.min.x + 1) +
                            size_t(std::lround(p.x) - window.min.x)];
    return {double(c.r), double(c.g), double(c.b)};
  }
  glm::dvec3 direction(Imf::CubeMapFace face, int x, int y) const {
    Imath::V3f d = Imf::CubeMap::direction(face, window, Imath::V2f(float(x), float(y)));
    return glm::normalize(glm::dvec3(d.x, d.y, d.z));
  }
};

std::vector<FileLevel> readLevels(const fs::path& file, std::vector<float>& roughness, std::vector<float>& sh) {
  Imf::TiledRgbaInputFile in(file.string().c_str());
  EXPECT_TRUE(Imf::hasEnvmap(in.header()));
  if (const auto* r = in.header().findTypedAttribute<Imf::FloatVectorAttribute>("roughness")) roughness = r->value();
  if (const auto* s = in.header().findTypedAttribute<Imf::FloatVectorAttribute>("irradianceSH")) sh = s->value();
  std::vector<FileLevel> levels;
  for (int l = 0; l < in.numLevels(); ++l) {
    FileLevel level;
    level.window = in.dataWindowForLevel(l);
    const int w = level.window.max.x - level.window.min.x + 1, h = level.window.max.y - level.window.min.y + 1;
    if (h != 6 * w) break;  // past the cube levels
    level.size = w;
    level.px.resize(size_t(w) * h);
    in.setFrameBuffer(level.px.data() - level.window.min.x - size_t(level.window.min.y) * w, 1, size_t(w));
    in.readTiles(0, in.numXTiles(l) - 1, 0, in.numYTiles(l) - 1, l);
    levels.push_back(std::move(level));
  }
  return levels;
}

double luminance(glm::dvec3 c) { return 0.2126 * c.r + 0.7152 * c.g + 0.0722 * c.b; }

// Per level: 40 pixels drawn at random and the brightest, the relative error of each (|file -
// integral| / |integral|, rgb) in a root mean square, at most 1 % on every level with alpha >= 0.05;
// every pixel of the levels of 4 x 4 and below.
void expectLevelsMatch(const std::vector<FileLevel>& levels, const std::vector<float>& roughness,
                       const prism::reference::Environment& env, std::mt19937& rng) {
  for (size_t l = 1; l < levels.size(); ++l) {
    const FileLevel& level = levels[l];
    const int n = level.size;
    std::vector<std::array<int, 3>> pixels;  // face, x, y
    if (n <= 4) {
      for (int f = 0; f < 6; ++f)
        for (int y = 0; y < n; ++y)
          for (int x = 0; x < n; ++x) pixels.push_back({f, x, y});
    } else {
      std::uniform_int_distribution<int> face(0, 5), coord(0, n - 1);
      for (int k = 0; k < 40; ++k) pixels.push_back({face(rng), coord(rng), coord(rng)});
      std::array<int, 3> brightest{0, 0, 0};
      double best = -1.0;
      for (int f = 0; f < 6; ++f)
        for (int y = 0; y < n; ++y)
          for (int x = 0; x < n; ++x)
            if (double v = luminance(level.at(Imf::CubeMapFace(f), x, y)); v > best) {
              best = v;
              brightest = {f, x, y};
            }
      pixels.push_back(brightest);
    }
    double sum = 0.0, worst = 0.0;
    for (const auto& [f, x, y] : pixels) {
      const glm::dvec3 got = level.at(Imf::CubeMapFace(f), x, y);
      const glm::dvec3 want = prism::reference::prefilterGGX(env, level.direction(Imf::CubeMapFace(f), x, y), roughness[l]);
      const double e = glm::length(got - want) / std::max(glm::length(want), 1e-12);
      sum += e * e;
      worst = std::max(worst, e);
    }
    const double rmse = std::sqrt(sum / double(pixels.size()));
    const double alpha = double(roughness[l]) * roughness[l];
    std::printf("level %zu (%d x %d, alpha %.3f): relative RMSE %.4f %%, worst %.4f %% over %zu pixels\n", l, n, n, alpha,
                100.0 * rmse, 100.0 * worst, pixels.size());
    if (alpha >= 0.05) EXPECT_LE(rmse, 0.01) << "level " << l;
  }
}

}  // namespace

// Bake's default on three real HDRs: the park's 69 000 sun, the studio's soft boxes (larger than
// any bright list: the importance default was 4.5 % off at level 2 there), Kerner's room.
class BakeAccuracy : public ::testing::TestWithParam<const char*> {};
INSTANTIATE_TEST_SUITE_P(Environments, BakeAccuracy,
                         ::testing::Values("rooitou_park_1k.hdr", "studio_small_03_1k.hdr", "kerner_latlong_1k.exr"),
                         [](const auto& info) { return std::string(info.param).substr(0, std::string(info.param).find('_')); });

TEST_P(BakeAccuracy, FileHoldsTheGgxIntegralAtItsOwnPixels) {
  const fs::path dir = fs::temp_directory_path() / ("prism_bake_accuracy_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  prism::BakeOptions options;
  options.env = prism::assetDirectory() / "env" / GetParam();
  options.out = dir / "f.exr";
  options.size = 128;
  options.validate = true;
  prism::runBake(options);

  std::vector<float> roughness, sh;
  const std::vector<FileLevel> levels = readLevels(options.out, roughness, sh);
  ASSERT_EQ(levels.size(), 8u);
  ASSERT_EQ(roughness.size(), 8u);
  const prism::reference::Environment env = prism::reference::fromLatLong(prism::readImage(options.env));

  std::mt19937 rng(17);
  expectLevelsMatch(levels, roughness, env, rng);

  // The irradianceSH attribute: 9 rgb coefficients of E(n) against the lat-long's own projection
  // (within 1 % of the DC term), and E(n) from them against the exact irradiance integral.
  ASSERT_EQ(sh.size(), 27u);
  const prism::reference::SH9 want = prism::reference::irradianceSH9(prism::reference::projectRadianceSH9(env));
  prism::reference::SH9 got;
  for (int k = 0; k < 9; ++k) got[k] = glm::dvec3(sh[3 * k], sh[3 * k + 1], sh[3 * k + 2]);
  for (int k = 0; k < 9; ++k)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[k][c], want[k][c], 0.01 * want[0][c]) << "coefficient " << k << " channel " << c;
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  double shVsProjection = 0.0, shVsIntegral = 0.0, projectionVsIntegral = 0.0;
  const int directions = 64;
  for (int k = 0; k < directions; ++k) {
    glm::dvec3 nrm(u(rng), u(rng), u(rng));
    nrm = glm::normalize(nrm);
    const glm::dvec3 exact = prism::reference::irradiance(env, nrm);
    const double scale = glm::length(exact);
    shVsProjection += std::pow(glm::length(prism::reference::evalSH9(got, nrm) - prism::reference::evalSH9(want, nrm)) / scale, 2);
    shVsIntegral += std::pow(glm::length(prism::reference::evalSH9(got, nrm) - exact) / scale, 2);
    projectionVsIntegral += std::pow(glm::length(prism::reference::evalSH9(want, nrm) - exact) / scale, 2);
  }
  projectionVsIntegral = std::sqrt(projectionVsIntegral / directions);
  shVsProjection = std::sqrt(shVsProjection / directions);
  shVsIntegral = std::sqrt(shVsIntegral / directions);
  std::printf("irradianceSH: relative RMSE %.4f %% against the projection; against the irradiance integral %.4f %% "
              "(the exact projection: %.4f %%, nine coefficients' own truncation under a sun)\n",
              100.0 * shVsProjection, 100.0 * shVsIntegral, 100.0 * projectionVsIntegral);
  EXPECT_LE(shVsProjection, 0.01);
  EXPECT_LE(shVsIntegral, projectionVsIntegral + 0.01);  // no worse than nine coefficients can be
  fs::remove_all(dir);
}

TEST_F(GpuTest, DumpedProbeHoldsTheGgxIntegralAtItsOwnPixels) {
  // `prism capture --dump-probe` of the dynamic demo (the probe sees a 69 000 sun), each level of
  // the file at its own pixels against the GGX integral over every texel of the probe's radiance
  // cube (level 0, what the frame rendered; the same frame rendered again here), with its exact
  // solid angles.
  const fs::path dir = fs::temp_directory_path() / ("prism_dump_accuracy_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  prism::CaptureOptions options;
  options.scene.scene = prism::assetDirectory() / "scenes" / "dynamic.json";
  options.out = dir / "capture.png";
  options.dumpProbe = dir / "probe.exr";
  options.render.width = 64;
  options.render.height = 36;
  options.validate = true;
  prism::runCapture(options);

  const prism::Scene scene = prism::loadSceneInput(options.scene);
  prism::Renderer renderer(*ctx, scene, options.render);
  renderer.renderFrame(0.0, prism::TimingClock::Fenced);
  const prism::CubeImage radiance = prism::readbackCube(*ctx, *runner, renderer.probe().cube(), prism::ProbePass::kReadyState, 0);
  const prism::reference::Environment env = prism::reference::fromCube(radiance);

  std::vector<float> roughness, sh;
  const std::vector<FileLevel> levels = readLevels(options.dumpProbe, roughness, sh);
  ASSERT_EQ(levels.size(), 8u);
  ASSERT_EQ(roughness.size(), 8u);
  std::mt19937 rng(23);
  expectLevelsMatch(levels, roughness, env, rng);
  fs::remove_all(dir);
}
