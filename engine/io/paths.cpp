#include "io/paths.h"

#include "base/error.h"

#include <cstdlib>

#ifndef PRISM_ASSET_DIR
#error "PRISM_ASSET_DIR must be defined by the build"
#endif

namespace prism {

std::filesystem::path assetDirectory() {
  if (const char* env = std::getenv("PRISM_ASSET_DIR"); env && *env) return env;
  return PRISM_ASSET_DIR;
}

std::filesystem::path defaultScenePath() { return assetDirectory() / "scenes" / "dynamic.json"; }

std::filesystem::path defaultGltfEnvironment() { return assetDirectory() / "env" / "studio_small_03_1k.hdr"; }

std::filesystem::path defaultKernelTablePath() { return assetDirectory() / "kernels" / "ggx_kernel.json"; }

void requireDirectory(const std::filesystem::path& dir) {
  std::error_code ec;
  if (!std::filesystem::is_directory(dir, ec)) throw Error(dir.string() + ": no such directory");
}

}  // namespace prism
