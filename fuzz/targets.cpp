#include "targets.h"

#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>
#include <string_view>

#include "io/cube_exr.h"
#include "io/environment_io.h"
#include "io/image_io.h"
#include "scene/bvh.h"
#include "scene/mesh.h"
#include "scene/scene.h"
#include "base/error.h"

namespace prism::fuzz {
namespace {

std::filesystem::path gSceneBase = ".";
std::filesystem::path gTempDir;

void removeTempDir() {
  std::error_code ec;
  if (!gTempDir.empty()) std::filesystem::remove_all(gTempDir, ec);
}

// The input as a file named input.EXT in this process's own temporary directory.
std::filesystem::path writeInput(std::span<const uint8_t> bytes, const char* ext) {
  if (gTempDir.empty()) {
    std::string dir = (std::filesystem::temp_directory_path() / "prism_fuzz_XXXXXX").string();
    if (!::mkdtemp(dir.data())) {
      std::perror("prism fuzz: mkdtemp");
      std::abort();
    }
    gTempDir = dir;
    std::atexit(removeTempDir);
  }
  std::filesystem::path file = gTempDir / (std::string("input") + ext);
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(bytes.data()), std::streamsize(bytes.size()));
  out.close();
  if (!out) {
    std::fprintf(stderr, "prism fuzz: cannot write %s\n", file.c_str());
    std::abort();
  }
  return file;
}

template <class F>
void expectOnlyPrismErrors(F&& f) {
  try {
    f();
  } catch (const Error&) {
    // a clear rejection: fine
  }
}

}  // namespace

void setup(const std::filesystem::path& sceneBaseDir) {
  gSceneBase = sceneBaseDir;
  setMaxImagePixels(uint64_t(1) << 16);
}

void scene(std::span<const uint8_t> data) {
  std::string_view text(reinterpret_cast<const char*>(data.data()), data.size());
  expectOnlyPrismErrors([&] {
    Scene s = parseScene(text, "fuzz.json", gSceneBase);
    for (double t : {0.0, 0.37, 1234.5}) {
      (void)probePosition(s, t);
      for (const Object& o : s.objects) {
        (void)objectTransform(o, t);
        (void)objectBounds(s, o, t);
      }
    }
  });
}

void image(std::span<const uint8_t> data) {
  static const char* kExt[] = {".exr", ".hdr", ".png", ".jpg"};
  const char* ext = kExt[data.empty() ? 0 : data[0] % 4];
  const std::filesystem::path file = writeInput(data.empty() ? data : data.subspan(1), ext);
  expectOnlyPrismErrors([&] { (void)readImage(file); });
  expectOnlyPrismErrors([&] { (void)loadEnvironmentFile(file); });
  if (ext == kExt[0]) expectOnlyPrismErrors([&] { (void)readCubeExr(file); });
}

void mesh(std::span<const uint8_t> data) {
  static const char* kExt[] = {".obj", ".gltf", ".glb"};
  const size_t pick = data.empty() ? 0 : data[0] % 3;
  const std::filesystem::path file = writeInput(data.empty() ? data : data.subspan(1), kExt[pick]);
  expectOnlyPrismErrors([&] {
    Mesh m = pick == 0 ? loadObj(file) : loadGltf(file);
    std::vector<gpu::GpuBvhNode> bvh = buildBvh(m);
    SceneGeometry g;
    g.append(m, bvh);
  });
  // The same glTF file as a scene: its materials, cameras, lights and images too (the environment
  // is only named, never read, here), every image decoded as the upload decodes it.
  if (pick != 0)
    expectOnlyPrismErrors([&] {
      const Scene s = loadGltfScene(file, {"environment.hdr", {}});
      for (const TextureImage& t : s.images) expectOnlyPrismErrors([&] { (void)decodeImage(t.encoded, t.extension, t.name); });
    });
}

}  // namespace prism::fuzz
