// SPIR-V loading with a small reflection (niagara's shaders.cpp idea): entry stage, workgroup
// size, push-constant block size and descriptor bindings come from the binary, so pipeline
// layouts are derived, and C++ asserts its push-constant structs and dispatch sizes against them.
#pragma once
#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "vk/context.h"
#include "vk/handle.h"

namespace prism {

struct ShaderBinding {
  uint32_t set = 0;
  uint32_t binding = 0;
  VkDescriptorType type = VK_DESCRIPTOR_TYPE_MAX_ENUM;
};

struct ShaderInfo {
  VkShaderStageFlagBits stage = VK_SHADER_STAGE_ALL;
  uint32_t localSize[3] = {0, 0, 0};  // compute only
  uint32_t pushConstantSize = 0;      // 0: no push-constant block
  std::vector<uint32_t> specIds;      // the constant_ids the module declares
  std::vector<ShaderBinding> bindings;
};

// Throws prism::Error for a binary it cannot read.
ShaderInfo reflectSpirv(std::span<const uint32_t> words, const std::string& name);

struct Shader {
  std::string name;
  UniqueShaderModule module;
  ShaderInfo info;
  std::vector<uint32_t> words;  // the SPIR-V, for specialization (vk/specialize.h)
};

// The directory holding compiled shaders: the one set by setShaderDirectory, else
// $PRISM_SHADER_DIR, else the build tree's (compiled in).
std::filesystem::path shaderDirectory();
// Overrides where loadShader looks from now on (e.g. freshly recompiled shaders for a hot reload);
// an empty path removes the override. Pipelines already created keep their shaders. Not
// thread-safe: call it while no pipeline is being created.
void setShaderDirectory(const std::filesystem::path& dir);
// Loads <shaderDirectory()>/<name>.spv, e.g. loadShader(ctx, "probe_render.comp").
Shader loadShader(const Context& ctx, const std::string& name);
// Loads one compiled shader from a path (e.g. the tests' own kernels, outside shaderDirectory()).
Shader loadShaderFile(const Context& ctx, const std::filesystem::path& spv);
Shader createShader(const Context& ctx, const std::string& name, std::span<const uint32_t> words);

}  // namespace prism
