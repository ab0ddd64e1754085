// The fuzz targets' bodies, shared by the libFuzzer executables (fuzz_*.cpp, built with
// -DPRISM_FUZZ=ON) and the regression test that replays tests/fuzz-corpus/ in the normal suite
// (tests/unit/test_fuzz_regressions.cpp). Each runs one input: it returns when the input was
// accepted or rejected with prism::Error, and lets anything else escape (another exception, a
// crash, a sanitizer report) for the fuzzer or the test to catch.
#pragma once
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <span>

namespace prism::fuzz {

// Once per process: `sceneBaseDir` resolves the paths in fuzzed scenes (tests/bad/scenes, whose
// ../meshes and ../images are small); image reads are capped at 2^16 pixels so that a header
// promising a huge image is refused before it costs time and memory (the default cap is tested
// elsewhere).
void setup(const std::filesystem::path& sceneBaseDir);

// parseScene on the bytes as JSON; on success every object's transform and bounds at a few times.
void scene(std::span<const uint8_t> data);
// The bytes after the first written to a file whose extension the first byte picks (.exr, .hdr,
// .png, .jpg): readImage, loadEnvironmentFile and, for .exr, readCubeExr.
void image(std::span<const uint8_t> data);
// As image, with .obj, .gltf or .glb: loadObj / loadGltf, then the BVH of what loaded.
void mesh(std::span<const uint8_t> data);

}  // namespace prism::fuzz
