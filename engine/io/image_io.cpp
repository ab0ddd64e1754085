#include "io/image_io.h"

#include <OpenImageIO/filesystem.h>
#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <mutex>
#include <span>
#include <string>
#include <system_error>

#include "base/atomic_file.h"
#include "base/error.h"
#include "base/strings.h"
#include "io/exr_header.h"

namespace prism {

namespace {

std::atomic<uint64_t> gMaxImagePixels{uint64_t(1) << 27};


#if defined(__SANITIZE_ADDRESS__)
#define PRISM_SANITIZED 1
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define PRISM_SANITIZED 1
#endif
#endif

// libpng (inside OpenImageIO) prints "libpng error: ..." on stderr itself before OpenImageIO
// reports the same error. While a file is read, stderr (fd 2) goes to a temporary file; what was
// printed is passed on when the read succeeds (warnings stay visible) and dropped when it fails
// (the exception is the message). Off in sanitizer builds, where a report written during the read
// must not be lost with the process.
class StderrCapture {
 public:
  StderrCapture() {
#ifndef PRISM_SANITIZED
    lock_ = std::unique_lock(mutex());
    std::fflush(stderr);
    tmp_ = std::tmpfile();
    if (!tmp_) return;
    saved_ = ::dup(2);
    if (saved_ < 0 || ::dup2(::fileno(tmp_), 2) < 0) finish(false);
#endif
  }
  ~StderrCapture() { finish(true); }
  StderrCapture(const StderrCapture&) = delete;
  StderrCapture& operator=(const StderrCapture&) = delete;

  // Restores stderr; `replay`: copies what was captured to it.
  void finish(bool replay) {
    if (!tmp_) return;
    std::fflush(stderr);
    if (saved_ >= 0) {
      ::dup2(saved_, 2);
      ::close(saved_);
      saved_ = -1;
    }
    if (replay) {
      std::rewind(tmp_);
      char buf[4096];
      for (size_t n; (n = std::fread(buf, 1, sizeof buf, tmp_)) > 0;) std::fwrite(buf, 1, n, stderr);
      std::fflush(stderr);
    }
    std::fclose(tmp_);
    tmp_ = nullptr;
  }

 private:
  static std::mutex& mutex() {
    static std::mutex m;
    return m;
  }
  std::unique_lock<std::mutex> lock_;
  std::FILE* tmp_ = nullptr;
  int saved_ = -1;
};

// libpng allocates a chunk's stated length before it reads the chunk (a 2 KB file whose text chunk
// claims 1.9 GB costs 1.9 GB): every chunk must fit in what is left of the file.
// `read(at, n, out)` reads n bytes at offset `at` of a source of `size` bytes (false past its end).
template <class Read>
void checkPngChunks(const std::string& name, uint64_t size, Read&& read) {
  unsigned char signature[8];
  if (!read(0, 8, signature) || std::memcmp(signature, "\x89PNG\r\n\x1a\n", 8) != 0) return;  // not a PNG: libpng says so
  for (uint64_t at = 8; at + 8 <= size;) {
    unsigned char head[8];
    if (!read(at, 8, head)) return;
    const uint64_t length = uint64_t(head[0]) << 24 | uint64_t(head[1]) << 16 | uint64_t(head[2]) << 8 | head[3];
    std::string type(reinterpret_cast<const char*>(head) + 4, 4);
    for (char& c : type)
      if (!std::isalpha(static_cast<unsigned char>(c))) c = '?';
    const uint64_t left = size - at - 8;
    if (length + 4 > left)  // data and CRC
      throw Error(name + ": corrupt PNG: chunk '" + type + "' claims " + std::to_string(length) +
                  " bytes, the file has " + std::to_string(left < 4 ? 0 : left - 4) + " left");
    if (type == "IEND") return;
    at += 12 + length;
  }
}

void checkPngChunks(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::error_code ec;
  const uint64_t size = std::filesystem::file_size(path, ec);
  if (!in || ec) return;
  checkPngChunks(path.string(), size, [&](uint64_t at, size_t n, unsigned char* out) {
    in.seekg(std::streamoff(at));
    return bool(in.read(reinterpret_cast<char*>(out), std::streamsize(n)));
  });
}

void checkPngChunks(const std::string& name, std::span<const unsigned char> bytes) {
  checkPngChunks(name, bytes.size(), [&](uint64_t at, size_t n, unsigned char* out) {
    if (at > bytes.size() || n > bytes.size() - at) return false;
    std::memcpy(out, bytes.data() + at, n);
    return true;
  });
}


// From the file at `path`, or (path empty) from `bytes` in memory; `name` in every message.
ImageData readImageFrom(const std::string& name, const std::string& ext, const std::filesystem::path& path,
                        std::span<const unsigned char> bytes) {
  const bool memory = path.empty();
  StderrCapture quiet;
  auto fail = [&](const std::string& why) {
    quiet.finish(false);
    return Error(name + ": " + oneLine(why));
  };
  // The reader the extension names, and only that one: ImageInput::open would, when it fails, try
  // every format OpenImageIO knows on the file (JPEG 2000, DICOM, camera raw, movies, ...), slowly
  // and through far more parsers than an environment or a face image should ever meet.
  // (ImageInput::create with the whole file name also tries the others when the file does not look
  // right: given only the extension, it makes that reader without looking at the file.)
  if (ext.size() < 2) throw fail("cannot read image: no file extension to tell its format by");
  if (memory && ext != ".png" && ext != ".jpg" && ext != ".jpeg")
    throw fail("cannot decode a " + ext + " image from memory (PNG and JPEG can be)");
  try {
    if (ext == ".exr") checkExrHeader(path);
    if (ext == ".png") memory ? checkPngChunks(name, bytes) : checkPngChunks(path);
  } catch (const Error&) {
    quiet.finish(false);
    throw;
  }
  auto in = OIIO::ImageInput::create(ext.substr(1), /*do_open=*/false);
  if (!in) throw fail("cannot read image: unknown image format '" + ext + "'" + [] {
    std::string e = OIIO::geterror();  // read (and cleared) either way
    return e.empty() ? std::string() : " (" + e + ")";
  }());
  OIIO::ImageSpec spec;
  OIIO::Filesystem::IOMemReader proxy(bytes.data(), bytes.size());
  if (memory && !in->set_ioproxy(&proxy)) throw fail("cannot read image from memory: " + in->geterror());
  // Colour as stored: OpenImageIO would otherwise premultiply a PNG's (straight) alpha into it, and
  // glTF's base colour and its alpha are separate (MASK and BLEND read the alpha).
  OIIO::ImageSpec config;
  config.attribute("oiio:UnassociatedAlpha", 1);
  if (!in->open(memory ? name : path.string(), spec, config)) throw fail("cannot read image: " + in->geterror());
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0) throw fail("image has no pixels");
  const uint64_t pixels = uint64_t(spec.width) * uint64_t(spec.height), limit = maxImagePixels();
  if (pixels > limit || pixels * uint64_t(spec.nchannels) > 4 * limit)
    throw fail("image is " + std::to_string(spec.width) + " x " + std::to_string(spec.height) + " with " +
               std::to_string(spec.nchannels) + " channels, more than the " + std::to_string(limit) +
               " RGBA pixels prism reads");
  ImageData img;
  img.width = uint32_t(spec.width);
  img.height = uint32_t(spec.height);
  img.channels = 4;
  const std::string space = lowercase(spec.get_string_attribute("oiio:ColorSpace"));
  img.displayEncoded = !spec.format.is_floating_point() && space.find("linear") == std::string::npos;
  const int nc = spec.nchannels;
  const size_t values = size_t(spec.width) * spec.height * nc;
  std::vector<float> raw(values);
  // In the file's own type (TypeDesc::UNKNOWN), converted here: asked for any other type,
  // OpenImageIO 2.4 converts through a 64 MiB scratch buffer whatever the image's size.
  // (Per-channel types: OpenImageIO converts.)
  const bool perChannel = !spec.channelformats.empty();
  if (perChannel || spec.format == OIIO::TypeDesc::FLOAT) {
    const OIIO::TypeDesc as = perChannel ? OIIO::TypeDesc(OIIO::TypeDesc::FLOAT) : OIIO::TypeDesc(OIIO::TypeDesc::UNKNOWN);
    if (!in->read_image(0, 0, 0, nc, as, raw.data())) throw fail("cannot read image pixels: " + in->geterror());
  } else {
    std::vector<unsigned char> stored(values * spec.format.size());
    if (!in->read_image(0, 0, 0, nc, OIIO::TypeDesc::UNKNOWN, stored.data()))
      throw fail("cannot read image pixels: " + in->geterror());
    if (!OIIO::convert_pixel_values(spec.format, stored.data(), OIIO::TypeDesc::FLOAT, raw.data(), int(values)))
      throw fail("cannot convert pixels from " + std::string(spec.format.c_str()));
  }
  in->close();
  quiet.finish(true);
  img.pixels.resize(size_t(img.width) * img.height * 4);
  for (size_t i = 0, n = size_t(img.width) * img.height; i < n; ++i) {
    const float* s = &raw[i * nc];
    float* d = &img.pixels[i * 4];
    if (nc == 1 || nc == 2) d[0] = d[1] = d[2] = s[0];
    else d[0] = s[0], d[1] = s[1], d[2] = s[2];
    d[3] = nc == 4 ? s[3] : nc == 2 ? s[1] : 1.0f;
  }
  return img;
}

}  // namespace

uint64_t maxImagePixels() { return gMaxImagePixels.load(); }
void setMaxImagePixels(uint64_t pixels) { gMaxImagePixels = pixels; }

ImageFormat outputFormat(const std::filesystem::path& path) {
  const std::string ext = lowerExtension(path);
  if (ext == ".png") return ImageFormat::Png;
  if (ext == ".exr") return ImageFormat::Exr;
  throw Error(path.string() + ": unsupported output format '" + ext + "' (use .png or .exr)");
}

ImageData readImage(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    if (std::filesystem::exists(path, ec)) throw Error(path.string() + ": not a regular file");
    throw Error(path.string() + ": no such image file");
  }
  return readImageFrom(path.string(), lowerExtension(path), path, {});
}

ImageData decodeImage(std::span<const unsigned char> bytes, const std::string& extension, const std::string& name) {
  return readImageFrom(name, lowercase(extension), {}, bytes);
}


void writeImage(const std::filesystem::path& path, const ImageData& image) {
  ImageFormat format = outputFormat(path);
  if (image.width == 0 || image.height == 0 || image.pixels.size() != size_t(image.width) * image.height * image.channels)
    throw Error(path.string() + ": refusing to write an empty or inconsistent image");
  writeAtomically(path, "image", [&](const std::filesystem::path& tmp) {
    auto fail = [&](const std::string& why) { throw Error(path.string() + ": cannot write image: " + why); };
    auto out = OIIO::ImageOutput::create(tmp.string());
    if (!out) fail(OIIO::geterror());
    OIIO::ImageSpec spec(int(image.width), int(image.height), int(image.channels),
                         format == ImageFormat::Png ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::HALF);
    if (format == ImageFormat::Exr) spec.attribute("compression", "zip");
    spec.attribute("oiio:UnassociatedAlpha", 1);  // the colour is written as it is, not divided by alpha
    std::vector<float> data = image.pixels;
    if (format == ImageFormat::Png)
      for (float& v : data) v = std::isfinite(v) ? std::clamp(v, 0.0f, 1.0f) : 0.0f;
    if (!out->open(tmp.string(), spec)) fail(out->geterror());
    if (!out->write_image(OIIO::TypeDesc::FLOAT, data.data())) fail(out->geterror());
    if (!out->close()) fail(out->geterror());
  });
}

}  // namespace prism
