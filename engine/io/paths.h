// Where the engine's own files are: absolute paths compiled in by the build, overridable with
// environment variables; never relative to the current directory.
#pragma once
#include <filesystem>

namespace prism {

// assets/ of the source tree, or $PRISM_ASSET_DIR.
std::filesystem::path assetDirectory();
// The default demo scene, assets/scenes/dynamic.json.
std::filesystem::path defaultScenePath();
// The environment a glTF scene is lit by unless the user names one: the studio HDR in assets/env.
std::filesystem::path defaultGltfEnvironment();
// The fixed-kernel prefilter's fitted taps (written by `prism fit-kernel`).
std::filesystem::path defaultKernelTablePath();
// Throws prism::Error naming `dir` unless it is an existing directory.
void requireDirectory(const std::filesystem::path& dir);

}  // namespace prism
