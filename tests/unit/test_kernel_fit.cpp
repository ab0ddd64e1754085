// The fixed-kernel prefilter's table: what `prism fit-kernel` writes is what is committed, and the
// fit does what it claims (weights sum to 1, never worse than the importance kernel it starts from).
#include <gtest/gtest.h>

#include "io/environment_io.h"
#include "io/paths.h"
#include "reference/kernel_fit.h"
#include "reference/prefilter_reference.h"

namespace ref = prism::reference;

TEST(KernelFit, CommittedTableIsReproducedByTheTool) {
  // Refit the 5-level chain with the tool's defaults (studio, 64 and 32 per face, 512 directions,
  // 32 taps) and compare with assets/kernels/ggx_kernel.json: a stale table fails here.
  ref::KernelTable committed = ref::readKernelTable(prism::defaultKernelTablePath());
  ASSERT_EQ(committed.tapCount, 32u);
  prism::CubeImage training = prism::loadEnvironmentFile(prism::assetDirectory() / "env" / "studio_small_03_1k.hdr").cube;
  std::vector<prism::CubeImage> sizes;
  for (const auto& level : prism::cubeMipChain(training).levels)
    if (level.size == 64 || level.size == 32) sizes.push_back(level);
  ref::KernelTable fresh = ref::fitKernelTable(sizes, "test", 32, 5, 5, 512);
  const auto& a = fresh.levels.at(5);
  const auto& b = committed.levels.at(5);
  ASSERT_EQ(a.size(), b.size());
  for (size_t l = 0; l < a.size(); ++l) {
    ASSERT_EQ(a[l].taps.size(), b[l].taps.size());
    float sum = 0.0f;
    for (size_t k = 0; k < a[l].taps.size(); ++k) {
      EXPECT_NEAR(a[l].taps[k].weight, b[l].taps[k].weight, 1e-5f) << "level " << l + 1 << " tap " << k;
      EXPECT_NEAR(a[l].taps[k].lodOffset, b[l].taps[k].lodOffset, 1e-5f);
      EXPECT_NEAR(glm::length(a[l].taps[k].dir - b[l].taps[k].dir), 0.0f, 1e-6f);
      sum += b[l].taps[k].weight;
    }
    EXPECT_NEAR(sum, 1.0f, 1e-4f) << "weights of level " << l + 1 << " sum to 1 (energy)";
    EXPECT_LE(b[l].trainingErrorAfter, b[l].trainingErrorBefore);
  }
}

TEST(KernelFit, ConstantEnvironmentIsReproducedExactly) {
  // Weights that sum to 1 keep a constant: any kernel from the table, applied on the CPU.
  ref::KernelTable table = ref::readKernelTable(prism::defaultKernelTablePath());
  prism::CubeImage c = prism::makeCube(16);
  for (auto& f : c.faces)
    for (size_t i = 0; i < f.pixels.size(); ++i) f.pixels[i] = 2.0f;
  prism::CubeMips mips = prism::cubeMipChain(c);
  ASSERT_FALSE(table.levels.empty()) << "the shipped kernel table holds no kernels";
  for (const auto& [levels, kernels] : table.levels)
    for (const auto& k : kernels) {
      glm::vec3 v = ref::applyKernel(k, mips, glm::normalize(glm::vec3(0.3f, -0.4f, 0.85f)));
      EXPECT_NEAR(v.x, 2.0f, 2e-4f) << levels << " levels, roughness " << k.roughness;
    }
}
