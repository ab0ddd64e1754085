// Reflection of the compiled shaders: workgroup sizes and push-constant sizes agree with the
// shared header, and descriptor bindings come out with the right types.
#include <gtest/gtest.h>

#include <fstream>

#include "shared.h"
#include "vk/check.h"
#include "vk/shader.h"
#include "vk/specialize.h"

namespace {

prism::ShaderInfo reflectFile(const std::string& name) {
  std::ifstream f(std::filesystem::path(PRISM_SHADER_DIR) / (name + ".spv"), std::ios::binary | std::ios::ate);
  EXPECT_TRUE(f.good()) << name;
  std::vector<uint32_t> words(size_t(f.tellg()) / 4);
  f.seekg(0);
  f.read(reinterpret_cast<char*>(words.data()), std::streamsize(words.size() * 4));
  return prism::reflectSpirv(words, name);
}

VkDescriptorType typeOf(const prism::ShaderInfo& info, uint32_t binding) {
  for (const auto& b : info.bindings)
    if (b.binding == binding) return b.type;
  return VK_DESCRIPTOR_TYPE_MAX_ENUM;
}

}  // namespace

TEST(SpirvReflect, ProbeRender) {
  prism::ShaderInfo info = reflectFile("probe_render.comp");
  EXPECT_EQ(info.stage, VK_SHADER_STAGE_COMPUTE_BIT);
  EXPECT_EQ(info.localSize[0], uint32_t(PRISM_PROBE_GROUP));
  EXPECT_EQ(info.localSize[1], uint32_t(PRISM_PROBE_GROUP));
  EXPECT_EQ(info.localSize[2], 1u);
  EXPECT_EQ(info.pushConstantSize, sizeof(prism::gpu::ProbePush));
  EXPECT_EQ(typeOf(info, PRISM_BIND_FRAME), VK_DESCRIPTOR_TYPE_UNIFORM_BUFFER);
  for (uint32_t b : {PRISM_BIND_OBJECTS, PRISM_BIND_VERTICES, PRISM_BIND_TRIANGLES, PRISM_BIND_BVH, PRISM_BIND_TLAS, PRISM_BIND_TLAS_OBJECTS})
    EXPECT_EQ(typeOf(info, b), VK_DESCRIPTOR_TYPE_STORAGE_BUFFER) << b;
  EXPECT_EQ(typeOf(info, PRISM_BIND_ENV), VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER);
  EXPECT_EQ(typeOf(info, PRISM_BIND_TARGET), VK_DESCRIPTOR_TYPE_STORAGE_IMAGE);
}

TEST(SpirvReflect, GraphicsStages) {
  prism::ShaderInfo vs = reflectFile("shade.vert"), fs = reflectFile("shade.frag");
  EXPECT_EQ(vs.stage, VK_SHADER_STAGE_VERTEX_BIT);
  EXPECT_EQ(fs.stage, VK_SHADER_STAGE_FRAGMENT_BIT);
  EXPECT_EQ(vs.pushConstantSize, sizeof(prism::gpu::DrawPush));
  EXPECT_EQ(fs.pushConstantSize, sizeof(prism::gpu::DrawPush));
  EXPECT_EQ(typeOf(vs, PRISM_BIND_VERTICES), VK_DESCRIPTOR_TYPE_STORAGE_BUFFER);
  EXPECT_EQ(typeOf(vs, PRISM_BIND_TRIANGLES), VK_DESCRIPTOR_TYPE_MAX_ENUM);  // (drawn indexed: the triangles are the index buffer)
  EXPECT_EQ(typeOf(fs, PRISM_BIND_PROBE), VK_DESCRIPTOR_TYPE_COMBINED_IMAGE_SAMPLER);
}

TEST(SpirvReflect, EveryComputeShaderHasItsHeaderSize) {
  struct Case {
    const char* name;
    uint32_t group, push;
  } cases[] = {{"mip_downsample.comp", PRISM_MIP_GROUP, sizeof(prism::gpu::MipPush)},
               {"tonemap.comp", PRISM_TONEMAP_GROUP, sizeof(prism::gpu::TonemapPush)},
               {"probe_render.comp", PRISM_PROBE_GROUP, sizeof(prism::gpu::ProbePush)},
               {"probe_render_uniform.comp", PRISM_PROBE_GROUP, sizeof(prism::gpu::ProbePush)},
               {"prefilter.comp", PRISM_PREFILTER_GROUP, sizeof(prism::gpu::PrefilterPush)},
               {"cube_moments.comp", PRISM_MIP_GROUP, sizeof(prism::gpu::MipPush)},
               {"cube_cells.comp", PRISM_MIP_GROUP, sizeof(prism::gpu::MipPush)},
               {"bright_split.comp", PRISM_BRIGHT_GROUP, sizeof(prism::gpu::BrightPush)},
               {"sh_project.comp", PRISM_SH_GROUP, sizeof(prism::gpu::ShPush)},
               {"sh_cells.comp", PRISM_SH_GROUP, sizeof(prism::gpu::ShPush)},
               {"brdf_lut.comp", PRISM_LUT_GROUP, sizeof(prism::gpu::LutPush)},
               {"sphere_map.comp", PRISM_SPHERE_GROUP, sizeof(prism::gpu::SpherePush)},
               {"reference.comp", PRISM_REFERENCE_GROUP, sizeof(prism::gpu::ReferencePush)},
               {"clock_probe.comp", PRISM_TEST_GROUP, sizeof(prism::gpu::ClockPush)},
               {"floor.comp", PRISM_FLOOR_GROUP, sizeof(prism::gpu::FloorPush)}};
  // Every compute shader the engine builds has a case here.
  size_t built = 0;
  for (const auto& entry : std::filesystem::directory_iterator(PRISM_SHADER_DIR))
    if (entry.path().string().ends_with(".comp.spv")) ++built;
  EXPECT_EQ(built, std::size(cases)) << "a compute shader in " << PRISM_SHADER_DIR << " has no case here";
  for (const Case& c : cases) {
    prism::ShaderInfo info = reflectFile(c.name);
    EXPECT_EQ(info.localSize[0], c.group) << c.name;
    EXPECT_EQ(info.pushConstantSize, c.push) << c.name;
  }
}

TEST(SpirvReflect, RejectsGarbage) {
  std::vector<uint32_t> junk = {1, 2, 3, 4, 5, 6};
  EXPECT_THROW(prism::reflectSpirv(junk, "junk"), prism::Error);
  std::vector<uint32_t> truncated = {0x07230203u, 0x10000, 0, 10, 0, (9u << 16) | 15u};
  EXPECT_THROW(prism::reflectSpirv(truncated, "truncated"), prism::Error);
}

namespace {

std::vector<uint32_t> readWords(const std::string& name) {
  std::ifstream f(std::filesystem::path(PRISM_SHADER_DIR) / (name + ".spv"), std::ios::binary | std::ios::ate);
  std::vector<uint32_t> words(size_t(f.tellg()) / 4);
  f.seekg(0);
  f.read(reinterpret_cast<char*>(words.data()), std::streamsize(words.size() * 4));
  return words;
}

}  // namespace

TEST(SpirvSpecialize, FreezesTheConstantsAndDropsTheCodeTheyMakeDead) {
  // The shading uber-shader as the plainest variant (an opaque sphere, no shadows, one shape):
  // no constant id is left to the driver, most of the module is gone (the ray tracing, the
  // textures, the glass), and what the pipeline layout is made from still reads the same.
  const std::vector<uint32_t> words = readWords("shade.frag");
  const prism::ShaderInfo info = prism::reflectSpirv(words, "shade.frag");
  ASSERT_FALSE(info.specIds.empty());
  const std::vector<uint32_t> constants = {0u, 1u << PRISM_OBJECT_SPHERE, 0u, 0u, PRISM_SHADOWS_OFF, 0u, 0u, 0u, 1u};
  const std::vector<uint32_t> out = prism::specializeSpirv(words, constants, "shade.frag");
  const prism::ShaderInfo specialized = prism::reflectSpirv(out, "shade.frag");
  EXPECT_TRUE(specialized.specIds.empty());
  EXPECT_LT(out.size() * 3, words.size()) << "specialized " << out.size() << " words of " << words.size();
  EXPECT_EQ(specialized.stage, info.stage);
  EXPECT_EQ(specialized.pushConstantSize, info.pushConstantSize);
  for (const auto& b : specialized.bindings) EXPECT_EQ(typeOf(info, b.binding), b.type) << b.binding;
  // A constant id the module does not declare is ignored, as Vulkan ignores it.
  EXPECT_NO_THROW(prism::specializeSpirv(readWords("tonemap.comp"), constants, "tonemap.comp"));
}

TEST(SpirvSpecialize, RefusesWhatIsNotSpirvNamingTheShader) {
  const std::vector<uint32_t> junk = {0x07230203u, 0x00010600u, 0u, 0xffffffffu, 0u, 0xdeadbeefu};
  try {
    prism::specializeSpirv(junk, std::vector<uint32_t>{1u}, "junk.comp");
    FAIL() << "no error";
  } catch (const prism::Error& e) {
    EXPECT_NE(std::string(e.what()).find("junk.comp"), std::string::npos) << e.what();
  }
}
