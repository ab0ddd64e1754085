// A guard in front of the OpenEXR library, which allocates whatever a header promises before it
// finds out that the file does not hold it.
#pragma once
#include <filesystem>

namespace prism {

// Throws prism::Error "<file>: corrupt OpenEXR header: ..." when an OpenEXR file's header promises
// more than the file holds: an attribute longer than the rest of the file, a data window of more
// than maxImagePixels() pixels, an offset table larger than the file. OpenEXR allocates what a
// header says before it finds out (a string attribute claiming 2 GB is read as one). readImage
// (for .exr), readCubeExr and isCubeExr check first. Files that are not OpenEXR pass.
void checkExrHeader(const std::filesystem::path& path);

}  // namespace prism
