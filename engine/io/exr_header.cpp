#include "io/exr_header.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <map>
#include <string>
#include <system_error>
#include <vector>

#include "base/error.h"
#include "io/image_io.h"

namespace prism {

namespace fs = std::filesystem;

void checkExrHeader(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) return;  // the reader says why
  std::error_code ec;
  const uint64_t fileSize = fs::file_size(path, ec);
  if (ec) return;
  auto bad = [&](const std::string& why) { return Error(path.string() + ": corrupt OpenEXR header: " + why); };
  auto readInt = [&](int32_t& v) { return bool(in.read(reinterpret_cast<char*>(&v), 4)); };  // little-endian, as OpenEXR
  int32_t magic = 0, version = 0;
  if (!readInt(magic) || magic != 20000630 || !readInt(version)) return;  // not OpenEXR: not ours to judge
  const bool tiled = version & 0x200, deep = version & 0x800, multiPart = version & 0x1000;
  auto readName = [&](std::string& out) {  // a NUL-terminated name of at most 255 characters
    out.clear();
    for (char c; in.get(c);) {
      if (c == '\0') return true;
      if (out.size() == 255) throw bad("a name longer than 255 characters");
      out += c;
    }
    throw bad("the file ends inside the header");
  };
  struct Part {
    int64_t width = 0, height = 0;
    int compression = 0;
    bool hasTiles = false;
    uint32_t tileX = 0, tileY = 0;
  };
  std::vector<Part> parts;
  for (;;) {
    Part part;
    bool any = false;
    for (std::string name, type; readName(name), !name.empty();) {
      any = true;
      readName(type);
      int32_t size = 0;
      if (!readInt(size)) throw bad("the file ends inside attribute '" + name + "'");
      const uint64_t at = uint64_t(in.tellg());
      if (size < 0 || uint64_t(size) > fileSize - std::min(fileSize, at))
        throw bad("attribute '" + name + "' claims " + std::to_string(size) + " bytes, the file has " +
                  std::to_string(fileSize - std::min(fileSize, at)) + " left");
      // OpenEXR reads most values by their type, not their stated size: a size that disagrees with
      // the type would set OpenEXR's reading and this check apart. Such a header is refused.
      static const std::map<std::string, int> kFixed = {
          {"box2i", 16},     {"box2f", 16},   {"chromaticities", 32}, {"compression", 1}, {"deepImageState", 1},
          {"double", 8},     {"envmap", 1},   {"float", 4},           {"int", 4},         {"keycode", 28},
          {"lineOrder", 1},  {"m33f", 36},    {"m33d", 72},           {"m44f", 64},       {"m44d", 128},
          {"rational", 8},   {"tiledesc", 9}, {"timecode", 8},        {"v2i", 8},         {"v2f", 8},
          {"v2d", 16},       {"v3i", 12},     {"v3f", 12},            {"v3d", 24}};
      auto fixed = kFixed.find(type);
      if (fixed != kFixed.end() && size != fixed->second)
        throw bad("attribute '" + name + "' of type " + type + " has " + std::to_string(size) + " bytes, not " +
                  std::to_string(fixed->second));
      const bool parsed = type == "chlist" || type == "preview" || type == "stringvector";
      std::vector<char> value(fixed != kFixed.end() || parsed ? size_t(size) : 0);
      if (!value.empty() && !in.read(value.data(), size)) throw bad("the file ends inside attribute '" + name + "'");
      if (value.empty()) in.seekg(size, std::ios::cur);
      auto u32 = [&](size_t at) {
        uint32_t v;
        std::memcpy(&v, value.data() + at, 4);
        return v;
      };
      if (type == "chlist") {  // names (NUL-terminated) with 16 bytes each, then an empty name: exactly `size`
        size_t at = 0;
        for (;;) {
          const size_t end = std::find(value.begin() + long(at), value.end(), '\0') - value.begin();
          if (end == value.size()) throw bad("attribute '" + name + "': the channel list runs past its size");
          if (end == at) break;
          at = end + 1 + 16;
          if (at > value.size()) throw bad("attribute '" + name + "': the channel list runs past its size");
        }
        if (at + 1 != value.size()) throw bad("attribute '" + name + "': the channel list ends before its size");
      } else if (type == "preview") {  // width, height, then width * height RGBA bytes
        if (size < 8 || uint64_t(u32(0)) * u32(4) * 4 != uint64_t(size) - 8)
          throw bad("attribute '" + name + "': a preview image that does not fit its " + std::to_string(size) + " bytes");
      } else if (type == "stringvector") {  // (length, characters) pairs filling `size` exactly
        size_t at = 0;
        while (at < value.size()) {
          if (at + 4 > value.size()) throw bad("attribute '" + name + "': a string runs past its size");
          const uint32_t n = u32(at);
          if (n > value.size() - at - 4) throw bad("attribute '" + name + "': a string runs past its size");
          at += 4 + n;
        }
      } else if (type == "floatvector" && size % 4 != 0) {
        throw bad("attribute '" + name + "': " + std::to_string(size) + " bytes are not whole floats");
      }
      if (name == "dataWindow" && type == "box2i" && size == 16) {
        int32_t b[4];
        std::memcpy(b, value.data(), 16);
        part.width = int64_t(b[2]) - b[0] + 1;
        part.height = int64_t(b[3]) - b[1] + 1;
      } else if (name == "compression" && type == "compression" && size == 1) {
        part.compression = static_cast<unsigned char>(value[0]);
      } else if (name == "tiles" && type == "tiledesc" && size == 9) {
        part.hasTiles = true;
        std::memcpy(&part.tileX, value.data(), 4);
        std::memcpy(&part.tileY, value.data() + 4, 4);
      }
    }
    if (!any) break;  // the empty header that ends a multi-part file's list
    parts.push_back(part);
    if (!multiPart) break;
  }
  const uint64_t offsetsAt = uint64_t(in.tellg());
  for (const Part& p : parts) {
    if (p.width < 1 || p.height < 1) throw bad("the data window is " + std::to_string(p.width) + " x " + std::to_string(p.height));
    if (uint64_t(p.width) * uint64_t(p.height) > maxImagePixels())
      throw Error(path.string() + ": image is " + std::to_string(p.width) + " x " + std::to_string(p.height) +
                  ", more than the " + std::to_string(maxImagePixels()) + " pixels prism reads");
    // OpenEXR allocates whole tiles, however small the image: a tile far larger than the image (more
    // than 1024 and more than the image in either direction) is a header's lie, not a layout.
    if (p.hasTiles && (p.tileX == 0 || p.tileY == 0 || (p.tileX > 1024 && p.tileX > p.width) ||
                       (p.tileY > 1024 && p.tileY > p.height)))
      throw bad("tiles of " + std::to_string(p.tileX) + " x " + std::to_string(p.tileY) + " for an image of " +
                std::to_string(p.width) + " x " + std::to_string(p.height));
  }
  if (parts.size() != 1 || deep) return;
  // One part: its offset table (one 64-bit offset per block of level 0 at least) must fit the file.
  const Part& p = parts[0];
  uint64_t blocks = 0;
  if (tiled) {
    if (!p.hasTiles) throw bad("a tiled file without a 'tiles' attribute");
    blocks = ((uint64_t(p.width) + p.tileX - 1) / p.tileX) * ((uint64_t(p.height) + p.tileY - 1) / p.tileY);
  } else {
    // Scanlines per block by compression: none, RLE, ZIPS 1; ZIP, PXR24 16; PIZ, B44, B44A, DWAA 32; DWAB 256.
    static const int kLines[] = {1, 1, 1, 16, 32, 16, 32, 32, 32, 256};
    const int lines = p.compression >= 0 && p.compression < 10 ? kLines[p.compression] : 1;
    blocks = (uint64_t(p.height) + lines - 1) / uint64_t(lines);
  }
  if (blocks * 8 > fileSize - std::min(fileSize, offsetsAt))
    throw bad(std::to_string(blocks) + " blocks need an offset table of " + std::to_string(blocks * 8) +
              " bytes, the file has " + std::to_string(fileSize - std::min(fileSize, offsetsAt)) + " left");
}

}  // namespace prism
