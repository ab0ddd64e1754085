// Image files through OpenImageIO: read any format it knows as float RGBA, write PNG (8-bit,
// display-encoded) or OpenEXR (half, linear). Writes are atomic: a temporary file in the same
// directory is renamed over the target only after a complete, successful write.
#pragma once
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "base/host_image.h"

namespace prism {


enum class ImageFormat { Png, Exr };

// The format implied by the extension (.png / .exr, case-insensitive); throws prism::Error naming
// the path for anything else.
ImageFormat outputFormat(const std::filesystem::path& path);

// Reads an image as RGBA float (grey and RGB are expanded, alpha defaults to 1). Throws
// prism::Error naming the file when it is missing, unreadable, empty or larger than
// maxImagePixels() (a header can promise any size; the check comes before any allocation).
// What the image library prints on stderr while a read fails (libpng does) is dropped: the error
// is the one message.
ImageData readImage(const std::filesystem::path& path);

// Decodes a PNG or JPEG image held in memory (a glTF file's embedded image), with readImage's
// checks; `extension` (".png", ".jpg") picks the decoder, `name` is used in messages.
ImageData decodeImage(std::span<const unsigned char> bytes, const std::string& extension, const std::string& name);

// The largest image readImage (and readCubeExr) accept, in pixels: 2^27 by default (a 16384 x 8192
// lat-long; 4 GiB as float RGBA, read and converted). Tests and the fuzzers lower it.
uint64_t maxImagePixels();
void setMaxImagePixels(uint64_t pixels);

// PNG: values are clamped to [0, 1] and quantized to 8 bits as they are (no transfer function is
// applied here). EXR: half float. Throws prism::Error naming the file; never leaves a partial file.
void writeImage(const std::filesystem::path& path, const ImageData& image);

}  // namespace prism
