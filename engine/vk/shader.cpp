#include "vk/shader.h"

#include <cstdlib>
#include <fstream>
#include <unordered_map>

#include "vk/check.h"

#ifndef PRISM_SHADER_DIR
#error "PRISM_SHADER_DIR must be defined by the build"
#endif

namespace prism {
namespace {

enum : uint32_t {
  OpEntryPoint = 15, OpExecutionMode = 16, OpTypeInt = 21, OpTypeFloat = 22, OpTypeVector = 23,
  OpTypeMatrix = 24, OpTypeImage = 25, OpTypeSampler = 26, OpTypeSampledImage = 27, OpTypeArray = 28,
  OpTypeRuntimeArray = 29, OpTypeStruct = 30, OpTypePointer = 32, OpConstant = 43, OpSpecConstant = 50, OpVariable = 59, OpExecutionModeId = 331,
  OpDecorate = 71, OpMemberDecorate = 72,
};
enum : uint32_t { DecSpecId = 1, DecBlock = 2, DecBufferBlock = 3, DecArrayStride = 6, DecBinding = 33, DecSet = 34, DecOffset = 35 };
enum : uint32_t { ScUniformConstant = 0, ScUniform = 2, ScPushConstant = 9, ScStorageBuffer = 12 };
enum : uint32_t { ModeLocalSize = 17, ModeLocalSizeId = 38 };

struct Id {
  uint32_t op = 0;
  std::vector<uint32_t> args;  // operands after the result id
  uint32_t binding = ~0u, set = ~0u, arrayStride = 0;
  bool block = false, bufferBlock = false;
  std::unordered_map<uint32_t, uint32_t> memberOffset;
};

std::filesystem::path& shaderDirectoryOverride() {
  static std::filesystem::path dir;
  return dir;
}

}  // namespace

ShaderInfo reflectSpirv(std::span<const uint32_t> w, const std::string& name) {
  auto fail = [&](const std::string& why) { return Error("shader " + name + ": " + why); };
  if (w.size() < 5 || w[0] != 0x07230203u) throw fail("not a SPIR-V binary");
  const uint32_t bound = w[3];
  std::vector<Id> ids(bound);
  ShaderInfo info;
  std::vector<uint32_t> variables;
  std::vector<uint32_t> localSizeIds;  // LocalSizeId operands, resolved once constants are known

  for (size_t i = 5; i < w.size();) {
    uint32_t op = w[i] & 0xffffu, count = w[i] >> 16;
    if (count == 0 || i + count > w.size()) throw fail("truncated SPIR-V");
    const uint32_t* a = &w[i + 1];
    auto id = [&](uint32_t v) -> Id& {
      if (v >= bound) throw fail("SPIR-V id out of range");
      return ids[v];
    };
    switch (op) {
      case OpEntryPoint:
        switch (a[0]) {
          case 0: info.stage = VK_SHADER_STAGE_VERTEX_BIT; break;
          case 4: info.stage = VK_SHADER_STAGE_FRAGMENT_BIT; break;
          case 5: info.stage = VK_SHADER_STAGE_COMPUTE_BIT; break;
          default: throw fail("unsupported execution model");
        }
        break;
      case OpExecutionMode:
        if (a[1] == ModeLocalSize && count >= 6) {
          info.localSize[0] = a[2];
          info.localSize[1] = a[3];
          info.localSize[2] = a[4];
        }
        break;
      case OpDecorate: {
        Id& t = id(a[0]);
        if (a[1] == DecSpecId) info.specIds.push_back(a[2]);
        if (a[1] == DecBinding) t.binding = a[2];
        if (a[1] == DecSet) t.set = a[2];
        if (a[1] == DecBlock) t.block = true;
        if (a[1] == DecBufferBlock) t.bufferBlock = true;
        if (a[1] == DecArrayStride) t.arrayStride = a[2];
        break;
      }
      case OpMemberDecorate:
        if (a[2] == DecOffset) id(a[0]).memberOffset[a[1]] = a[3];
        break;
      case OpTypeInt: case OpTypeFloat: case OpTypeVector: case OpTypeMatrix: case OpTypeImage:
      case OpTypeSampler: case OpTypeSampledImage: case OpTypeArray: case OpTypeRuntimeArray:
      case OpTypeStruct: case OpTypePointer: {
        Id& t = id(a[0]);
        t.op = op;
        t.args.assign(a + 1, a + count - 1);
        break;
      }
      case OpExecutionModeId:
        if (a[1] == ModeLocalSizeId && count >= 6) localSizeIds = {a[2], a[3], a[4]};
        break;
      case OpConstant: case OpSpecConstant: {
        Id& t = id(a[1]);
        t.op = op;
        t.args.assign(a + 2, a + count - 1);
        break;
      }
      case OpVariable: {
        Id& t = id(a[1]);
        t.op = op;
        t.args = {a[0], a[2]};  // pointer type, storage class
        variables.push_back(a[1]);
        break;
      }
      default: break;
    }
    i += count;
  }

  for (size_t k = 0; k < localSizeIds.size(); ++k) {
    const Id& c = ids.at(localSizeIds[k]);
    if (c.op != OpConstant && c.op != OpSpecConstant) throw fail("LocalSizeId does not name a constant");
    info.localSize[k] = c.args.at(0);
  }

  // Byte size of a type as laid out by its decorations (enough for push-constant blocks).
  auto sizeOf = [&](auto&& self, uint32_t t) -> uint32_t {
    const Id& ty = ids.at(t);
    switch (ty.op) {
      case OpTypeInt: case OpTypeFloat: return ty.args.at(0) / 8;
      case OpTypeVector: return self(self, ty.args.at(0)) * ty.args.at(1);
      case OpTypeMatrix: {
        uint32_t col = self(self, ty.args.at(0));
        return (col > 8 ? 16 : col) * ty.args.at(1);
      }
      case OpTypeArray: {
        uint32_t len = ids.at(ty.args.at(1)).args.at(0);
        uint32_t stride = ty.arrayStride ? ty.arrayStride : self(self, ty.args.at(0));
        return stride * len;
      }
      case OpTypeStruct: {
        uint32_t size = 0;
        for (uint32_t m = 0; m < ty.args.size(); ++m) {
          auto it = ty.memberOffset.find(m);
          uint32_t off = it == ty.memberOffset.end() ? 0 : it->second;
          size = std::max(size, off + self(self, ty.args[m]));
        }
        return size;
      }
      default: throw fail("cannot size a type in a push-constant block");
    }
  };

  for (uint32_t v : variables) {
    const Id& var = ids[v];
    uint32_t storage = var.args[1];
    const Id& ptr = ids.at(var.args[0]);
    uint32_t pointee = ptr.args.at(1);
    if (storage == ScPushConstant) {
      info.pushConstantSize = sizeOf(sizeOf, pointee);
      continue;
    }
    if (storage != ScUniformConstant && storage != ScUniform && storage != ScStorageBuffer) continue;
    uint32_t t = pointee;
    while (ids.at(t).op == OpTypeArray || ids.at(t).op == OpTypeRuntimeArray) t = ids[t].args.at(0);
    const Id& ty = ids[t];
    VkDescriptorType type;
    if (storage == ScStorageBuffer) type = VK_DESCRIPTOR_TYPE_STORAGE_BUFFER;
    else if (storage == ScUniform) type = ty.bufferBlock ? VK_DESCRIPTOR_TYPE_STORAGE_BUFFER : VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER;
    else if (ty.op == OpTypeSampledImage) type = VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER;
    else if (ty.op == OpTypeImage) type = ty.args.at(5) == 2 ? VK_DESCRIPTOR_TYPE_STORAGE_IMAGE : VK_DESCRIPTOR_TYPE_SAMPLED_IMAGE;
    else if (ty.op == OpTypeSampler) type = VK_DESCRIPTOR_TYPE_SAMPLER;
    else continue;
    if (var.binding == ~0u) throw fail("a resource variable has no binding decoration");
    info.bindings.push_back({var.set == ~0u ? 0 : var.set, var.binding, type});
  }
  if (info.stage == VK_SHADER_STAGE_ALL) throw fail("no entry point");
  return info;
}

void setShaderDirectory(const std::filesystem::path& dir) { shaderDirectoryOverride() = dir; }

std::filesystem::path shaderDirectory() {
  if (!shaderDirectoryOverride().empty()) return shaderDirectoryOverride();
  if (const char* env = std::getenv("PRISM_SHADER_DIR"); env && *env) return env;
  return PRISM_SHADER_DIR;
}

Shader createShader(const Context& ctx, const std::string& name, std::span<const uint32_t> words) {
  Shader s;
  s.name = name;
  s.info = reflectSpirv(words, name);
  VkShaderModuleCreateInfo smci{VK_STRUCTURE_TYPE_SHADER_MODULE_CREATE_INFO};
  smci.codeSize = words.size_bytes();
  smci.pCode = words.data();
  VkShaderModule m;
  VK_CHECK(vkCreateShaderModule(ctx.device(), &smci, nullptr, &m));
  s.module = UniqueShaderModule(ctx.device(), m);
  s.words.assign(words.begin(), words.end());
  return s;
}

Shader loadShader(const Context& ctx, const std::string& name) { return loadShaderFile(ctx, shaderDirectory() / (name + ".spv")); }

Shader loadShaderFile(const Context& ctx, const std::filesystem::path& path) {
  const std::string name = path.stem().string();  // "probe_render.comp" for probe_render.comp.spv
  std::ifstream f(path, std::ios::binary | std::ios::ate);
  if (!f) throw Error("cannot open compiled shader " + path.string() + " (set PRISM_SHADER_DIR or rebuild)");
  auto bytes = static_cast<size_t>(f.tellg());
  if (bytes % 4 != 0 || bytes == 0) throw Error("compiled shader " + path.string() + " has a bad size");
  std::vector<uint32_t> words(bytes / 4);
  f.seekg(0);
  f.read(reinterpret_cast<char*>(words.data()), std::streamsize(bytes));
  if (!f) throw Error("cannot read compiled shader " + path.string());
  return createShader(ctx, name, words);
}

}  // namespace prism
