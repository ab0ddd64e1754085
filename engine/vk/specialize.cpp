#include "vk/specialize.h"

#include <unordered_map>

#include <spirv-tools/optimizer.hpp>

#include "base/error.h"

namespace prism {

std::vector<uint32_t> specializeSpirv(std::span<const uint32_t> words, std::span<const uint32_t> constants,
                                      const std::string& name) {
  std::unordered_map<uint32_t, std::vector<uint32_t>> values;
  for (uint32_t i = 0; i < uint32_t(constants.size()); ++i) values[i] = {constants[i]};
  std::string messages;
  spvtools::Optimizer opt(SPV_ENV_VULKAN_1_3);
  opt.SetMessageConsumer([&](spv_message_level_t level, const char*, const spv_position_t& at, const char* message) {
    if (level > SPV_MSG_WARNING) return;
    if (!messages.empty()) messages += "; ";
    messages += message;
    messages += " (word " + std::to_string(at.index) + ")";
  });
  // Only passes that remove code the constants make dead: no inlining, no arithmetic rewritten.
  opt.RegisterPass(spvtools::CreateSetSpecConstantDefaultValuePass(values))
      .RegisterPass(spvtools::CreateFreezeSpecConstantValuePass())
      .RegisterPass(spvtools::CreateFoldSpecConstantOpAndCompositePass())
      .RegisterPass(spvtools::CreateDeadBranchElimPass())
      .RegisterPass(spvtools::CreateAggressiveDCEPass(/*preserve_interface=*/true))
      .RegisterPass(spvtools::CreateEliminateDeadFunctionsPass());
  spvtools::OptimizerOptions options;
  options.set_run_validator(false);  // glslang's output, and the validation layer checks the result
  std::vector<uint32_t> out;
  if (!opt.Run(words.data(), words.size(), &out, options))
    throw Error("shader " + name + ": cannot apply its specialization constants" + (messages.empty() ? "" : ": " + messages));
  return out;
}

}  // namespace prism
