// Shared fixture for tests on the Vulkan device: one context per test with validation and
// synchronization validation on; any validation error fails the test that caused it.
#pragma once
#include <gtest/gtest.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "base/host_image.h"
#include "scene/scene.h"
#include "vk/commands.h"
#include "vk/context.h"
#include "vk/shader.h"

namespace prism::test {

// The shipped demo scenes (assets/scenes/*.json), by name, the default demo ("dynamic") first.
std::vector<std::pair<std::string, Scene>> shippedScenes();
// Material `name` of the scene made glTF BLEND with alpha `alpha` (scene files have no alpha).
void blendMaterial(Scene& scene, const std::string& name, float alpha);

// Two images of the same size, value by value: how many differ, and the largest difference relative
// to the second's value (at least 1e-3). Held within llvmpipe's rounding of two pipelines that
// compute the same thing (ExpectWithinRounding: two fp16 steps, at most 0.1 % of the values).
struct ValuesApart {
  size_t count = 0;
  float worstRelative = 0.0f;
};
ValuesApart valuesApart(const ImageData& a, const ImageData& b);
void expectWithinRounding(const ImageData& a, const ImageData& b);

// A test kernel of tests/shaders (built into PRISM_TEST_SHADER_DIR), e.g. "test_fill.comp".
Shader loadTestShader(const Context& ctx, const std::string& name);

class GpuTest : public ::testing::Test {
 protected:
  void SetUp() override;
  void TearDown() override;

  std::unique_ptr<Context> ctx;
  std::unique_ptr<CommandRunner> runner;
};

}  // namespace prism::test
