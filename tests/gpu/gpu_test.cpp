#include "gpu/gpu_test.h"

#include <algorithm>
#include <cmath>

#include "io/paths.h"

namespace prism::test {

void GpuTest::SetUp() {
  ContextOptions options;
  options.validation = true;
  options.syncValidation = true;
  ctx = std::make_unique<Context>(options);
  runner = std::make_unique<CommandRunner>(*ctx);
}

Shader loadTestShader(const Context& ctx, const std::string& name) {
  return loadShaderFile(ctx, std::filesystem::path(PRISM_TEST_SHADER_DIR) / (name + ".spv"));
}

void GpuTest::TearDown() {
  if (!ctx) return;
  runner.reset();
  vkDeviceWaitIdle(ctx->device());
  EXPECT_EQ(ctx->validationErrors(), 0u) << "validation errors:\n"
                                         << [&] {
                                              std::string all;
                                              for (const auto& m : ctx->validationMessages()) all += m + "\n";
                                              return all;
                                            }();
}

std::vector<std::pair<std::string, Scene>> shippedScenes() {
  std::vector<std::pair<std::string, Scene>> scenes;
  for (const char* name : {"dynamic", "classic", "local", "materials", "meshes", "textured"})
    scenes.emplace_back(name, loadScene(assetDirectory() / "scenes" / (std::string(name) + ".json")));
  return scenes;
}

void blendMaterial(Scene& scene, const std::string& name, float alpha) {
  bool found = false;
  for (Material& m : scene.materials)
    if (m.name == name) {
      m.alphaMode = Material::AlphaMode::Blend;
      m.alpha = alpha;
      found = true;
    }
  EXPECT_TRUE(found) << "no material " << name;
}

ValuesApart valuesApart(const ImageData& a, const ImageData& b) {
  EXPECT_EQ(a.pixels.size(), b.pixels.size());
  ValuesApart r;
  for (size_t i = 0; i < std::min(a.pixels.size(), b.pixels.size()); ++i) {
    const float x = a.pixels[i], y = b.pixels[i];
    r.count += x != y;
    r.worstRelative = std::max(r.worstRelative, std::abs(x - y) / std::max(std::abs(y), 1e-3f));
  }
  return r;
}

void expectWithinRounding(const ImageData& a, const ImageData& b) {
  const ValuesApart r = valuesApart(a, b);
  EXPECT_LE(r.worstRelative, 1.0f / 512.0f) << "two of fp16's steps at most";
  EXPECT_LE(r.count, a.pixels.size() / 1000) << "of " << a.pixels.size() << " channel values";
}

}  // namespace prism::test

int main(int argc, char** argv) {
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
