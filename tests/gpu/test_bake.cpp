// prism bake end to end through the engine: a lat-long environment whose texels encode their own
// direction is baked, and the written file is read back with OpenEXR's own functions (not the
// engine's reader): every pixel must hold the direction Imf::CubeMap::direction gives it.
#include <ImfEnvmap.h>
#include <ImfEnvmapAttribute.h>
#include <ImfFloatVectorAttribute.h>
#include <ImfHeader.h>
#include <ImfStandardAttributes.h>
#include <ImfRgbaFile.h>
#include <ImfTiledRgbaFile.h>

#include <cmath>

#include "cube_map.h"
#include "tools/bake.h"
#include "gpu/gpu_test.h"
#include "io/image_io.h"

namespace fs = std::filesystem;

namespace {

glm::vec3 encode(glm::vec3 d) { return 0.5f * glm::normalize(d) + 0.5f; }

fs::path tempDir() {
  fs::path dir = fs::temp_directory_path() / ("prism_bake_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

}  // namespace

TEST(Bake, FileFollowsOpenExrCubeOrientation) {
  fs::path dir = tempDir();
  // 256 x 128 lat-long, pixel centres at ((x, y) + 1/2) / (W, H) (the engine's convention).
  prism::ImageData ll;
  ll.width = 256;
  ll.height = 128;
  ll.pixels.resize(size_t(ll.width) * ll.height * 4);
  for (uint32_t y = 0; y < ll.height; ++y)
    for (uint32_t x = 0; x < ll.width; ++x) {
      glm::vec3 c = encode(prism::gpu::latLongDirection(glm::vec2((x + 0.5f) / ll.width, (y + 0.5f) / ll.height)));
      for (int k = 0; k < 3; ++k) ll.at(x, y, k) = c[k];
      ll.at(x, y, 3) = 1.0f;
    }
  prism::writeImage(dir / "dirs.exr", ll);

  prism::BakeOptions options;
  options.env = dir / "dirs.exr";
  options.out = dir / "baked.exr";
  options.size = 16;
  options.validate = true;
  prism::BakeReport report = prism::runBake(options);
  EXPECT_EQ(report.roughness.size(), 5u);

  Imf::TiledRgbaInputFile file((dir / "baked.exr").string().c_str());
  const Imf::Header& h = file.header();
  ASSERT_TRUE(Imf::hasEnvmap(h));
  EXPECT_EQ(Imf::envmap(h), Imf::ENVMAP_CUBE);
  const auto* roughness = h.findTypedAttribute<Imf::FloatVectorAttribute>("roughness");
  const auto* sh = h.findTypedAttribute<Imf::FloatVectorAttribute>("irradianceSH");
  ASSERT_TRUE(roughness && sh);
  EXPECT_EQ(roughness->value().size(), 5u);
  EXPECT_FLOAT_EQ(roughness->value()[4], 1.0f);
  EXPECT_EQ(sh->value().size(), 27u);

  ASSERT_TRUE(file.isValidLevel(0, 0));
  Imath::Box2i dw = file.dataWindowForLevel(0, 0);
  const int w = dw.max.x - dw.min.x + 1, hgt = dw.max.y - dw.min.y + 1;
  ASSERT_EQ(w, 16);
  ASSERT_EQ(hgt, 96);
  std::vector<Imf::Rgba> px(size_t(w) * hgt);
  file.setFrameBuffer(px.data() - dw.min.x - size_t(dw.min.y) * w, 1, w);
  file.readTiles(0, file.numXTiles(0) - 1, 0, file.numYTiles(0) - 1, 0, 0);

  // Tolerance 0.02 on values in [0, 1] (measured 0.007; a direction error of ~2.3 deg, under half a 16-texel face's
  // 5.6 deg texel): the chain resamples three times (lat-long to the environment cube, its mips to
  // the mirror level, that to OpenEXR's edge-aligned pixels). A mirrored or rotated face is off by
  // up to 1.
  double worst = 0.0;
  for (int f = 0; f < 6; ++f)
    for (int py = 0; py < w; ++py)
      for (int pxl = 0; pxl < w; ++pxl) {
        Imf::CubeMapFace face = Imf::CubeMapFace(f);
        Imath::V2f pos{float(pxl), float(py)};
        Imath::V3f d = Imf::CubeMap::direction(face, dw, pos);
        Imath::V2f pixel = Imf::CubeMap::pixelPosition(face, dw, pos);
        const Imf::Rgba& p = px[size_t(pixel.y - dw.min.y) * w + size_t(pixel.x - dw.min.x)];
        glm::vec3 want = encode(glm::vec3(d.x, d.y, d.z));
        glm::vec3 got(float(p.r), float(p.g), float(p.b));
        worst = std::max(worst, double(glm::length(got - want)));
      }
  EXPECT_LT(worst, 0.02);
  std::printf("  largest direction-code error over the cube: %.4f\n", worst);
  fs::remove_all(dir);
}

namespace {

// Level 0 of an OpenEXR file as rgb floats (row-major), read with OpenEXR itself.
std::vector<glm::vec3> readRaw(const fs::path& path, int& w, int& h) {
  Imf::RgbaInputFile in(path.string().c_str());
  Imath::Box2i dw = in.dataWindow();
  w = dw.max.x - dw.min.x + 1;
  h = dw.max.y - dw.min.y + 1;
  std::vector<Imf::Rgba> px(size_t(w) * h);
  in.setFrameBuffer(px.data() - dw.min.x - size_t(dw.min.y) * w, 1, w);
  in.readPixels(dw.min.y, dw.max.y);
  std::vector<glm::vec3> out;
  for (const auto& p : px) out.emplace_back(float(p.r), float(p.g), float(p.b));
  return out;
}

// Normalized cross-correlation of two equally sized images (all channels).
double ncc(const std::vector<glm::vec3>& a, const std::vector<glm::vec3>& b) {
  double ma = 0, mb = 0;
  for (size_t i = 0; i < a.size(); ++i) ma += a[i].r + a[i].g + a[i].b, mb += b[i].r + b[i].g + b[i].b;
  ma /= 3.0 * a.size(), mb /= 3.0 * b.size();
  double ab = 0, aa = 0, bb = 0;
  for (size_t i = 0; i < a.size(); ++i)
    for (int c = 0; c < 3; ++c) {
      double x = a[i][c] - ma, y = b[i][c] - mb;
      ab += x * y, aa += x * x, bb += y * y;
    }
  return ab / std::sqrt(aa * bb);
}

}  // namespace

TEST(Bake, OpenExrOrientationLatLongBakesToOpenExrOrientationCube) {
  // OpenEXR's orientation test maps (reduced, tests/data): baking the lat-long must give the cube
  // map OpenEXR made of the same scene, pixel for pixel in OpenEXR's own layout, read back with
  // OpenEXR. Threshold: NCC > 0.9 (measured 0.937; the maps are sharp labels resampled three
  // times), and every face mirrored or the whole file flipped scores at least 0.1 lower.
  fs::path dir = tempDir();
  prism::BakeOptions options;
  options.env = fs::path(PRISM_TEST_DATA) / "orientation_latlong_128x64.exr";
  options.out = dir / "orientation.exr";
  options.size = 32;
  options.levels = 1;
  options.validate = true;
  prism::runBake(options);
  int w = 0, h = 0, w2 = 0, h2 = 0;
  std::vector<glm::vec3> baked = readRaw(options.out, w, h);
  std::vector<glm::vec3> expected = readRaw(fs::path(PRISM_TEST_DATA) / "orientation_cube_32.exr", w2, h2);
  ASSERT_EQ(w, w2);
  ASSERT_EQ(h, h2);
  double score = ncc(baked, expected);
  std::vector<glm::vec3> mirrored(baked.size()), flipped(baked.size());
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      mirrored[size_t(y) * w + x] = baked[size_t(y) * w + (w - 1 - x)];
      int face = y / w, row = y % w;
      flipped[size_t(y) * w + x] = baked[size_t(face * w + (w - 1 - row)) * w + x];
    }
  std::printf("  NCC with OpenEXR's own cube: %.3f (faces mirrored: %.3f, flipped: %.3f)\n", score, ncc(mirrored, expected),
              ncc(flipped, expected));
  EXPECT_GT(score, 0.9);
  EXPECT_LT(ncc(mirrored, expected), score - 0.1);
  EXPECT_LT(ncc(flipped, expected), score - 0.1);
  fs::remove_all(dir);
}
