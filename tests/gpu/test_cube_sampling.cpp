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

TEST_F(GpuTest, SamplerAgreesWithTheCubeTableAtEveryTexel) {
  for (uint32_t n : {1u, 2u, 7u, 16u}) {
    SCOPED_TRACE("face size " + std::to_string(n));
    prism::ImageDesc d;
    d.format = VK_FORMAT_R32_UINT;
    d.width = d.height = n;
    d.cube = true;
    d.usage = VK_IMAGE_USAGE_SAMPLED_BIT | VK_IMAGE_USAGE_TRANSFER_DST_BIT;
    prism::Image cube = prism::createImage(*ctx, d);
    std::vector<uint32_t> ids(6 * n * n);
    std::iota(ids.begin(), ids.end(), 0u);  // layer-major, row-major: id = face*n*n + j*n + i
    prism::ImageState read{VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_SAMPLED_READ_BIT,
                           VK_IMAGE_LAYOUT_SHADER_READ_ONLY_OPTIMAL};
    prism::uploadImage(*ctx, *runner, cube, std::as_bytes(std::span(ids)), read);
    prism::UniqueSampler sampler =
        prism::createSampler(*ctx, {VK_FILTER_NEAREST, VK_SAMPLER_MIPMAP_MODE_NEAREST});

    prism::Program program = prism::createComputeProgram(*ctx, prism::loadShader(*ctx, "test_cube_lookup.comp"),
                                                         sizeof(glm::uvec4), {PRISM_TEST_GROUP, 1, 1});
    prism::Buffer out = prism::createBuffer(*ctx, ids.size() * 4, VK_BUFFER_USAGE_STORAGE_BUFFER_BIT, prism::MemoryUse::Readback);
    VkCommandBuffer cmd = runner->begin();
    prism::bindProgram(*ctx, cmd, program,
                       {prism::Bind::sampled(PRISM_BIND_PROBE, cube.view, sampler), prism::Bind::buf(PRISM_BIND_TARGET, out.buffer)});
    prism::pushConstants(cmd, program, glm::uvec4(n, 0u, 0u, 0u));
    vkCmdDispatch(cmd, prism::groupCount(uint32_t(ids.size()), PRISM_TEST_GROUP), 1, 1);
    prism::pipelineBarrier(cmd,
                           {prism::bufferBarrier(out.buffer, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT,
                                                 VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT, VK_PIPELINE_STAGE_2_HOST_BIT,
                                                 VK_ACCESS_2_HOST_READ_BIT)},
                           {});
    runner->submitAndWait();
    const auto* got = static_cast<const uint32_t*>(out.mapped);
    for (uint32_t k = 0; k < ids.size(); ++k) ASSERT_EQ(got[k], k) << "texel id " << k;
  }
}
