#include "vk/pipeline.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <mutex>

#include "vk/check.h"
#include "vk/specialize.h"

namespace prism {
namespace {

void makeLayout(const Context& ctx, Program& p, std::initializer_list<const Shader*> shaders) {
  std::vector<VkDescriptorSetLayoutBinding> bindings;
  for (const Shader* s : shaders) {
    if (s->info.pushConstantSize) {
      if (p.pushSize && p.pushSize != s->info.pushConstantSize)
        throw Error(p.name + ": stages disagree on the push-constant size");
      p.pushSize = s->info.pushConstantSize;
      p.pushStages |= s->info.stage;
    }
    for (const auto& b : s->info.bindings) {
      if (b.set != 0) throw Error(s->name + ": only descriptor set 0 is supported");
      auto it = std::find_if(bindings.begin(), bindings.end(),
                             [&](const VkDescriptorSetLayoutBinding& x) { return x.binding == b.binding; });
      if (it != bindings.end()) {
        if (it->descriptorType != b.type) throw Error(p.name + ": binding " + std::to_string(b.binding) + " has two types");
        it->stageFlags |= s->info.stage;
      } else {
        bindings.push_back({b.binding, b.type, 1, VkShaderStageFlags(s->info.stage), nullptr});
        p.bindings.push_back(b);
      }
    }
  }
  if (bindings.size() > kMaxBindings) throw Error(p.name + ": more than " + std::to_string(kMaxBindings) + " bindings");
  VkDescriptorSetLayoutCreateInfo dslci{VK_STRUCTURE_TYPE_DESCRIPTOR_SET_LAYOUT_CREATE_INFO};
  dslci.flags = VK_DESCRIPTOR_SET_LAYOUT_CREATE_PUSH_DESCRIPTOR_BIT_KHR;
  dslci.bindingCount = uint32_t(bindings.size());
  dslci.pBindings = bindings.data();
  VkDescriptorSetLayout dsl;
  VK_CHECK(vkCreateDescriptorSetLayout(ctx.device(), &dslci, nullptr, &dsl));
  p.setLayout = UniqueSetLayout(ctx.device(), dsl);

  VkPushConstantRange range{p.pushStages, 0, p.pushSize};
  VkPipelineLayoutCreateInfo plci{VK_STRUCTURE_TYPE_PIPELINE_LAYOUT_CREATE_INFO};
  plci.setLayoutCount = 1;
  plci.pSetLayouts = &dsl;
  plci.pushConstantRangeCount = p.pushSize ? 1 : 0;
  plci.pPushConstantRanges = &range;
  VkPipelineLayout pl;
  VK_CHECK(vkCreatePipelineLayout(ctx.device(), &plci, nullptr, &pl));
  p.layout = UniquePipelineLayout(ctx.device(), pl);
}

void checkPushSize(const Program& p, uint32_t pushSize) {
  if (p.pushSize != pushSize)
    throw Error(p.name + ": the shader's push-constant block is " + std::to_string(p.pushSize) +
                " bytes, the C++ struct " + std::to_string(pushSize));
}


struct Specialization {
  std::vector<VkSpecializationMapEntry> entries;
  VkSpecializationInfo info{};
  explicit Specialization(const std::vector<uint32_t>& values) {
    for (uint32_t i = 0; i < uint32_t(values.size()); ++i) entries.push_back({i, uint32_t(i * sizeof(uint32_t)), sizeof(uint32_t)});
    info = {uint32_t(entries.size()), entries.data(), values.size() * sizeof(uint32_t), values.data()};
  }
  const VkSpecializationInfo* get() const { return entries.empty() ? nullptr : &info; }
};

using Clock = std::chrono::steady_clock;
double msSince(Clock::time_point t) { return std::chrono::duration<double, std::milli>(Clock::now() - t).count(); }

std::mutex statsMutex;
PipelineCreationStats stats;

void addStats(double specializeMs, double createMs) {
  std::lock_guard lock(statsMutex);
  ++stats.pipelines;
  stats.specializeMs += specializeMs;
  stats.createMs += createMs;
}

std::atomic<bool>& beforeDriver() {
  static std::atomic<bool> on{true};
  return on;
}

// A stage's module and specialization for `constants`. A shader that declares constant ids is
// specialized by SPIRV-Tools into a module of its own (no VkSpecializationInfo; the module may be
// destroyed once the pipeline exists), unless specialization is left to the driver.
class StageCode {
 public:
  StageCode(const Context& ctx, const Shader& shader, const std::vector<uint32_t>& constants) : driver_(constants) {
    module_ = shader.module;
    if (shader.info.specIds.empty()) return;
    if (!specializesBeforeDriver()) {
      info_ = driver_.get();
      return;
    }
    const Clock::time_point start = Clock::now();
    const std::vector<uint32_t> words = specializeSpirv(shader.words, constants, shader.name);
    VkShaderModuleCreateInfo smci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
    smci.codeSize = words.size() * sizeof(uint32_t);
    smci.pCode = words.data();
    VkShaderModule m;
    VK_CHECK(vkCreateShaderModule(ctx.device(), &smci, nullptr, &m));
    owned_ = UniqueShaderModule(ctx.device(), m);
    module_ = m;
    specializeMs_ = msSince(start);
  }
  StageCode(const StageCode&) = delete;
  StageCode& operator=(const StageCode&) = delete;
  VkShaderModule module() const { return module_; }
  const VkSpecializationInfo* specialization() const { return info_; }
  double specializeMs() const { return specializeMs_; }

 private:
  Specialization driver_;
  UniqueShaderModule owned_;
  VkShaderModule module_ = VK_NULL_HANDLE;
  const VkSpecializationInfo* info_ = nullptr;
  double specializeMs_ = 0.0;
};
}  // namespace

void setSpecializeBeforeDriver(bool on) { beforeDriver() = on; }
bool specializesBeforeDriver() { return beforeDriver(); }

PipelineCreationStats pipelineCreationStats() {
  std::lock_guard lock(statsMutex);
  return stats;
}

Program createComputeProgram(const Context& ctx, const Shader& shader, uint32_t pushSize,
                             std::array<uint32_t, 3> localSize, const std::vector<uint32_t>& constants) {
  Program p;
  p.name = shader.name;
  if (shader.info.stage != VK_SHADER_STAGE_COMPUTE_BIT) throw Error(shader.name + " is not a compute shader");
  for (int i = 0; i < 3; ++i) p.localSize[i] = shader.info.localSize[i];
  if (p.localSize != localSize)
    throw Error(shader.name + ": workgroup size " + std::to_string(p.localSize[0]) + "x" + std::to_string(p.localSize[1]) +
                "x" + std::to_string(p.localSize[2]) + " differs from the size the C++ side dispatches with");
  makeLayout(ctx, p, {&shader});
  checkPushSize(p, pushSize);
  VkComputePipelineCreateInfo cpci{VK_STRUCTURE_TYPE_COMPUTE_PIPELINE_CREATE_INFO};
  cpci.stage = {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO};
  cpci.stage.stage = VK_SHADER_STAGE_COMPUTE_BIT;
  const StageCode code(ctx, shader, constants);
  cpci.stage.module = code.module();
  cpci.stage.pName = "main";
  cpci.stage.pSpecializationInfo = code.specialization();
  cpci.layout = p.layout;
  VkPipeline pipe;
  const Clock::time_point start = Clock::now();
  VK_CHECK(vkCreateComputePipelines(ctx.device(), VK_NULL_HANDLE, 1, &cpci, nullptr, &pipe));
  addStats(code.specializeMs(), msSince(start));
  p.pipeline = UniquePipeline(ctx.device(), pipe);
  p.bindPoint = VK_PIPELINE_BIND_POINT_COMPUTE;
  return p;
}

Program createGraphicsProgram(const Context& ctx, const Shader& vertex, const Shader& fragment,
                              const GraphicsState& state, uint32_t pushSize) {
  Program p;
  p.name = vertex.name + "+" + fragment.name;
  if (vertex.info.stage != VK_SHADER_STAGE_VERTEX_BIT || fragment.info.stage != VK_SHADER_STAGE_FRAGMENT_BIT)
    throw Error(p.name + ": expected a vertex and a fragment shader");
  makeLayout(ctx, p, {&vertex, &fragment});
  checkPushSize(p, pushSize);

  VkPipelineShaderStageCreateInfo stages[2] = {{VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO},
                                               {VK_STRUCTURE_TYPE_PIPELINE_SHADER_STAGE_CREATE_INFO}};
  // Both stages see the constants (a stage's entries for ids it does not declare are ignored).
  const StageCode vertexCode(ctx, vertex, state.fragmentConstants), fragmentCode(ctx, fragment, state.fragmentConstants);
  stages[0].stage = VK_SHADER_STAGE_VERTEX_BIT;
  stages[0].module = vertexCode.module();
  stages[0].pName = "main";
  stages[0].pSpecializationInfo = vertexCode.specialization();
  stages[1].stage = VK_SHADER_STAGE_FRAGMENT_BIT;
  stages[1].module = fragmentCode.module();
  stages[1].pName = "main";
  stages[1].pSpecializationInfo = fragmentCode.specialization();

  VkPipelineVertexInputStateCreateInfo vertexInput{VK_STRUCTURE_TYPE_PIPELINE_VERTEX_INPUT_STATE_CREATE_INFO};
  VkPipelineInputAssemblyStateCreateInfo assembly{VK_STRUCTURE_TYPE_PIPELINE_INPUT_ASSEMBLY_STATE_CREATE_INFO};
  assembly.topology = VK_PRIMITIVE_TOPOLOGY_TRIANGLE_LIST;
  VkPipelineViewportStateCreateInfo viewport{VK_STRUCTURE_TYPE_PIPELINE_VIEWPORT_STATE_CREATE_INFO};
  viewport.viewportCount = 1;
  viewport.scissorCount = 1;
  VkPipelineRasterizationStateCreateInfo raster{VK_STRUCTURE_TYPE_PIPELINE_RASTERIZATION_STATE_CREATE_INFO};
  raster.polygonMode = VK_POLYGON_MODE_FILL;
  raster.cullMode = state.cull;
  raster.frontFace = VK_FRONT_FACE_COUNTER_CLOCKWISE;
  raster.lineWidth = 1.0f;
  VkPipelineMultisampleStateCreateInfo multisample{VK_STRUCTURE_TYPE_PIPELINE_MULTISAMPLE_STATE_CREATE_INFO};
  multisample.rasterizationSamples = VK_SAMPLE_COUNT_1_BIT;
  VkPipelineDepthStencilStateCreateInfo depth{VK_STRUCTURE_TYPE_PIPELINE_DEPTH_STENCIL_STATE_CREATE_INFO};
  depth.depthTestEnable = state.depthTest;
  depth.depthWriteEnable = state.depthWrite;
  depth.depthCompareOp = state.depthCompare;
  std::vector<VkPipelineColorBlendAttachmentState> blends(state.colorFormats.size());
  for (auto& b : blends) {
    b.colorWriteMask = 0xf;
    if (!state.blendOver) continue;
    b.blendEnable = VK_TRUE;
    b.srcColorBlendFactor = b.srcAlphaBlendFactor = VK_BLEND_FACTOR_ONE;
    b.dstColorBlendFactor = b.dstAlphaBlendFactor = VK_BLEND_FACTOR_ONE_MINUS_SRC_ALPHA;
    b.colorBlendOp = b.alphaBlendOp = VK_BLEND_OP_ADD;
  }
  VkPipelineColorBlendStateCreateInfo blend{VK_STRUCTURE_TYPE_PIPELINE_COLOR_BLEND_STATE_CREATE_INFO};
  blend.attachmentCount = uint32_t(blends.size());
  blend.pAttachments = blends.data();
  VkDynamicState dynamics[] = {VK_DYNAMIC_STATE_VIEWPORT, VK_DYNAMIC_STATE_SCISSOR};
  VkPipelineDynamicStateCreateInfo dynamic{VK_STRUCTURE_TYPE_PIPELINE_DYNAMIC_STATE_CREATE_INFO};
  dynamic.dynamicStateCount = 2;
  dynamic.pDynamicStates = dynamics;
  VkPipelineRenderingCreateInfo rendering{VK_STRUCTURE_TYPE_PIPELINE_RENDERING_CREATE_INFO};
  rendering.colorAttachmentCount = uint32_t(state.colorFormats.size());
  rendering.pColorAttachmentFormats = state.colorFormats.data();
  rendering.depthAttachmentFormat = state.depthFormat;

  VkGraphicsPipelineCreateInfo gpci{VK_STRUCTURE_TYPE_GRAPHICS_PIPELINE_CREATE_INFO, &rendering};
  gpci.stageCount = 2;
  gpci.pStages = stages;
  gpci.pVertexInputState = &vertexInput;
  gpci.pInputAssemblyState = &assembly;
  gpci.pViewportState = &viewport;
  gpci.pRasterizationState = &raster;
  gpci.pMultisampleState = &multisample;
  gpci.pDepthStencilState = &depth;
  gpci.pColorBlendState = &blend;
  gpci.pDynamicState = &dynamic;
  gpci.layout = p.layout;
  VkPipeline pipe;
  const Clock::time_point start = Clock::now();
  VK_CHECK(vkCreateGraphicsPipelines(ctx.device(), VK_NULL_HANDLE, 1, &gpci, nullptr, &pipe));
  addStats(vertexCode.specializeMs() + fragmentCode.specializeMs(), msSince(start));
  p.pipeline = UniquePipeline(ctx.device(), pipe);
  p.bindPoint = VK_PIPELINE_BIND_POINT_GRAPHICS;
  return p;
}

void bindProgram(const Context& ctx, VkCommandBuffer cmd, const Program& program, std::initializer_list<Bind> binds,
                 std::span<const Bind> shared) {
  vkCmdBindPipeline(cmd, program.bindPoint, program.pipeline);
  if (program.bindings.empty()) return;
  // Recorded for every pass and draw of every frame: fixed-size arrays, no allocation.
  std::array<VkWriteDescriptorSet, kMaxBindings> writes;
  std::array<VkDescriptorBufferInfo, kMaxBindings> bufferInfos;
  std::array<VkDescriptorImageInfo, kMaxBindings> imageInfos;
  for (size_t i = 0; i < program.bindings.size(); ++i) {
    const ShaderBinding& sb = program.bindings[i];
    const Bind* given = nullptr;
    auto consider = [&](const Bind& b) {
      if (b.binding != sb.binding) return;
      if (given) throw Error(program.name + ": binding " + std::to_string(sb.binding) + " given twice");
      given = &b;
    };
    for (const Bind& b : binds) consider(b);
    for (const Bind& b : shared) consider(b);
    if (!given) throw Error(program.name + ": binding " + std::to_string(sb.binding) + " was not given");
    VkWriteDescriptorSet w{VK_STRUCTURE_TYPE_WRITE_DESCRIPTOR_SET};
    w.dstBinding = sb.binding;
    w.descriptorCount = 1;
    w.descriptorType = sb.type;
    bool isBuffer = sb.type == VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER || sb.type == VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    if (isBuffer != (given->buffer != VK_NULL_HANDLE))
      throw Error(program.name + ": binding " + std::to_string(sb.binding) + " was given the wrong kind of resource");
    if (isBuffer) {
      bufferInfos[i] = {given->buffer, 0, VK_WHOLE_SIZE};
      w.pBufferInfo = &bufferInfos[i];
    } else {
      imageInfos[i] = {given->sampler, given->view, given->layout};
      w.pImageInfo = &imageInfos[i];
    }
    writes[i] = w;
  }
  ctx.cmdPushDescriptorSet(cmd, program.bindPoint, program.layout, 0, uint32_t(program.bindings.size()), writes.data());
}

}  // namespace prism
