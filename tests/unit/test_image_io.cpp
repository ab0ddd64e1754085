// Image files: PNG and EXR round trips, clear errors, and no partial output on failure.
#include <gtest/gtest.h>

#include <fstream>

#include <glm/gtc/packing.hpp>

#include "io/image_io.h"
#include "base/error.h"

namespace fs = std::filesystem;

namespace {

prism::ImageData gradient(uint32_t w, uint32_t h) {
  prism::ImageData img;
  img.width = w;
  img.height = h;
  img.pixels.resize(size_t(w) * h * 4);
  for (uint32_t y = 0; y < h; ++y)
    for (uint32_t x = 0; x < w; ++x) {
      img.at(x, y, 0) = float(x) / (w - 1);
      img.at(x, y, 1) = float(y) / (h - 1);
      img.at(x, y, 2) = 0.5f;
      img.at(x, y, 3) = 1.0f;
    }
  return img;
}

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("prism_io_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                                        "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  size_t count() const { return size_t(std::distance(fs::directory_iterator(path), fs::directory_iterator())); }
};

}  // namespace

TEST(ImageIo, PngRoundTripIsExactAt8Bits) {
  TempDir dir;
  prism::ImageData img = gradient(37, 11);
  prism::writeImage(dir.path / "a.png", img);
  prism::ImageData back = prism::readImage(dir.path / "a.png");
  ASSERT_EQ(back.width, 37u);
  ASSERT_EQ(back.height, 11u);
  for (size_t i = 0; i < img.pixels.size(); ++i)
    EXPECT_EQ(std::lround(back.pixels[i] * 255.0f), std::lround(img.pixels[i] * 255.0f)) << i;
  EXPECT_EQ(dir.count(), 1u);  // no temporary left behind
}

TEST(ImageIo, PngAlphaIsStraightBothWays) {
  // PNG's alpha is unassociated (and glTF reads base colour and alpha apart): a texel (0.8, 0.4,
  // 0.2) at alpha 0.25 must be written and read back as those 8-bit values, neither divided by
  // alpha on the way out nor multiplied by it on the way in (OpenImageIO's defaults).
  TempDir dir;
  prism::ImageData img = gradient(4, 4);
  for (uint32_t y = 0; y < 4; ++y)
    for (uint32_t x = 0; x < 4; ++x) {
      img.at(x, y, 0) = 204 / 255.0f;
      img.at(x, y, 1) = 102 / 255.0f;
      img.at(x, y, 2) = 51 / 255.0f;
      img.at(x, y, 3) = 64 / 255.0f;
    }
  prism::writeImage(dir.path / "alpha.png", img);
  const prism::ImageData back = prism::readImage(dir.path / "alpha.png");
  for (size_t i = 0; i < img.pixels.size(); ++i)
    EXPECT_EQ(std::lround(back.pixels[i] * 255.0f), std::lround(img.pixels[i] * 255.0f)) << i;
}

TEST(ImageIo, ExrRoundTripKeepsHalfPrecisionAndHdr) {
  TempDir dir;
  prism::ImageData img = gradient(16, 8);
  img.at(3, 2, 0) = 60000.0f;  // HDR survives
  img.at(4, 2, 1) = 1e-3f;
  prism::writeImage(dir.path / "a.exr", img);
  prism::ImageData back = prism::readImage(dir.path / "a.exr");
  ASSERT_EQ(back.width, 16u);
  for (size_t i = 0; i < img.pixels.size(); ++i)
    EXPECT_EQ(back.pixels[i], glm::unpackHalf1x16(glm::packHalf1x16(img.pixels[i]))) << i;
}

TEST(ImageIo, OrientationTopRowFirst) {
  TempDir dir;
  prism::ImageData img = gradient(4, 4);
  prism::writeImage(dir.path / "o.exr", img);
  prism::ImageData back = prism::readImage(dir.path / "o.exr");
  EXPECT_EQ(back.at(0, 0, 1), 0.0f);  // row 0 is the top row in memory and in the file
  EXPECT_EQ(back.at(0, 3, 1), 1.0f);
}

TEST(ImageIo, UnsupportedExtensionIsAnError) {
  TempDir dir;
  EXPECT_THROW(prism::writeImage(dir.path / "a.bmpx", gradient(2, 2)), prism::Error);
  EXPECT_EQ(dir.count(), 0u);
}

TEST(ImageIo, MissingDirectoryIsAnErrorAndWritesNothing) {
  TempDir dir;
  try {
    prism::writeImage(dir.path / "nope" / "a.png", gradient(2, 2));
    FAIL();
  } catch (const prism::Error& e) {
    EXPECT_NE(std::string(e.what()).find("does not exist"), std::string::npos) << e.what();
  }
  EXPECT_EQ(dir.count(), 0u);
}

TEST(ImageIo, FailedWriteLeavesNoPartialFile) {
  TempDir dir;
  fs::create_directories(dir.path / "taken.png");  // a directory where the file should go: rename fails
  EXPECT_THROW(prism::writeImage(dir.path / "taken.png", gradient(8, 8)), prism::Error);
  EXPECT_EQ(dir.count(), 1u);  // only the directory: the temporary was removed
  EXPECT_TRUE(fs::is_directory(dir.path / "taken.png"));
}

TEST(ImageIo, ExistingFileIsReplacedWhole) {
  TempDir dir;
  prism::writeImage(dir.path / "a.png", gradient(8, 8));
  prism::writeImage(dir.path / "a.png", gradient(4, 2));
  EXPECT_EQ(prism::readImage(dir.path / "a.png").width, 4u);
  EXPECT_EQ(dir.count(), 1u);
}

TEST(ImageIo, ReadErrorsNameTheFile) {
  TempDir dir;
  try {
    prism::readImage(dir.path / "missing.exr");
    FAIL();
  } catch (const prism::Error& e) {
    EXPECT_NE(std::string(e.what()).find("missing.exr: no such image file"), std::string::npos) << e.what();
  }
  std::ofstream(dir.path / "corrupt.exr") << "this is not an exr file";
  try {
    prism::readImage(dir.path / "corrupt.exr");
    FAIL();
  } catch (const prism::Error& e) {
    EXPECT_NE(std::string(e.what()).find("corrupt.exr"), std::string::npos) << e.what();
  }
}
