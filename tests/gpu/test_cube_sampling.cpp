// What compute addresses as texel (face, i, j) is what the sampler returns along
// cubeDirection(face, texel center): the shared cube table agrees with lavapipe's sampler.
#include <cstring>
#include <numeric>

#include "cube_map.h"
#include "gpu/gpu_test.h"
#include "shared.h"
#include "vk/barriers.h"
#include "vk/pipeline.h"
#include "vk/resources.h"
#include "vk/transfer.h"

using prism::test::GpuTest;

namespace {

constexpr prism::ImageState kSampled{VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT,
                                     VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};

// An n x n R32_UINT cube whose texel (face, i, j) holds its id face*n*n + j*n + i, ready to sample.
prism::Image idCube(const prism::Context& ctx, prism::CommandRunner& runner, uint32_t n) {
  prism::ImageDesc d;
  d.format = VK_FORMAT_R32_UINT;
  d.width = d.height = n;
  d.cube = true;
  d.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
  prism::Image cube = prism::createImage(ctx, d);
  std::vector<uint32_t> ids(6 * n * n);
  std::iota(ids.begin(), ids.end(), 0u);  // layer-major, row-major
  prism::uploadImage(ctx, runner, cube, std::as_bytes(std::span(ids)), kSampled);
  return cube;
}

// Makes a compute shader's writes to `buffer` visible to the host.
void toHost(VkCommandBuffer cmd, VkBuffer buffer) {
  prism::pipelineBarrier(cmd,
                         {prism::bufferBarrier(buffer, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                                               VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT)},
                         {});
}

}  // namespace

TEST_F(GpuTest, SamplerAgreesWithTheCubeTableAtEveryTexel) {
  for (uint32_t n : {1u, 2u, 7u, 16u}) {
    SCOPED_TRACE("face size " + std::to_string(n));
    prism::Image cube = idCube(*ctx, *runner, n);
    const uint32_t count = 6 * n * n;
    prism::UniqueSampler sampler =
        prism::createSampler(*ctx, {VK_FILTER_NEAREST, VK_SAMPLER_MIPMAP_MODE_NEAREST});

    prism::Program program = prism::createComputeProgram(*ctx, prism::test::loadTestShader(*ctx, "test_cube_lookup.comp"),
                                                         sizeof(glm::uvec4), {PRISM_TEST_GROUP, 1, 1});
    prism::Buffer out = prism::createBuffer(*ctx, count * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, prism::MemoryUse::Readback);
    VkCommandBuffer cmd = runner->begin();
    prism::bindProgram(*ctx, cmd, program,
                       {prism::Bind::sampled(PRISM_BIND_PROBE, cube.view, sampler), prism::Bind::buf(PRISM_BIND_TARGET, out.buffer)});
    prism::pushConstants(cmd, program, glm::uvec4(n, 0u, 0u, 0u));
    vkCmdDispatch(cmd, prism::groupCount(count, PRISM_TEST_GROUP), 1, 1);
    toHost(cmd, out.buffer);
    runner->submitAndWait();
    const auto* got = static_cast<const uint32_t*>(out.mapped);
    for (uint32_t k = 0; k < count; ++k) ASSERT_EQ(got[k], k) << "texel id " << k;
  }
}

TEST_F(GpuTest, SamplerAgreesWithTheCubeTableAtEdgesCornersAndTies) {
  // Directions on exact ties (|x| = |y|, |x| = |y| = |z|), face edges and corners, with tiny and
  // huge components: lavapipe's face choice follows z > y > x like cubeFace, and the texel it
  // returns is the one cubeFaceST points into. Points exactly on a texel boundary inside a face are
  // avoided (nearest filtering may round either way there); on face edges the texel is the edge
  // row or column of the chosen face.
  const uint32_t n = 8;
  prism::Image cube = idCube(*ctx, *runner, n);
  prism::UniqueSampler sampler = prism::createSampler(*ctx, {VK_FILTER_NEAREST, VK_SAMPLER_MIPMAP_MODE_NEAREST});

  std::vector<glm::vec4> dirs;
  const float s = 0.3f, big = 1e20f, tiny = 1e-20f;
  for (float sx : {-1.0f, 1.0f})
    for (float sy : {-1.0f, 1.0f})
      for (float sz : {-1.0f, 1.0f}) {
        dirs.push_back({sx, sy, sz, 0});              // corners: all three tie
        dirs.push_back({sx, sy, sz * s, 0});          // x-y edges
        dirs.push_back({sx * s, sy, sz, 0});          // y-z edges
        dirs.push_back({sx, sy * s, sz, 0});          // x-z edges
        dirs.push_back({sx * big, sy * big, sz * s, 0});
        dirs.push_back({sx * tiny, sy * s * tiny, sz * tiny, 0});
      }
  dirs.push_back({-4, 3, -1, 0});  // the lecture's example (docs/CONVENTIONS.md, *Sources*): -X, (s, t) = (0.375, 0.125)
  std::vector<uint32_t> expected;
  for (const glm::vec4& v : dirs) {
    glm::vec3 dir(v);
    uint32_t f = prism::gpu::cubeFace(dir);
    glm::vec2 st = prism::gpu::cubeFaceST(dir, f) * float(n);
    uint32_t i = std::min(n - 1, uint32_t(st.x)), j = std::min(n - 1, uint32_t(st.y));
    expected.push_back(f * n * n + j * n + i);
  }
  EXPECT_EQ(expected.back(), 1 * n * n + 1 * n + 3) << "lecture example: face -X, texel (3, 1)";

  prism::Buffer in = prism::createBuffer(*ctx, dirs.size() * sizeof(glm::vec4), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                         prism::MemoryUse::Upload);
  std::memcpy(in.mapped, dirs.data(), dirs.size() * sizeof(glm::vec4));
  prism::Buffer out = prism::createBuffer(*ctx, dirs.size() * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, prism::MemoryUse::Readback);
  prism::Program program = prism::createComputeProgram(*ctx, prism::test::loadTestShader(*ctx, "test_cube_dirs.comp"),
                                                       sizeof(glm::uvec4), {PRISM_TEST_GROUP, 1, 1});
  VkCommandBuffer cmd = runner->begin();
  prism::bindProgram(*ctx, cmd, program,
                     {prism::Bind::sampled(PRISM_BIND_PROBE, cube.view, sampler), prism::Bind::buf(PRISM_BIND_SOURCE, in.buffer),
                      prism::Bind::buf(PRISM_BIND_TARGET, out.buffer)});
  prism::pushConstants(cmd, program, glm::uvec4(uint32_t(dirs.size()), 0u, 0u, 0u));
  vkCmdDispatch(cmd, prism::groupCount(uint32_t(dirs.size()), PRISM_TEST_GROUP), 1, 1);
  toHost(cmd, out.buffer);
  runner->submitAndWait();
  const auto* got = static_cast<const uint32_t*>(out.mapped);
  for (size_t k = 0; k < dirs.size(); ++k)
    EXPECT_EQ(got[k], expected[k]) << "direction (" << dirs[k].x << ", " << dirs[k].y << ", " << dirs[k].z
                                   << "): GPU face " << got[k] / (n * n) << ", CPU face " << expected[k] / (n * n);
}

TEST_F(GpuTest, WhatComputeWritesAtATexelIsWhatTheSamplerReturnsForItsDirection) {
  // The other way round: compute stores each texel's own centre direction at (face, i, j) of a
  // storage cube (as the probe render does); the sampler, asked along random directions with
  // nearest filtering, must return the centre of the texel the CPU table puts each direction in.
  const uint32_t n = 16;
  prism::ImageDesc d;
  d.format = VK_FORMAT_R32G32B32A32_SFLOAT;
  d.width = d.height = n;
  d.cube = true;
  d.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_STORAGE_BIT;
  prism::Image cube = prism::createImage(*ctx, d);
  prism::UniqueSampler sampler = prism::createSampler(*ctx, {VK_FILTER_NEAREST, VK_SAMPLER_MIPMAP_MODE_NEAREST});
  std::vector<glm::vec4> dirs;
  uint32_t seed = 12345;
  auto rnd = [&] { return (seed = seed * 1664525u + 1013904223u) / 4294967296.0f * 2.0f - 1.0f; };
  while (dirs.size() < 4000) {
    glm::vec3 v(rnd(), rnd(), rnd());
    if (glm::length(v) < 0.1f) continue;
    // Keep away from texel boundaries inside faces, where nearest filtering may round either way.
    uint32_t f = prism::gpu::cubeFace(v);
    glm::vec2 st = prism::gpu::cubeFaceST(v, f) * float(n);
    glm::vec2 frac = st - glm::floor(st);
    if (glm::any(glm::lessThan(frac, glm::vec2(0.02f))) || glm::any(glm::greaterThan(frac, glm::vec2(0.98f)))) continue;
    dirs.push_back(glm::vec4(v, 0.0f));
  }
  prism::Program write = prism::createComputeProgram(*ctx, prism::test::loadTestShader(*ctx, "test_cube_write.comp"),
                                                     sizeof(glm::uvec4), {PRISM_TEST_GROUP, 1, 1});
  prism::Program sample = prism::createComputeProgram(*ctx, prism::test::loadTestShader(*ctx, "test_cube_sample.comp"),
                                                      sizeof(glm::uvec4), {PRISM_TEST_GROUP, 1, 1});
  prism::Buffer in = prism::createBuffer(*ctx, dirs.size() * 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, prism::MemoryUse::Upload);
  std::memcpy(in.mapped, dirs.data(), dirs.size() * 16);
  prism::Buffer out = prism::createBuffer(*ctx, dirs.size() * 16, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, prism::MemoryUse::Readback);
  VkCommandBuffer cmd = runner->begin();
  prism::pipelineBarrier(cmd, {}, {prism::imageBarrier(cube.image, prism::state::undefined, prism::state::computeWrite)});
  prism::bindProgram(*ctx, cmd, write, {prism::Bind::storage(PRISM_BIND_TARGET, cube.mipViews[0])});
  prism::pushConstants(cmd, write, glm::uvec4(n, 0u, 0u, 0u));
  vkCmdDispatch(cmd, prism::groupCount(6 * n * n, PRISM_TEST_GROUP), 1, 1);
  prism::pipelineBarrier(cmd, {}, {prism::imageBarrier(cube.image, prism::state::computeWrite, kSampled)});
  prism::bindProgram(*ctx, cmd, sample,
                     {prism::Bind::sampled(PRISM_BIND_PROBE, cube.view, sampler), prism::Bind::buf(PRISM_BIND_SOURCE, in.buffer),
                      prism::Bind::buf(PRISM_BIND_TARGET, out.buffer)});
  prism::pushConstants(cmd, sample, glm::uvec4(uint32_t(dirs.size()), 0u, 0u, 0u));
  vkCmdDispatch(cmd, prism::groupCount(uint32_t(dirs.size()), PRISM_TEST_GROUP), 1, 1);
  toHost(cmd, out.buffer);
  runner->submitAndWait();
  const auto* got = static_cast<const glm::vec4*>(out.mapped);
  for (size_t k = 0; k < dirs.size(); ++k) {
    glm::vec3 v(dirs[k]);
    uint32_t f = prism::gpu::cubeFace(v);
    glm::vec2 st = glm::floor(prism::gpu::cubeFaceST(v, f) * float(n));
    glm::vec3 centre = glm::normalize(prism::gpu::cubeDirection(f, (st + 0.5f) / float(n)));
    ASSERT_LT(glm::length(glm::vec3(got[k]) - centre), 1e-5f) << "direction " << k;
  }
}
