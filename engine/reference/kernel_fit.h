// The fixed-kernel prefilter's taps, fitted offline (in the spirit of Manson & Sloan 2016): per
// (level count M, level l), K directions in the frame of R (z = R), each with an LOD offset and a
// weight. The GPU evaluates sum_k w_k * source(frame(R) * dir_k, lodOffset_k + log2(sourceSize)).
//
// Fit: directions and LODs start as K GGX importance samples (Hammersley) with Krivanek & Colbert's
// per-sample LOD; the weights are then solved by least squares (sum of weights fixed to 1, ridge
// towards the importance weights) so that the kernel, applied to a training environment's box mip
// chain with the GPU's trilinear filtering, matches the CPU reference prefilter at many R. The LOD
// offsets and directions are not optimised (left for later: a non-linear fit).
#pragma once
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "io/cube_sampling.h"

namespace prism::reference {

struct KernelTap {
  glm::vec3 dir;     // unit, z = R
  float lodOffset;   // LOD relative to log2(source face size)
  float weight;
};

struct KernelLevel {
  float roughness = 0.0f;
  std::vector<KernelTap> taps;
  double trainingErrorBefore = 0.0, trainingErrorAfter = 0.0;  // relative RMSE on the training set
};

struct KernelTable {
  uint32_t tapCount = 0;
  std::string training;  // what it was fitted on
  // levels[M][l] for l = 1 .. M - 1 (index l - 1): the kernels for a chain of M levels.
  std::map<uint32_t, std::vector<KernelLevel>> levels;
};

// Trilinear sample of a mip chain (bilinear seamless per level, linear between levels; lod clamped).
glm::vec4 sampleCubeLod(const CubeMips& mips, glm::vec3 dir, float lod);

// The kernel before fitting: importance-sample directions, LODs and normalized n.l weights.
KernelLevel initialKernel(float roughness, uint32_t taps);
// Refits the weights of `kernel` on `training` (its box chain) against the reference at `directions`
// output directions. Returns the relative RMSE (rgb, over the directions) before and after.
// `training` holds the environment at several resolutions.
std::pair<double, double> fitKernelWeights(KernelLevel& kernel, const std::vector<CubeImage>& training,
                                           uint32_t directions);

// Applies a kernel to a mip chain at direction R, as the GPU does.
glm::vec3 applyKernel(const KernelLevel& kernel, const CubeMips& source, glm::vec3 R);

KernelTable fitKernelTable(const std::vector<CubeImage>& training, const std::string& trainingName, uint32_t taps,
                           uint32_t minLevels, uint32_t maxLevels, uint32_t directions);
void writeKernelTable(const std::filesystem::path& path, const KernelTable& table);
KernelTable readKernelTable(const std::filesystem::path& path);

}  // namespace prism::reference
