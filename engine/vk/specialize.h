// Specialization constants applied to a SPIR-V module before the driver sees it (SPIRV-Tools):
// the constants' values are set and frozen, what they fold to is folded, and the branches and
// functions they make dead are removed. The result needs no VkSpecializationInfo.
//
// Why: lavapipe (Mesa 22.3) inlines and optimizes the whole module before the constants remove
// anything, so every variant of the shading pass's uber-shader cost ~5 s to create; the module
// specialized here takes a few milliseconds (docs/BENCHMARKS.md, "Pipelines specialized before the driver"). On a GPU
// the driver gets the smaller module too. The values are the same either way (Vulkan's
// specialization is substitution; the passes here change no arithmetic).
#pragma once
#include <cstdint>
#include <span>
#include <string>
#include <vector>

namespace prism {

// constant_id i takes constants[i]; ids the module does not declare are ignored. Throws
// prism::Error naming `name` when SPIRV-Tools cannot process the module.
std::vector<uint32_t> specializeSpirv(std::span<const uint32_t> words, std::span<const uint32_t> constants,
                                      const std::string& name);

}  // namespace prism
