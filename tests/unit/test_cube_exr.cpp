// OpenEXR cube maps: the file's layout checked against OpenEXR's own CubeMap functions (read back
// with OpenImageIO, not with readCubeExr), round trips, header attributes, the shipped orientation
// test maps, and clear errors with no partial output.
#include <gtest/gtest.h>

#include <OpenImageIO/imageio.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>
#include <random>

// The test target does not get OpenEXR's include directories (prism::engine links it privately)
// and Imf headers include <ImathBox.h> unqualified, so the two ImfEnvmap.h functions the test
// needs are declared here exactly as there; they link against OpenEXR itself.
#include <Imath/ImathBox.h>
#include <Imath/ImathVec.h>
#include <OpenEXR/ImfExport.h>
#include <OpenEXR/ImfNamespace.h>
OPENEXR_IMF_INTERNAL_NAMESPACE_HEADER_ENTER
enum CubeMapFace { CUBEFACE_POS_X, CUBEFACE_NEG_X, CUBEFACE_POS_Y, CUBEFACE_NEG_Y, CUBEFACE_POS_Z, CUBEFACE_NEG_Z };
namespace CubeMap {
IMF_EXPORT IMATH_NAMESPACE::V3f direction(CubeMapFace face, const IMATH_NAMESPACE::Box2i& dataWindow,
                                          const IMATH_NAMESPACE::V2f& positionInFace);
IMF_EXPORT IMATH_NAMESPACE::V2f pixelPosition(CubeMapFace face, const IMATH_NAMESPACE::Box2i& dataWindow,
                                              IMATH_NAMESPACE::V2f positionInFace);
}  // namespace CubeMap
OPENEXR_IMF_INTERNAL_NAMESPACE_HEADER_EXIT

#include "cube_map.h"
#include "io/cube_exr.h"
#include "io/image_io.h"
#include "base/error.h"

namespace fs = std::filesystem;
using glm::vec2;
using glm::vec3;
using glm::vec4;

namespace {

struct TempDir {
  fs::path path;
  TempDir() {
    const auto* test = ::testing::UnitTest::GetInstance();
    path = fs::temp_directory_path() / ("prism_cubeexr_" + std::to_string(test->random_seed()) + "_" +
                                        test->current_test_info()->name());
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
  size_t count() const { return size_t(std::distance(fs::directory_iterator(path), fs::directory_iterator())); }
};

vec3 centreDir(uint32_t face, uint32_t i, uint32_t j, uint32_t n) {
  return prism::gpu::cubeDirection(face, (vec2(float(i), float(j)) + 0.5f) / float(n));
}

// A cube whose texel at direction d holds fn(normalize(d)).
prism::CubeImage cubeOf(uint32_t n, const std::function<vec4(vec3)>& fn) {
  prism::CubeImage cube = prism::makeCube(n);
  for (uint32_t f = 0; f < 6; ++f)
    for (uint32_t j = 0; j < n; ++j)
      for (uint32_t i = 0; i < n; ++i) {
        vec4 v = fn(glm::normalize(centreDir(f, i, j, n)));
        for (uint32_t c = 0; c < 4; ++c) cube.faces[f].at(i, j, c) = v[c];
      }
  return cube;
}

prism::CubeMips mipsOf(uint32_t n, const std::function<vec4(vec3)>& fn) {
  prism::CubeMips mips;
  for (uint32_t s = n; s >= 1; s /= 2) mips.levels.push_back(cubeOf(s, fn));
  return mips;
}

vec4 directionRgb(vec3 u) { return vec4(u, 1.0f); }

vec4 smooth(vec3 u) {
  return vec4(glm::dot(u, vec3(0.8f, -0.3f, 0.5f)) + 1.0f, glm::dot(u, vec3(-0.2f, 0.9f, 0.4f)) + 2.0f,
              glm::dot(u, vec3(0.3f, 0.2f, -1.0f)) + 1.5f, 1.0f);
}

float angleBetween(vec3 a, vec3 b) { return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)); }

// One MIP level of a file as OpenImageIO reads it: raw pixels, no cube logic.
struct RawLevel {
  int w = 0, h = 0;
  std::vector<float> px;  // rgb
  vec3 at(int x, int y) const {
    const float* p = &px[(size_t(y) * w + x) * 3];
    return vec3(p[0], p[1], p[2]);
  }
};

RawLevel readRaw(const fs::path& path, int level) {
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) throw std::runtime_error("cannot open " + path.string());
  if (!in->seek_subimage(0, level)) throw std::runtime_error("no level " + std::to_string(level));
  RawLevel raw;
  raw.w = in->spec().width;
  raw.h = in->spec().height;
  raw.px.resize(size_t(raw.w) * raw.h * 3);
  if (!in->read_image(0, level, 0, 3, OIIO::TypeDesc::FLOAT, raw.px.data())) throw std::runtime_error(in->geterror());
  return raw;
}

// Every face pixel (f, x, y) of a level read raw, with where it lies in the image
// (CubeMap::pixelPosition) and OpenEXR's own unit direction for it (CubeMap::direction).
void forEachFilePixel(const RawLevel& raw, const std::function<void(int f, int x, int y, int px, int py, vec3 dir)>& fn) {
  const int s = raw.w;
  const Imath::Box2i dw(Imath::V2i(0, 0), Imath::V2i(raw.w - 1, raw.h - 1));
  for (int f = 0; f < 6; ++f)
    for (int y = 0; y < s; ++y)
      for (int x = 0; x < s; ++x) {
        auto face = Imf::CubeMapFace(f);
        Imath::V2f p = Imf::CubeMap::pixelPosition(face, dw, Imath::V2f(float(x), float(y)));
        Imath::V3f d = Imf::CubeMap::direction(face, dw, Imath::V2f(float(x), float(y)));
        fn(f, x, y, int(std::lround(p.x)), int(std::lround(p.y)), glm::normalize(vec3(d.x, d.y, d.z)));
      }
}

void expectErrorMentioning(const std::function<void()>& fn, const std::string& a, const std::string& b) {
  try {
    fn();
    ADD_FAILURE() << "no prism::Error";
  } catch (const prism::Error& e) {
    std::string what = e.what();
    EXPECT_NE(what.find(a), std::string::npos) << what;
    EXPECT_NE(what.find(b), std::string::npos) << what;
  }
}

// An EXR written by OpenImageIO with the given envmap (via OpenImageIO's "textureformat").
void writeOiioEnv(const fs::path& path, int w, int h, const char* textureformat) {
  auto out = OIIO::ImageOutput::create(path.string());
  ASSERT_TRUE(out);
  OIIO::ImageSpec spec(w, h, 3, OIIO::TypeDesc::HALF);
  spec.attribute("textureformat", textureformat);
  std::vector<float> px(size_t(w) * h * 3, 0.5f);
  ASSERT_TRUE(out->open(path.string(), spec));
  ASSERT_TRUE(out->write_image(OIIO::TypeDesc::FLOAT, px.data()));
  ASSERT_TRUE(out->close());
}

}  // namespace

// The key test: a cube holding its own directions is written, then every pixel of every cube level
// of the file, read raw by OpenImageIO, must hold OpenEXR's own CubeMap::direction for that pixel
// (found through CubeMap::pixelPosition). θ = (π/2)/s is a texel's angle. Inside a face the stored
// value is a bilinear blend of unit vectors, off in direction by second order (below θ²/8): 0.05 θ.
// A pixel on a face's border is sampled half from the neighbouring face, whose texel in the same row
// sits 1/(s−1) of the way further along the edge than the tap (as on the GPU, see sampleCube): that
// shifts it by up to ~0.14 θ near the corners (measured), so 0.2 θ there. A face mirrored, transposed
// or swapped is off by many θ; Vulkan's texel centres mistaken for OpenEXR's edge-to-edge pixels by
// ≈ 0.3 θ one pixel inside the border.
TEST(CubeExr, OrientationMatchesOpenExrCubeMapDirection) {
  TempDir dir;
  const uint32_t n = 16;
  fs::path file = dir.path / "dirs.exr";
  prism::writeCubeExr(file, mipsOf(n, directionRgb), {}, /*half=*/false);
  for (int level = 0; (n >> level) >= 1; ++level) {
    const int s = int(n >> level);
    RawLevel raw = readRaw(file, level);
    ASSERT_EQ(raw.w, s);
    ASSERT_EQ(raw.h, 6 * s);
    const float theta = float(PRISM_PI / 2) / float(s);
    std::vector<int> seen(size_t(raw.w) * raw.h, 0);
    float worstInside = 0.0f, worstBorder = 0.0f;
    forEachFilePixel(raw, [&](int f, int x, int y, int px, int py, vec3 dir) {
      ASSERT_TRUE(px >= 0 && px < raw.w && py >= 0 && py < raw.h);
      ++seen[size_t(py) * raw.w + px];
      float a = angleBetween(raw.at(px, py), dir);
      const bool border = x == 0 || y == 0 || x == s - 1 || y == s - 1;
      (border ? worstBorder : worstInside) = std::max(border ? worstBorder : worstInside, a);
      const float tol = (border ? 0.2f : 0.05f) * theta;
      EXPECT_LT(a, tol) << "level " << level << " face " << f << " at " << x << "," << y;
    });
    for (int k : seen) ASSERT_EQ(k, 1);  // every pixel belongs to exactly one face position
    RecordProperty("worst_inside_theta_level" + std::to_string(level), std::to_string(worstInside / theta));
    RecordProperty("worst_border_theta_level" + std::to_string(level), std::to_string(worstBorder / theta));
  }
}

// A cube computed on OpenEXR's grid (PRISM_GRID_EDGES: texel (i, j) at gridST, edge pixels on the
// cube's edges) goes into the file without resampling: every pixel of every level, read raw, holds
// exactly (to float rounding) the direction OpenEXR gives that pixel, at sizes 1 to 16, where a
// texel-centre cube holds it only to within 0.05-0.2 texel angles (the test above).
TEST(CubeExr, EdgeGridCubeIsWrittenPixelForPixel) {
  TempDir dir;
  const uint32_t n = 16;
  prism::CubeMips mips;
  mips.grid = PRISM_GRID_EDGES;
  for (uint32_t s = n; s >= 1; s /= 2) {
    prism::CubeImage cube = prism::makeCube(s);
    for (uint32_t f = 0; f < 6; ++f)
      for (uint32_t j = 0; j < s; ++j)
        for (uint32_t i = 0; i < s; ++i) {
          const vec3 d = glm::normalize(prism::gpu::cubeDirection(f, prism::gpu::gridST(glm::uvec2(i, j), s, PRISM_GRID_EDGES)));
          for (uint32_t c = 0; c < 3; ++c) cube.faces[f].at(i, j, c) = d[c];
          cube.faces[f].at(i, j, 3) = 1.0f;
        }
    mips.levels.push_back(cube);
  }
  fs::path file = dir.path / "edges.exr";
  prism::writeCubeExr(file, mips, {}, /*half=*/false);
  for (int level = 0; (n >> level) >= 1; ++level) {
    const int s = int(n >> level);
    RawLevel raw = readRaw(file, level);
    ASSERT_EQ(raw.w, s);
    forEachFilePixel(raw, [&](int f, int x, int y, int px, int py, vec3 want) {
      EXPECT_LT(glm::length(raw.at(px, py) - want), 1e-5f) << "level " << level << " face " << f << " at " << x << "," << y;
    });
  }
}

TEST(CubeExr, FileIsATiledMipmappedCubeEnvmap) {
  TempDir dir;
  for (bool half : {true, false}) {
    fs::path file = dir.path / (half ? "h.exr" : "f.exr");
    prism::writeCubeExr(file, mipsOf(8, smooth), {}, half);
    auto in = OIIO::ImageInput::open(file.string());
    ASSERT_TRUE(in);
    const OIIO::ImageSpec& spec = in->spec();
    EXPECT_EQ(spec.width, 8);
    EXPECT_EQ(spec.height, 48);
    EXPECT_EQ(spec.nchannels, 3);
    EXPECT_EQ(spec.channel_name(0), "R");
    EXPECT_EQ(spec.channel_name(1), "G");
    EXPECT_EQ(spec.channel_name(2), "B");
    EXPECT_EQ(spec.format, half ? OIIO::TypeDesc::HALF : OIIO::TypeDesc::FLOAT);
    EXPECT_GT(spec.tile_width, 0);
    EXPECT_EQ(spec.get_string_attribute("textureformat"), "CubeFace Environment");  // envmap = ENVMAP_CUBE
    // The whole ROUND_DOWN chain of 8 x 48: floor(log2 48) + 1 = 6 levels.
    const int want[6][2] = {{8, 48}, {4, 24}, {2, 12}, {1, 6}, {1, 3}, {1, 1}};
    int levels = 0;
    while (in->seek_subimage(0, levels)) {
      ASSERT_LT(levels, 6);
      EXPECT_EQ(in->spec().width, want[levels][0]);
      EXPECT_EQ(in->spec().height, want[levels][1]);
      ++levels;
    }
    EXPECT_EQ(levels, 6);
  }
}

// write -> read of f = dot(normalize(d), a) + b (|a| <= 1.05, values in [0, 3]) resamples twice,
// Vulkan texels -> OpenEXR pixels -> Vulkan texels, each bilinearly. Inside a face a pass errs by at
// most h²/8 · max|f''| with h = 2/s the texel spacing on the face plane and f'' <= ~4 there: 0.5/s²,
// 3.2/s² allowing for the two passes and the larger curvature near corners. The write pass also has
// seam taps (sampleCube), each up to 1/(s−1) off along the edge with weight 1/2 and |∂f| <= ~0.6 on
// the plane: 0.3/s. (Measured: about 0.12/s.) Half adds up to 2^-11 relative on values <= 3 (1.5e-3).
// A half-texel misregistration at s = 64 would err by ~0.01, above the 0.0055 allowed there.
TEST(CubeExr, RoundTripReproducesSmoothFunction) {
  TempDir dir;
  for (bool half : {false, true}) {
    fs::path file = dir.path / "smooth.exr";
    prism::CubeMips mips = mipsOf(64, smooth);
    prism::writeCubeExr(file, mips, {}, half);
    prism::CubeExr back = prism::readCubeExr(file);
    ASSERT_EQ(back.mips.levels.size(), mips.levels.size());
    for (size_t l = 0; l < mips.levels.size(); ++l) {
      const prism::CubeImage& a = mips.levels[l];
      const prism::CubeImage& b = back.mips.levels[l];
      ASSERT_EQ(b.size, a.size);
      const float s = float(a.size);
      const float tol = 0.3f / s + 3.2f / (s * s) + (half ? 1.5e-3f : 0.0f);
      float worst = 0.0f;
      for (int f = 0; f < 6; ++f) {
        ASSERT_EQ(b.faces[f].pixels.size(), a.faces[f].pixels.size());
        for (size_t k = 0; k < a.faces[f].pixels.size(); ++k)
          worst = std::max(worst, std::abs(a.faces[f].pixels[k] - b.faces[f].pixels[k]));
      }
      EXPECT_LT(worst, tol) << "half " << half << " level " << l;
      RecordProperty("worst_over_tol_half" + std::to_string(half) + "_level" + std::to_string(l),
                     std::to_string(worst / tol));
    }
  }
}

// A constant survives everything exactly (in float): both resamplings, the cube levels the writer
// completes with 2 x 2 boxes, and the non-cube tail of the file (1 x 3, 1 x 1); down to N = 1.
TEST(CubeExr, PartialChainIsCompletedAndReadBackAsGiven) {
  TempDir dir;
  const vec4 c(0.25f, 0.5f, 4.0f, 1.0f);
  auto constant = [&](vec3) { return c; };
  for (uint32_t n : {1u, 2u, 8u}) {
    fs::path file = dir.path / ("const" + std::to_string(n) + ".exr");
    prism::CubeMips mips;
    mips.levels.push_back(cubeOf(n, constant));
    if (n > 1) mips.levels.push_back(cubeOf(n / 2, constant));
    prism::writeCubeExr(file, mips, {}, /*half=*/false);
    const int fileLevels = int(std::floor(std::log2(6.0 * n))) + 1;
    for (int level = 0; level < fileLevels; ++level) {
      RawLevel raw = readRaw(file, level);
      EXPECT_EQ(raw.h, std::max(1, int(6 * n) >> level));
      for (size_t k = 0; k < raw.px.size(); ++k) EXPECT_EQ(raw.px[k], c[int(k % 3)]) << "n " << n << " level " << level;
    }
    EXPECT_THROW(readRaw(file, fileLevels), std::runtime_error);  // no more levels than that
    prism::CubeExr back = prism::readCubeExr(file);
    ASSERT_EQ(back.mips.levels.size(), mips.levels.size());  // what was given ("prismCubeLevels"), not the filler
    for (size_t l = 0; l < back.mips.levels.size(); ++l) {
      EXPECT_EQ(back.mips.levels[l].size, mips.levels[l].size);
      for (const prism::ImageData& face : back.mips.levels[l].faces)
        for (size_t k = 0; k < face.pixels.size(); ++k) EXPECT_EQ(face.pixels[k], c[int(k % 4)]);
    }
  }
}

TEST(CubeExr, HeaderAttributesRoundTrip) {
  TempDir dir;
  prism::CubeExrMeta meta;
  meta.roughness = {0.0f, 0.2f, 0.4f, 0.6f};
  for (int k = 0; k < 27; ++k) meta.irradianceSH.push_back(0.125f * float(k) - 1.0f / 3.0f);
  prism::CubeMips mips = mipsOf(8, smooth);
  ASSERT_EQ(mips.levels.size(), 4u);
  prism::writeCubeExr(dir.path / "m.exr", mips, meta);
  prism::CubeExr back = prism::readCubeExr(dir.path / "m.exr");
  EXPECT_EQ(back.meta.roughness, meta.roughness);  // floats, stored as floats: exact
  EXPECT_EQ(back.meta.irradianceSH, meta.irradianceSH);
  {  // as others see them: OpenImageIO reads FloatVectorAttributes as float arrays
    auto in = OIIO::ImageInput::open((dir.path / "m.exr").string());
    ASSERT_TRUE(in);
    for (const auto& [name, want] : {std::pair{"roughness", meta.roughness}, {"irradianceSH", meta.irradianceSH}}) {
      const OIIO::ParamValue* a = in->spec().find_attribute(name);
      ASSERT_NE(a, nullptr) << name;
      ASSERT_EQ(a->type(), OIIO::TypeDesc(OIIO::TypeDesc::FLOAT, int(want.size()))) << name;
      const float* v = static_cast<const float*>(a->data());
      EXPECT_EQ(std::vector<float>(v, v + want.size()), want) << name;
    }
  }

  prism::writeCubeExr(dir.path / "none.exr", mips, {});  // both left out when empty
  prism::CubeExr none = prism::readCubeExr(dir.path / "none.exr");
  EXPECT_TRUE(none.meta.roughness.empty());
  EXPECT_TRUE(none.meta.irradianceSH.empty());
  auto in = OIIO::ImageInput::open((dir.path / "none.exr").string());
  ASSERT_TRUE(in);
  EXPECT_EQ(in->spec().find_attribute("roughness"), nullptr);
  EXPECT_EQ(in->spec().find_attribute("irradianceSH"), nullptr);
}

// OpenEXR's own test images (tests/data/README.md): a cube map and a lat-long map of the same scene
// (text and thin lines), both made by OpenEXR's tools. The cube is read with readCubeExr, the
// lat-long with readImage and sampled along latLongUV, and the two are compared over 24576
// directions by normalized cross-correlation (NCC) of rgb: 1 for identical images up to gain/offset.
// The lat-long is sampled as ImfEnvmap.h places its pixels (the first and last columns at u = 0 and 1,
// position u·(W−1)); the engine's GPU sampler puts texel centres at (x + ½)/W instead, which matches
// these files measurably worse (checked below, as a record of that half-pixel difference).
TEST(CubeExr, ShippedOrientationCubeAgreesWithLatLong) {
  prism::CubeExr file = prism::readCubeExr(PRISM_TEST_DATA "/orientation_cube_32.exr");
  ASSERT_EQ(file.mips.levels.size(), 1u);  // a scanline file: level 0 only
  const prism::CubeImage& cube = file.mips.levels[0];
  ASSERT_EQ(cube.size, 32u);
  EXPECT_TRUE(file.meta.roughness.empty());
  const prism::ImageData ll = prism::readImage(PRISM_TEST_DATA "/orientation_latlong_128x64.exr");
  ASSERT_EQ(ll.width, 128u);
  ASSERT_EQ(ll.height, 64u);
  const int w = int(ll.width), h = int(ll.height);
  auto latLong = [&](vec3 d, bool edgePixels) {
    vec2 uv = prism::gpu::latLongUV(d);
    vec2 p = edgePixels ? uv * vec2(float(w - 1), float(h - 1)) : uv * vec2(float(w), float(h)) - 0.5f;
    vec2 p0 = glm::floor(p), t = p - p0;
    auto px = [&](int x, int y) {
      x = ((x % w) + w) % w;
      y = std::clamp(y, 0, h - 1);
      const float* q = &ll.pixels[(size_t(y) * ll.width + size_t(x)) * ll.channels];
      return vec3(q[0], q[1], q[2]);
    };
    int x = int(p0.x), y = int(p0.y);
    return glm::mix(glm::mix(px(x, y), px(x + 1, y), t.x), glm::mix(px(x, y + 1), px(x + 1, y + 1), t.x), t.y);
  };
  auto ncc = [&](const std::function<vec3(vec3)>& warp, bool edgePixels = true) {
    double sa = 0, sb = 0, saa = 0, sbb = 0, sab = 0;
    int count = 0;
    for (uint32_t f = 0; f < 6; ++f)
      for (uint32_t j = 0; j < 64; ++j)
        for (uint32_t i = 0; i < 64; ++i) {
          vec3 d = centreDir(f, i, j, 64);
          vec3 a = vec3(prism::sampleCube(cube, warp(d))), b = latLong(d, edgePixels);
          for (int c = 0; c < 3; ++c, ++count) {
            sa += a[c], sb += b[c];
            saa += a[c] * a[c], sbb += b[c] * b[c], sab += a[c] * b[c];
          }
        }
    double ma = sa / count, mb = sb / count;
    return (sab / count - ma * mb) / std::sqrt((saa / count - ma * ma) * (sbb / count - mb * mb));
  };
  auto rotate = [](int axis, float degrees) {
    return [=](vec3 d) {
      float c = std::cos(glm::radians(degrees)), s = std::sin(glm::radians(degrees));
      int a = (axis + 1) % 3, b = (axis + 2) % 3;
      vec3 r = d;
      r[a] = c * d[a] - s * d[b];
      r[b] = s * d[a] + c * d[b];
      return r;
    };
  };
  // Every face plane scaled by k about its centre: 31/32 or 32/31 is what mistaking OpenEXR's
  // edge-to-edge pixels for Vulkan's texel centres (or the reverse) would do.
  auto scaleFaces = [](float k) {
    return [=](vec3 d) {
      uint32_t f = prism::gpu::cubeFace(d);
      return prism::gpu::cubeDirection(f, 0.5f + (prism::gpu::cubeFaceST(d, f) - 0.5f) * k);
    };
  };
  auto identity = [](vec3 d) { return d; };
  const double right = ncc(identity);
  RecordProperty("ncc", std::to_string(right));
  EXPECT_GT(right, 0.9);  // measured 0.925; the cube is 32 texels, the lat-long 128, both blurred

  // Plausible orientation mistakes all match clearly worse (measured: the best of them, mirror x,
  // 0.83: the scene repeats its text on every side).
  const std::vector<std::pair<const char*, std::function<vec3(vec3)>>> wrong = {
      {"mirror x", [](vec3 d) { return vec3(-d.x, d.y, d.z); }},
      {"mirror y", [](vec3 d) { return vec3(d.x, -d.y, d.z); }},
      {"mirror z", [](vec3 d) { return vec3(d.x, d.y, -d.z); }},
      {"turn about x", rotate(0, 90.0f)}, {"turn about y", rotate(1, 90.0f)}, {"turn about z", rotate(2, 90.0f)},
      {"half turn about y", rotate(1, 180.0f)},
  };
  for (const auto& [name, warp] : wrong) {
    double bad = ncc(warp);
    RecordProperty(std::string("ncc_") + name, std::to_string(bad));
    EXPECT_LT(bad, right - 0.05) << name;
  }

  // Registration: turning by ±1.4° (half a texel of the cube) about any axis lowers the match on
  // both sides, and the parabola through the three values peaks within 0.35° (1/8 texel) of zero.
  const float step = 1.40625f;
  for (int axis = 0; axis < 3; ++axis) {
    double minus = ncc(rotate(axis, -step)), plus = ncc(rotate(axis, step));
    EXPECT_LT(minus, right) << "axis " << axis;
    EXPECT_LT(plus, right) << "axis " << axis;
    double peak = 0.5 * step * (minus - plus) / (minus + plus - 2.0 * right);
    RecordProperty("peak_degrees_axis" + std::to_string(axis), std::to_string(peak));
    EXPECT_LT(std::abs(peak), 0.35) << "axis " << axis;
  }
  // Scale: the peak is within a quarter texel (at the face's edge) of 1, and the wrong pixel
  // convention is clearly worse.
  const float ds = 0.5f / 32.0f;
  double smaller = ncc(scaleFaces(1.0f - ds)), larger = ncc(scaleFaces(1.0f + ds));
  double peakScale = 0.5 * ds * (smaller - larger) / (smaller + larger - 2.0 * right);
  RecordProperty("peak_face_scale_minus_1", std::to_string(peakScale));
  EXPECT_LT(std::abs(peakScale), 0.25 / 32.0);
  EXPECT_LT(ncc(scaleFaces(31.0f / 32.0f)), right - 0.005);
  EXPECT_LT(ncc(scaleFaces(32.0f / 31.0f)), right - 0.005);

  // The files follow ImfEnvmap.h: texel-centred lat-long sampling matches worse.
  const double centred = ncc(identity, /*edgePixels=*/false);
  RecordProperty("ncc_latlong_texel_centres", std::to_string(centred));
  EXPECT_LT(centred, right - 0.01);
}

TEST(CubeExr, ReadErrorsNameTheFile) {
  TempDir dir;
  expectErrorMentioning([&] { prism::readCubeExr(dir.path / "missing.exr"); }, "missing.exr", "no such");
  expectErrorMentioning([] { prism::readCubeExr(PRISM_TEST_DATA "/tiny_latlong.exr"); }, "tiny_latlong.exr",
                        "not a cube map");
  writeOiioEnv(dir.path / "latlong_env.exr", 16, 8, "LatLong Environment");
  expectErrorMentioning([&] { prism::readCubeExr(dir.path / "latlong_env.exr"); }, "latlong_env.exr", "ENVMAP_CUBE");
  writeOiioEnv(dir.path / "squat.exr", 8, 40, "CubeFace Environment");
  expectErrorMentioning([&] { prism::readCubeExr(dir.path / "squat.exr"); }, "squat.exr", "8 x 40, not N x 6N");
  std::ofstream(dir.path / "text.exr") << "not an image\n";
  expectErrorMentioning([&] { prism::readCubeExr(dir.path / "text.exr"); }, "text.exr", "not an OpenEXR file");
  expectErrorMentioning([&] { prism::readCubeExr(dir.path); }, dir.path.filename().string(), "no such");
}

TEST(CubeExr, WriteRejectsBadInputAndLeavesNothing) {
  TempDir dir;
  const fs::path file = dir.path / "bad.exr";
  auto expectRejected = [&](const prism::CubeMips& mips, const prism::CubeExrMeta& meta, const std::string& why) {
    expectErrorMentioning([&] { prism::writeCubeExr(file, mips, meta); }, "bad.exr", why);
    EXPECT_EQ(dir.count(), 0u) << why;
  };
  expectRejected({}, {}, "no levels");
  prism::CubeMips three;
  three.levels.push_back(prism::makeCube(3));
  expectRejected(three, {}, "not a power of two");
  prism::CubeMips gap = mipsOf(8, smooth);
  gap.levels[2] = prism::makeCube(4);
  expectRejected(gap, {}, "level 2 has size 4, expected 2");
  prism::CubeMips tooMany = mipsOf(4, smooth);
  tooMany.levels.push_back(prism::makeCube(1));
  expectRejected(tooMany, {}, "4 levels");
  prism::CubeMips odd = mipsOf(4, smooth);
  odd.levels[0].faces[5].channels = 3;
  expectRejected(odd, {}, "level 0 face 5");
  prism::CubeExrMeta shortRoughness;
  shortRoughness.roughness = {0.0f};
  expectRejected(mipsOf(4, smooth), shortRoughness, "roughness");
  prism::CubeExrMeta shortSh;
  shortSh.irradianceSH.assign(9, 0.0f);
  expectRejected(mipsOf(4, smooth), shortSh, "expected 27");
  expectErrorMentioning([&] { prism::writeCubeExr(dir.path / "no" / "such" / "a.exr", mipsOf(2, smooth), {}); },
                        "a.exr", "does not exist");
}

// A failure after the temporary file is complete (the rename: the target is a directory) removes
// the temporary; a failed write never replaces an existing file.
TEST(CubeExr, WriteIsAtomic) {
  TempDir dir;
  fs::create_directory(dir.path / "taken.exr");
  expectErrorMentioning([&] { prism::writeCubeExr(dir.path / "taken.exr", mipsOf(4, smooth), {}); }, "taken.exr",
                        "cannot write");
  EXPECT_EQ(dir.count(), 1u);  // only the directory: no temporary left behind
  EXPECT_TRUE(fs::is_directory(dir.path / "taken.exr"));

  const fs::path file = dir.path / "keep.exr";
  prism::writeCubeExr(file, mipsOf(4, smooth), {});
  const auto size = fs::file_size(file);
  prism::CubeMips bad = mipsOf(4, smooth);
  bad.levels[1] = prism::makeCube(3);
  EXPECT_THROW(prism::writeCubeExr(file, bad, {}), prism::Error);
  EXPECT_EQ(fs::file_size(file), size);
  EXPECT_EQ(prism::readCubeExr(file).mips.levels.size(), 3u);
  EXPECT_EQ(dir.count(), 2u);
}
