// Compute and graphics pipelines whose layouts are derived from shader reflection (one push-
// descriptor set 0 plus one push-constant range), and push-descriptor binding by binding number.
#pragma once
#include <array>
#include <initializer_list>
#include <span>
#include <vector>

#include "vk/check.h"
#include "vk/shader.h"

namespace prism {

// Descriptors one program may use (push descriptors: every binding of set 0).
constexpr size_t kMaxBindings = 32;

struct Program {
  UniqueSetLayout setLayout;
  UniquePipelineLayout layout;
  UniquePipeline pipeline;
  VkPipelineBindPoint bindPoint = VK_PIPELINE_BIND_POINT_COMPUTE;
  VkShaderStageFlags pushStages = 0;
  uint32_t pushSize = 0;
  std::array<uint32_t, 3> localSize{1, 1, 1};
  std::vector<ShaderBinding> bindings;
  std::string name;
};

// Where specialization constants are applied: by SPIRV-Tools before the driver sees the module
// (the default: vk/specialize.h says why), or by the driver through VkSpecializationInfo. For
// comparisons (tests, the bench); set it while no pipeline is being created.
void setSpecializeBeforeDriver(bool on);
bool specializesBeforeDriver();

// What creating pipelines has cost this process so far (every context, both kinds; host clock):
// the SPIRV-Tools specialization and the driver's vkCreate*Pipelines. For the bench's startup part.
struct PipelineCreationStats {
  uint64_t pipelines = 0;
  double specializeMs = 0.0;
  double createMs = 0.0;
};
PipelineCreationStats pipelineCreationStats();

// `pushSize` is sizeof the C++ push struct and `localSize` the workgroup size the C++ side divides
// dispatches by: both are checked against the SPIR-V (a mismatch throws, naming the shader).
// `constants`: specialization constants, constant_id i takes constants[i] (ids a shader does not
// declare are ignored).
Program createComputeProgram(const Context& ctx, const Shader& shader, uint32_t pushSize,
                             std::array<uint32_t, 3> localSize, const std::vector<uint32_t>& constants = {});

struct GraphicsState {
  std::vector<VkFormat> colorFormats;
  VkFormat depthFormat = VK_FORMAT_UNDEFINED;
  bool depthTest = false;
  bool depthWrite = false;
  VkCompareOp depthCompare = VK_COMPARE_OP_GREATER_OR_EQUAL;  // reversed-Z: 1 near, 0 far
  VkCullModeFlags cull = VK_CULL_MODE_BACK_BIT;
  bool blendOver = false;  // premultiplied "over": colour = src + (1 - src alpha) dst (alpha alike)
  // Specialization constants of the fragment shader (and of the vertex shader, where it declares
  // the same ids): constant_id i takes fragmentConstants[i].
  std::vector<uint32_t> fragmentConstants;
};

// Vertex input is pulled from storage buffers by the vertex shader: no vertex attributes.
Program createGraphicsProgram(const Context& ctx, const Shader& vertex, const Shader& fragment,
                              const GraphicsState& state, uint32_t pushSize);

// One descriptor for vkCmdPushDescriptorSetKHR; its type comes from the program's reflection.
struct Bind {
  uint32_t binding;
  VkBuffer buffer = VK_NULL_HANDLE;
  VkImageView view = VK_NULL_HANDLE;
  VkSampler sampler = VK_NULL_HANDLE;
  VkImageLayout layout = VK_IMAGE_LAYOUT_UNDEFINED;

  static Bind buf(uint32_t b, VkBuffer buffer) { return {b, buffer}; }
  static Bind sampled(uint32_t b, VkImageView v, VkSampler s) {
    return {b, VK_NULL_HANDLE, v, s, VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
  }
  static Bind storage(uint32_t b, VkImageView v) { return {b, VK_NULL_HANDLE, v, VK_NULL_HANDLE, VK_IMAGE_LAYOUT_GENERAL}; }
};

// Binds the program's pipeline and pushes its descriptors: `binds` (the pass's own) and `shared`
// (e.g. the scene's). Every binding the shaders use must be given exactly once (else prism::Error
// naming the binding); bindings the shaders do not use are ignored.
void bindProgram(const Context& ctx, VkCommandBuffer cmd, const Program& program, std::initializer_list<Bind> binds,
                 std::span<const Bind> shared = {});

template <class T>
void pushConstants(VkCommandBuffer cmd, const Program& program, const T& value) {
  static_assert(sizeof(T) % 4 == 0);
  if (sizeof(T) != program.pushSize) throw Error("push constant size mismatch for " + program.name);
  vkCmdPushConstants(cmd, program.layout, program.pushStages, 0, sizeof(T), &value);
}

// Groups needed to cover `n` invocations along one axis of size `group`.
inline uint32_t groupCount(uint32_t n, uint32_t group) { return (n + group - 1) / group; }

}  // namespace prism
