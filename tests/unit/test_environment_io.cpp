// The distant environment from files: lat-long resampling, non-finite texels, shape errors.
#include <gtest/gtest.h>

#include <cmath>

#include "cube_map.h"
#include "io/environment_io.h"
#include "reference/prefilter_reference.h"
#include "base/error.h"

namespace fs = std::filesystem;

namespace {

struct TempDir {
  fs::path path = fs::temp_directory_path() / ("prism_envio_" + std::to_string(::getpid()) + "_" +
                                               ::testing::UnitTest::GetInstance()->current_test_info()->name());
  TempDir() { fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
};

prism::ImageData latLong(uint32_t w, uint32_t h, float value) {
  prism::ImageData img;
  img.width = w;
  img.height = h;
  img.pixels.assign(size_t(w) * h * 4, value);
  return img;
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const prism::Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(EnvironmentIo, LatLongBecomesACubeOfAQuarterItsWidth) {
  TempDir dir;
  prism::writeImage(dir.path / "c.exr", latLong(256, 128, 0.5f));
  prism::EnvironmentCube env = prism::loadEnvironmentFile(dir.path / "c.exr");
  EXPECT_EQ(env.cube.size, 64u);
  for (const auto& face : env.cube.faces)
    for (size_t i = 0; i < face.pixels.size(); ++i) ASSERT_NEAR(face.pixels[i], i % 4 == 3 ? 1.0f : 0.5f, 1e-6f);
}

TEST(EnvironmentIo, MeanRadianceSurvivesTheResampling) {
  // A smooth lat-long L = 1 + 0.5 y: the cube's solid-angle weighted mean stays 1 (to 0.2 %).
  TempDir dir;
  prism::ImageData img = latLong(256, 128, 0.0f);
  for (uint32_t y = 0; y < 128; ++y)
    for (uint32_t x = 0; x < 256; ++x) {
      glm::vec3 d = prism::gpu::latLongDirection(glm::vec2((x + 0.5f) / 256.0f, (y + 0.5f) / 128.0f));
      for (int c = 0; c < 3; ++c) img.at(x, y, c) = 1.0f + 0.5f * d.y;
    }
  prism::writeImage(dir.path / "g.exr", img);
  glm::dvec3 mean = prism::reference::meanRadiance(prism::loadEnvironmentFile(dir.path / "g.exr").cube);
  EXPECT_NEAR(mean.r, 1.0, 2e-3);
}

TEST(EnvironmentIo, NonFiniteAndNegativeTexelsAreZeroedAndCounted) {
  TempDir dir;
  prism::ImageData img = latLong(64, 32, 1.0f);
  img.at(3, 4, 0) = std::nanf("");
  img.at(10, 20, 1) = INFINITY;
  img.at(11, 20, 2) = -INFINITY;
  img.at(30, 10, 0) = -2.0f;
  prism::writeImage(dir.path / "bad.exr", img);
  prism::EnvironmentCube env = prism::loadEnvironmentFile(dir.path / "bad.exr");
  EXPECT_EQ(env.nonFinite, 3u);
  for (const auto& face : env.cube.faces)
    for (float v : face.pixels) {
      ASSERT_TRUE(std::isfinite(v));
      ASSERT_GE(v, 0.0f);
    }
}

TEST(EnvironmentIo, WrongShapesAreErrorsNamingTheFile) {
  TempDir dir;
  prism::writeImage(dir.path / "square.exr", latLong(32, 32, 1.0f));
  EXPECT_NE(errorOf([&] { prism::loadEnvironmentFile(dir.path / "square.exr"); }).find("square.exr: a lat-long environment must be twice as wide as high"),
            std::string::npos);
  std::array<fs::path, 6> faces;
  for (int f = 0; f < 6; ++f) {
    static const char* names[] = {"f0.exr", "f1.exr", "f2.exr", "f3.exr", "f4.exr", "f5.exr"};
    faces[f] = dir.path / names[f];
    prism::writeImage(faces[f], latLong(f == 4 ? 16 : 8, 8, 1.0f));
  }
  EXPECT_NE(errorOf([&] { prism::loadEnvironmentFaces(faces); }).find("f4.exr: a cube face must be square"), std::string::npos);
  prism::writeImage(faces[4], latLong(16, 16, 1.0f));
  EXPECT_NE(errorOf([&] { prism::loadEnvironmentFaces(faces); }).find("f4.exr: all six faces must have the same size"),
            std::string::npos);
  EXPECT_NE(errorOf([&] { prism::loadEnvironmentFile(dir.path / "missing.hdr"); }).find("missing.hdr"), std::string::npos);
}
