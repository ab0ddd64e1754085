#include "io/cube_exr.h"

#include <ImfChannelList.h>
#include <ImfEnvmap.h>
#include <ImfFloatVectorAttribute.h>
#include <ImfFrameBuffer.h>
#include <ImfHeader.h>
#include <ImfInputFile.h>
#include <ImfIntAttribute.h>
#include <ImfStandardAttributes.h>
#include <ImfTestFile.h>
#include <ImfTiledInputFile.h>
#include <ImfTiledOutputFile.h>
#include <half.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <exception>
#include <fstream>
#include <map>
#include <string>
#include <system_error>

#include "base/atomic_file.h"
#include "base/error.h"
#include "cube_map.h"
#include "io/exr_header.h"
#include "io/image_io.h"

namespace prism {

namespace {

namespace fs = std::filesystem;
using Imath::Box2i;
using Imath::V2f;
using Imath::V2i;
using Imath::V3f;

// One level of the file: an RGBA float image the size of the level's data window, origin (0, 0).
struct Plane {
  int w = 0, h = 0;
  std::vector<float> px;
  float* at(int x, int y) { return &px[(size_t(y) * w + x) * 4]; }
  const float* at(int x, int y) const { return &px[(size_t(y) * w + x) * 4]; }
};

Plane makePlane(int w, int h) {
  Plane p;
  p.w = w;
  p.h = h;
  p.px.assign(size_t(w) * h * 4, 0.0f);
  return p;
}

Box2i planeWindow(const Plane& p) { return Box2i(V2i(0, 0), V2i(p.w - 1, p.h - 1)); }

bool isPowerOfTwo(uint32_t n) { return n != 0 && (n & (n - 1)) == 0; }

uint32_t log2Floor(uint32_t n) {
  uint32_t l = 0;
  while (n >>= 1) ++l;
  return l;
}

// Integer pixel of the level's image for integer position (x, y) within an OpenEXR face.
V2i facePixel(Imf::CubeMapFace face, const Box2i& dw, int x, int y) {
  V2f p = Imf::CubeMap::pixelPosition(face, dw, V2f(float(x), float(y)));
  return V2i(int(std::lround(p.x)), int(std::lround(p.y)));
}

// The texel of a cube on the edge grid (PRISM_GRID_EDGES) that lies exactly at OpenEXR's direction d
// for one of its pixels: d's face and its position there, (n - 1) s, rounded (exact up to float
// rounding: the edge grid's positions are OpenEXR's, face by face). A direction on a cube edge
// belongs to two faces, which hold the same integral there.
glm::vec4 edgeGridTexel(const CubeImage& cube, glm::vec3 d) {
  const uint32_t n = cube.size, face = gpu::cubeFace(d);
  const glm::vec2 st = gpu::cubeFaceST(d, face) * float(n > 1 ? n - 1 : 0);
  const uint32_t i = uint32_t(std::clamp(std::lround(st.x), 0l, long(n) - 1)), j = uint32_t(std::clamp(std::lround(st.y), 0l, long(n) - 1));
  const float* px = &cube.faces[face].pixels[(size_t(j) * n + i) * 4];
  return glm::vec4(px[0], px[1], px[2], px[3]);
}

// Vulkan cube -> OpenEXR level: each pixel along OpenEXR's own direction for it, the texel computed
// there (a cube on the edge grid) or else sampleCube of the texel centres around it.
Plane toExrLayout(const CubeImage& cube, bool edgeGrid) {
  const int n = int(cube.size);
  Plane p = makePlane(n, 6 * n);
  const Box2i dw = planeWindow(p);
  for (int f = 0; f < 6; ++f)
    for (int y = 0; y < n; ++y)
      for (int x = 0; x < n; ++x) {
        auto face = Imf::CubeMapFace(f);
        V3f d = Imf::CubeMap::direction(face, dw, V2f(float(x), float(y)));
        glm::vec4 v = edgeGrid ? edgeGridTexel(cube, glm::vec3(d.x, d.y, d.z)) : sampleCube(cube, glm::vec3(d.x, d.y, d.z));
        V2i q = facePixel(face, dw, x, y);
        float* out = p.at(q.x, q.y);
        for (int c = 0; c < 4; ++c) out[c] = v[c];
      }
  return p;
}

// OpenEXR level -> Vulkan cube of face size n (the level's face size): bilinear within the OpenEXR
// face. Its edge pixels lie on the cube's edges, so every direction's four taps are on one face.
CubeImage fromExrLayout(const Plane& p, uint32_t n) {
  CubeImage cube = makeCube(n);
  const Box2i dw = planeWindow(p);
  const int last = int(n) - 1;
  forEachCubeTexel(n, [&](uint32_t f, uint32_t i, uint32_t j) {
        glm::vec3 d = gpu::cubeDirection(f, (glm::vec2(float(i), float(j)) + 0.5f) / float(n));
        Imf::CubeMapFace face;
        V2f pif;
        Imf::CubeMap::faceAndPixelPosition(V3f(d.x, d.y, d.z), dw, face, pif);
        float fx = std::clamp(pif.x, 0.0f, float(last)), fy = std::clamp(pif.y, 0.0f, float(last));
        int x0 = std::min(int(std::floor(fx)), last), y0 = std::min(int(std::floor(fy)), last);
        int x1 = std::min(x0 + 1, last), y1 = std::min(y0 + 1, last);
        float wx = fx - float(x0), wy = fy - float(y0);
        auto tap = [&](int x, int y) {
          V2i q = facePixel(face, dw, x, y);
          return p.at(q.x, q.y);
        };
        const float *p00 = tap(x0, y0), *p10 = tap(x1, y0), *p01 = tap(x0, y1), *p11 = tap(x1, y1);
        float* out = &cube.faces[f].pixels[(size_t(j) * n + i) * 4];
        for (int c = 0; c < 4; ++c)
          out[c] = (p00[c] * (1 - wx) + p10[c] * wx) * (1 - wy) + (p01[c] * (1 - wx) + p11[c] * wx) * wy;
      });
  return cube;
}

// 2 x 2 box, clamped at the border (a 1-wide level averages each pixel with itself).
Plane boxDown(const Plane& p) {
  Plane q = makePlane(std::max(1, p.w / 2), std::max(1, p.h / 2));
  for (int y = 0; y < q.h; ++y)
    for (int x = 0; x < q.w; ++x) {
      float* out = q.at(x, y);
      for (int dy = 0; dy < 2; ++dy)
        for (int dx = 0; dx < 2; ++dx) {
          const float* s = p.at(std::min(2 * x + dx, p.w - 1), std::min(2 * y + dy, p.h - 1));
          for (int c = 0; c < 4; ++c) out[c] += 0.25f * s[c];
        }
    }
  return q;
}

void validate(const fs::path& path, const CubeMips& mips, const CubeExrMeta& meta) {
  auto bad = [&](const std::string& why) { throw Error(path.string() + ": cannot write cube EXR: " + why); };
  if (mips.levels.empty()) bad("no levels");
  const uint32_t n = mips.levels[0].size;
  if (!isPowerOfTwo(n)) bad("face size " + std::to_string(n) + " is not a power of two");
  if (mips.levels.size() > log2Floor(n) + 1)
    bad(std::to_string(mips.levels.size()) + " levels, but a cube of size " + std::to_string(n) + " has only " +
        std::to_string(log2Floor(n) + 1));
  for (size_t l = 0; l < mips.levels.size(); ++l) {
    const CubeImage& c = mips.levels[l];
    const uint32_t want = std::max(1u, n >> l);
    if (c.size != want) bad("level " + std::to_string(l) + " has size " + std::to_string(c.size) + ", expected " +
                            std::to_string(want));
    for (int f = 0; f < 6; ++f)
      if (c.faces[f].width != want || c.faces[f].height != want || c.faces[f].channels != 4 ||
          c.faces[f].pixels.size() != size_t(want) * want * 4)
        bad("level " + std::to_string(l) + " face " + std::to_string(f) + " is not " + std::to_string(want) + " x " +
            std::to_string(want) + " RGBA");
  }
  if (!meta.roughness.empty() && meta.roughness.size() != mips.levels.size())
    bad(std::to_string(meta.roughness.size()) + " roughness values for " + std::to_string(mips.levels.size()) +
        " levels");
  if (!meta.irradianceSH.empty() && meta.irradianceSH.size() != 27)
    bad("irradianceSH has " + std::to_string(meta.irradianceSH.size()) + " floats, expected 27");
}

bool hasRgb(const Imf::ChannelList& channels) {
  return channels.findChannel("R") || channels.findChannel("G") || channels.findChannel("B");
}

// Frame buffer slices over `p` for the file's channels: R, G, B (or Y, copied to G and B after the
// read) and A, each filled with its default when the file lacks it.
Imf::FrameBuffer readSlices(const Imf::ChannelList& channels, Plane& p, const Box2i& dw, bool& grey) {
  grey = !hasRgb(channels);
  const size_t xs = 4 * sizeof(float), ys = xs * size_t(p.w);
  auto slice = [&](int c, double fill) { return Imf::Slice::Make(Imf::FLOAT, &p.px[c], dw, xs, ys, 1, 1, fill); };
  Imf::FrameBuffer fb;
  if (grey) {
    fb.insert("Y", slice(0, 0.0));
  } else {
    fb.insert("R", slice(0, 0.0));
    fb.insert("G", slice(1, 0.0));
    fb.insert("B", slice(2, 0.0));
  }
  fb.insert("A", slice(3, 1.0));
  return fb;
}

void spreadGrey(Plane& p, bool grey) {
  if (!grey) return;
  for (size_t i = 0; i < p.px.size(); i += 4) p.px[i + 1] = p.px[i + 2] = p.px[i];
}

}  // namespace

void writeCubeExr(const fs::path& path, const CubeMips& mips, const CubeExrMeta& meta, bool half) {
  validate(path, mips, meta);

  // Every cube-shaped level: the caller's, then the solid-angle weighted chain down to 1 x 1.
  const uint32_t n = mips.levels[0].size;
  std::vector<CubeImage> cubes = mips.levels;
  while (cubes.size() < log2Floor(n) + 1) cubes.push_back(downsampleCube(cubes.back()));

  writeAtomically(path, "cube EXR", [&](const fs::path& tmp) {
    Imf::Header header(int(n), int(6 * n));
    header.compression() = Imf::ZIP_COMPRESSION;
    const Imf::PixelType type = half ? Imf::HALF : Imf::FLOAT;
    for (const char* c : {"R", "G", "B"}) header.channels().insert(c, Imf::Channel(type));
    header.setTileDescription(Imf::TileDescription(64, 64, Imf::MIPMAP_LEVELS, Imf::ROUND_DOWN));
    Imf::addEnvmap(header, Imf::ENVMAP_CUBE);
    if (!meta.roughness.empty()) header.insert("roughness", Imf::FloatVectorAttribute(meta.roughness));
    if (!meta.irradianceSH.empty()) header.insert("irradianceSH", Imf::FloatVectorAttribute(meta.irradianceSH));
    header.insert("prismCubeLevels", Imf::IntAttribute(int(mips.levels.size())));

    Imf::TiledOutputFile out(tmp.c_str(), header);
    Plane plane;
    for (int l = 0; l < out.numLevels(); ++l) {
      // Beyond the cubes (1 x 3, 1 x 1) the level is a box of the one above.
      // The caller's levels on their grid; the chain made here below them at texel centres.
      plane = size_t(l) < cubes.size() ? toExrLayout(cubes[l], mips.grid == PRISM_GRID_EDGES && size_t(l) < mips.levels.size())
                                       : boxDown(plane);
      const Box2i dw = out.dataWindowForLevel(l);
      if (dw.max.x - dw.min.x + 1 != plane.w || dw.max.y - dw.min.y + 1 != plane.h)
        throw Error(path.string() + ": cannot write cube EXR: level " + std::to_string(l) + " size mismatch");  // cannot happen for N a power of two
      // Writing does not convert pixel types (reading does): a HALF channel needs a half buffer.
      std::vector<Imath::half> halves;
      if (half) halves.assign(plane.px.begin(), plane.px.end());
      const size_t xs = 4 * (half ? sizeof(Imath::half) : sizeof(float)), ys = xs * size_t(plane.w);
      Imf::FrameBuffer fb;
      for (int c = 0; c < 3; ++c) {
        const void* base = half ? static_cast<const void*>(&halves[c]) : static_cast<const void*>(&plane.px[c]);
        fb.insert(c == 0 ? "R" : c == 1 ? "G" : "B", Imf::Slice::Make(type, base, dw, xs, ys));
      }
      out.setFrameBuffer(fb);
      out.writeTiles(0, out.numXTiles(l) - 1, 0, out.numYTiles(l) - 1, l);
    }
  });  // Iex::BaseExc is a std::exception: writeAtomically names the file
}

CubeExr readCubeExr(const fs::path& path) {
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw Error(path.string() + ": no such cube EXR file");
  checkExrHeader(path);
  auto bad = [&](const std::string& why) { return Error(path.string() + ": " + why); };
  CubeExr result;
  try {
    bool tiled = false, deep = false, multiPart = false;
    if (!Imf::isOpenExrFile(path.c_str(), tiled, deep, multiPart)) throw bad("not an OpenEXR file");
    if (deep) throw bad("deep OpenEXR files are not cube maps");

    auto checkHeader = [&](const Imf::Header& h) {
      if (!Imf::hasEnvmap(h)) throw bad("not a cube map (no envmap attribute)");
      if (Imf::envmap(h) != Imf::ENVMAP_CUBE) throw bad("not a cube map (envmap is not ENVMAP_CUBE)");
      if (!hasRgb(h.channels()) && !h.channels().findChannel("Y")) throw bad("no R, G, B or Y channel");
      const Box2i& dw = h.dataWindow();
      // 64-bit: a crafted data window's extent does not fit an int.
      const int64_t w = int64_t(dw.max.x) - dw.min.x + 1, hgt = int64_t(dw.max.y) - dw.min.y + 1;
      if (w < 1 || hgt != 6 * w)
        throw bad("cube map data window is " + std::to_string(w) + " x " + std::to_string(hgt) + ", not N x 6N");
      if (uint64_t(w) * uint64_t(hgt) > maxImagePixels())
        throw bad("cube map is " + std::to_string(w) + " x " + std::to_string(hgt) + ", more than the " +
                  std::to_string(maxImagePixels()) + " pixels prism reads");
      if (auto* a = h.findTypedAttribute<Imf::FloatVectorAttribute>("roughness")) result.meta.roughness = a->value();
      if (auto* a = h.findTypedAttribute<Imf::FloatVectorAttribute>("irradianceSH"))
        result.meta.irradianceSH = a->value();
      return uint32_t(w);
    };
    // Reads one level's data window into a plane and resamples it to a Vulkan cube.
    auto readLevel = [&](const Imf::Header& h, const Box2i& dw, auto&& read) {
      Plane p = makePlane(dw.max.x - dw.min.x + 1, dw.max.y - dw.min.y + 1);
      bool grey = false;
      read(readSlices(h.channels(), p, dw, grey));
      spreadGrey(p, grey);
      return fromExrLayout(p, uint32_t(p.w));
    };

    if (tiled && !multiPart) {
      Imf::TiledInputFile in(path.c_str());
      const Imf::Header& h = in.header();
      const uint32_t n = checkHeader(h);
      int levels = in.levelMode() == Imf::MIPMAP_LEVELS ? in.numLevels() : 1;
      if (auto* a = h.findTypedAttribute<Imf::IntAttribute>("prismCubeLevels")) levels = std::min(levels, a->value());
      for (int l = 0; l < std::max(levels, 1); ++l) {
        const Box2i dw = in.dataWindowForLevel(l);
        const int64_t w = int64_t(dw.max.x) - dw.min.x + 1, hgt = int64_t(dw.max.y) - dw.min.y + 1;
        if (w != int64_t(std::max(1u, n >> l)) || hgt != 6 * w) break;  // the rest are not cubes
        result.mips.levels.push_back(readLevel(h, dw, [&](const Imf::FrameBuffer& fb) {
          in.setFrameBuffer(fb);
          in.readTiles(0, in.numXTiles(l) - 1, 0, in.numYTiles(l) - 1, l);
        }));
      }
    } else {
      Imf::InputFile in(path.c_str());
      const Imf::Header& h = in.header();
      checkHeader(h);
      const Box2i dw = h.dataWindow();
      result.mips.levels.push_back(readLevel(h, dw, [&](const Imf::FrameBuffer& fb) {
        in.setFrameBuffer(fb);
        in.readPixels(dw.min.y, dw.max.y);
      }));
    }
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw Error(path.string() + ": cannot read cube EXR: " + e.what());
  }
  return result;
}

}  // namespace prism
