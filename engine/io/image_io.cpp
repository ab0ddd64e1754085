#include "io/image_io.h"

#include <OpenImageIO/imageio.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <system_error>

#include "vk/check.h"

namespace prism {

ImageData dropAlpha(const ImageData& in) {
  if (in.channels != 4) throw Error("dropAlpha needs an RGBA image");
  ImageData out;
  out.width = in.width;
  out.height = in.height;
  out.channels = 3;
  out.pixels.resize(size_t(in.width) * in.height * 3);
  for (size_t i = 0, n = size_t(in.width) * in.height; i < n; ++i)
    for (int c = 0; c < 3; ++c) out.pixels[i * 3 + c] = in.pixels[i * 4 + c];
  return out;
}

void srgbToLinear(ImageData& image) {
  for (size_t i = 0; i < image.pixels.size(); ++i) {
    if (image.channels == 4 && i % 4 == 3) continue;
    float v = image.pixels[i];
    image.pixels[i] = v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f);
  }
  image.displayEncoded = false;
}

ImageFormat outputFormat(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  if (ext == ".png") return ImageFormat::Png;
  if (ext == ".exr") return ImageFormat::Exr;
  throw Error(path.string() + ": unsupported output format '" + ext + "' (use .png or .exr)");
}

ImageData readImage(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw Error(path.string() + ": no such image file");
  auto in = OIIO::ImageInput::open(path.string());
  if (!in) throw Error(path.string() + ": cannot read image: " + OIIO::geterror());
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0)
    throw Error(path.string() + ": image has no pixels");
  ImageData img;
  img.width = uint32_t(spec.width);
  img.height = uint32_t(spec.height);
  img.channels = 4;
  std::string space = spec.get_string_attribute("oiio:ColorSpace");
  std::transform(space.begin(), space.end(), space.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  img.displayEncoded = !spec.format.is_floating_point() && space.find("linear") == std::string::npos;
  const int nc = spec.nchannels;
  std::vector<float> raw(size_t(spec.width) * spec.height * nc);
  if (!in->read_image(0, 0, 0, nc, OIIO::TypeDesc::FLOAT, raw.data()))
    throw Error(path.string() + ": cannot read image pixels: " + in->geterror());
  in->close();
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

void writeImage(const std::filesystem::path& path, const ImageData& image) {
  ImageFormat format = outputFormat(path);
  if (image.width == 0 || image.height == 0 || image.pixels.size() != size_t(image.width) * image.height * image.channels)
    throw Error(path.string() + ": refusing to write an empty or inconsistent image");
  std::filesystem::path dir = path.parent_path().empty() ? std::filesystem::path(".") : path.parent_path();
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) throw Error(path.string() + ": directory " + dir.string() + " does not exist");
  // Same directory (so rename is atomic), same extension (so OpenImageIO picks the format).
  std::string tmpName = ".";  // built step by step: GCC 12 warns (-Wrestrict, falsely) on one long + chain
  tmpName += path.stem().string();
  tmpName += ".tmp" + std::to_string(::getpid());
  tmpName += path.extension().string();
  std::filesystem::path tmp = dir / tmpName;
  auto fail = [&](const std::string& why) {
    std::filesystem::remove(tmp, ec);
    throw Error(path.string() + ": cannot write image: " + why);
  };
  {
    auto out = OIIO::ImageOutput::create(tmp.string());
    if (!out) fail(OIIO::geterror());
    OIIO::ImageSpec spec(int(image.width), int(image.height), int(image.channels),
                         format == ImageFormat::Png ? OIIO::TypeDesc::UINT8 : OIIO::TypeDesc::HALF);
    if (format == ImageFormat::Exr) spec.attribute("compression", "zip");
    std::vector<float> data = image.pixels;
    if (format == ImageFormat::Png)
      for (float& v : data) v = std::isfinite(v) ? std::clamp(v, 0.0f, 1.0f) : 0.0f;
    if (!out->open(tmp.string(), spec)) fail(out->geterror());
    if (!out->write_image(OIIO::TypeDesc::FLOAT, data.data())) fail(out->geterror());
    if (!out->close()) fail(out->geterror());
  }
  std::filesystem::rename(tmp, path, ec);
  if (ec) fail(ec.message());
}

}  // namespace prism
