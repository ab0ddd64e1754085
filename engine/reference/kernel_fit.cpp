#include "reference/kernel_fit.h"

#include <cmath>
#include <fstream>
#include <tuple>
#include <nlohmann/json.hpp>
#include <sstream>

#include "base/atomic_file.h"
#include "base/error.h"
#include "cube_map.h"
#include "ggx.h"
#include "reference/prefilter_reference.h"

namespace prism::reference {


glm::vec4 sampleCubeLod(const CubeMips& mips, glm::vec3 dir, float lod) {
  float maxLod = float(mips.levels.size() - 1);
  lod = std::clamp(lod, 0.0f, maxLod);
  uint32_t l0 = uint32_t(std::floor(lod));
  uint32_t l1 = std::min(l0 + 1, uint32_t(maxLod));
  float t = lod - float(l0);
  glm::vec4 a = sampleCube(mips.levels[l0], dir);
  return t == 0.0f ? a : glm::mix(a, sampleCube(mips.levels[l1], dir), t);
}

KernelLevel initialKernel(float roughness, uint32_t taps) {
  KernelLevel k;
  k.roughness = roughness;
  const float a = std::max(roughness * roughness, 1e-4f);
  // Draw Hammersley points until `taps` of them give l above the horizon.
  for (uint32_t n = taps; k.taps.size() < taps; n += taps) {
    k.taps.clear();
    for (uint32_t i = 0; i < n && k.taps.size() < taps; ++i) {
      glm::vec4 hD = gpu::sampleGgx(gpu::hammersley(i, n), a);
      glm::vec3 h(hD);
      glm::vec3 l = 2.0f * h.z * h - glm::vec3(0, 0, 1);
      if (l.z <= 0.0f) continue;
      float pdf = hD.w * 0.25f;
      // Krivanek & Colbert for a source of size 1 (the engine adds log2(size)): not clamped here.
      float omegaS = 1.0f / (float(taps) * pdf), omegaP = float(4.0 * M_PI) / 6.0f;
      k.taps.push_back({glm::normalize(l), 0.5f * std::log2(omegaS / omegaP) + 1.0f, l.z});
    }
  }
  float sum = 0.0f;
  for (auto& t : k.taps) sum += t.weight;
  for (auto& t : k.taps) t.weight /= sum;
  return k;
}

glm::vec3 applyKernel(const KernelLevel& kernel, const CubeMips& source, glm::vec3 R) {
  glm::mat3 frame = gpu::basisAround(glm::normalize(R));
  float baseLod = std::log2(float(source.levels[0].size));
  glm::vec3 sum(0.0f);
  for (const KernelTap& t : kernel.taps) sum += t.weight * glm::vec3(sampleCubeLod(source, frame * t.dir, t.lodOffset + baseLod));
  return sum;
}

namespace {

// Solves the symmetric system A x = b (n <= a few hundred) by Gaussian elimination with pivoting.
std::vector<double> solve(std::vector<std::vector<double>> A, std::vector<double> b) {
  const size_t n = b.size();
  for (size_t c = 0; c < n; ++c) {
    size_t p = c;
    for (size_t r = c + 1; r < n; ++r)
      if (std::abs(A[r][c]) > std::abs(A[p][c])) p = r;
    std::swap(A[c], A[p]);
    std::swap(b[c], b[p]);
    if (std::abs(A[c][c]) < 1e-300) throw Error("kernel fit: singular system");
    for (size_t r = c + 1; r < n; ++r) {
      double f = A[r][c] / A[c][c];
      for (size_t k = c; k < n; ++k) A[r][k] -= f * A[c][k];
      b[r] -= f * b[c];
    }
  }
  std::vector<double> x(n);
  for (size_t i = n; i-- > 0;) {
    double s = b[i];
    for (size_t k = i + 1; k < n; ++k) s -= A[i][k] * x[k];
    x[i] = s / A[i][i];
  }
  return x;
}

// Unit directions spread over the sphere (Fibonacci lattice).
std::vector<glm::dvec3> sphereDirections(uint32_t n) {
  std::vector<glm::dvec3> d;
  const double golden = M_PI * (3.0 - std::sqrt(5.0));
  for (uint32_t i = 0; i < n; ++i) {
    double y = 1.0 - 2.0 * (i + 0.5) / n, r = std::sqrt(1.0 - y * y), phi = golden * i;
    d.emplace_back(r * std::cos(phi), y, r * std::sin(phi));
  }
  return d;
}

}  // namespace

std::pair<double, double> fitKernelWeights(KernelLevel& kernel, const std::vector<CubeImage>& training,
                                           uint32_t directions) {
  // Training rows: every direction on every training cube (several resolutions of one environment,
  // so that the kernel does not learn one resolution's texel grid).
  struct Row {
    const CubeMips* mips;
    float baseLod;
    glm::dvec3 R, ref;
  };
  std::vector<CubeMips> chains;
  for (const CubeImage& t : training) chains.push_back(cubeMipChain(t));
  std::vector<Row> rows;
  for (size_t t = 0; t < training.size(); ++t) {
    Environment env = fromCube(training[t]);
    for (const glm::dvec3& R : sphereDirections(directions))
      rows.push_back({&chains[t], std::log2(float(training[t].size)), R, prefilterGGX(env, R, kernel.roughness)});
  }
  const size_t K = kernel.taps.size();
  double refEnergy = 0.0;
  for (const Row& r : rows) refEnergy += glm::dot(r.ref, r.ref);

  // Samples S[j][k] of the training chain for one LOD bias; error of weights w on them (the same
  // relative RMSE over rgb as reference::relativeRMSE, over the fitted directions).
  auto sampleAll = [&](float bias) {
    std::vector<std::vector<glm::dvec3>> S(rows.size(), std::vector<glm::dvec3>(K));
    for (size_t j = 0; j < rows.size(); ++j) {
      glm::mat3 frame = gpu::basisAround(glm::vec3(rows[j].R));
      for (size_t k = 0; k < K; ++k)
        S[j][k] = glm::dvec3(
            sampleCubeLod(*rows[j].mips, frame * kernel.taps[k].dir, kernel.taps[k].lodOffset + bias + rows[j].baseLod));
    }
    return S;
  };
  auto error = [&](const std::vector<std::vector<glm::dvec3>>& S, const std::vector<double>& w) {
    double num = 0.0;
    for (size_t j = 0; j < rows.size(); ++j) {
      glm::dvec3 v(0.0);
      for (size_t k = 0; k < K; ++k) v += w[k] * S[j][k];
      num += glm::dot(v - rows[j].ref, v - rows[j].ref);
    }
    return std::sqrt(num / refEnergy);
  };
  // Least squares for the weights, their sum fixed to 1 (energy), with a small ridge towards the
  // importance weights w0 so that the solution stays smooth.
  std::vector<double> w0(K);
  for (size_t k = 0; k < K; ++k) w0[k] = kernel.taps[k].weight;
  auto solveWeights = [&](const std::vector<std::vector<glm::dvec3>>& S) {
    std::vector<std::vector<double>> A(K + 1, std::vector<double>(K + 1, 0.0));
    std::vector<double> b(K + 1, 0.0);
    for (size_t j = 0; j < rows.size(); ++j)
      for (size_t p = 0; p < K; ++p) {
        for (size_t q = 0; q < K; ++q) A[p][q] += glm::dot(S[j][p], S[j][q]);
        b[p] += glm::dot(S[j][p], rows[j].ref);
      }
    double trace = 0.0;
    for (size_t p = 0; p < K; ++p) trace += A[p][p];
    double lambda = 1e-2 * trace / double(K);
    for (size_t p = 0; p < K; ++p) {
      A[p][p] += lambda;
      b[p] += lambda * w0[p];
      A[p][K] = A[K][p] = 1.0;
    }
    b[K] = 1.0;
    std::vector<double> w = solve(A, b);
    w.resize(K);
    return w;
  };

  double before = error(sampleAll(0.0f), w0);
  double best = before;
  float bestBias = 0.0f;
  std::vector<double> bestWeights = w0;
  // The LOD offsets move together: a 1-D search over a bias (a coarser level trades noise for blur).
  for (float bias = -1.0f; bias <= 3.0f + 1e-6f; bias += 0.25f) {
    auto S = sampleAll(bias);
    std::vector<double> w = solveWeights(S);
    double e = error(S, w);
    if (e < best) best = e, bestBias = bias, bestWeights = w;
  }
  for (size_t k = 0; k < K; ++k) {
    kernel.taps[k].lodOffset += bestBias;
    kernel.taps[k].weight = float(bestWeights[k]);
  }
  return {before, best};
}

KernelTable fitKernelTable(const std::vector<CubeImage>& training, const std::string& trainingName, uint32_t taps,
                           uint32_t minLevels, uint32_t maxLevels, uint32_t directions) {
  KernelTable table;
  table.tapCount = taps;
  table.training = trainingName;
  for (uint32_t M = std::max(2u, minLevels); M <= maxLevels; ++M) {
    std::vector<KernelLevel> levels;
    for (uint32_t l = 1; l < M; ++l) {
      KernelLevel k = initialKernel(float(levelRoughness(l, M)), taps);
      std::tie(k.trainingErrorBefore, k.trainingErrorAfter) = fitKernelWeights(k, training, directions);
      levels.push_back(std::move(k));
    }
    table.levels[M] = std::move(levels);
  }
  return table;
}

void writeKernelTable(const std::filesystem::path& path, const KernelTable& table) {
  nlohmann::ordered_json j;
  j["format"] = "prism-ggx-kernel-1";
  j["taps"] = table.tapCount;
  j["training"] = table.training;
  j["note"] = "per level count M, levels 1..M-1: taps [x, y, z, lodOffset, weight] in the frame of R (z = R); "
              "lod = lodOffset + log2(source face size). Written by 'prism fit-kernel'.";
  nlohmann::ordered_json levels = nlohmann::ordered_json::object();
  for (const auto& [M, ks] : table.levels) {
    nlohmann::ordered_json arr = nlohmann::ordered_json::array();
    for (const KernelLevel& k : ks) {
      nlohmann::ordered_json tapArr = nlohmann::ordered_json::array();
      for (const KernelTap& t : k.taps) tapArr.push_back({t.dir.x, t.dir.y, t.dir.z, t.lodOffset, t.weight});
      arr.push_back({{"roughness", k.roughness},
                     {"trainingError", {k.trainingErrorBefore, k.trainingErrorAfter}},
                     {"taps", tapArr}});
    }
    levels[std::to_string(M)] = arr;
  }
  j["levels"] = levels;
  writeTextAtomically(path, "the kernel table", j.dump(1) + "\n");
}

KernelTable readKernelTable(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw Error(path.string() + ": cannot open the kernel table (run 'prism fit-kernel')");
  KernelTable table;
  try {
    nlohmann::json j = nlohmann::json::parse(in);
    if (j.at("format") != "prism-ggx-kernel-1") throw Error(path.string() + ": not a prism kernel table");
    table.tapCount = j.at("taps").get<uint32_t>();
    table.training = j.at("training").get<std::string>();
    for (auto it = j.at("levels").begin(); it != j.at("levels").end(); ++it) {
      std::vector<KernelLevel> ks;
      for (const auto& lv : it.value()) {
        KernelLevel k;
        k.roughness = lv.at("roughness").get<float>();
        if (lv.contains("trainingError")) {
          k.trainingErrorBefore = lv["trainingError"].at(0).get<double>();
          k.trainingErrorAfter = lv["trainingError"].at(1).get<double>();
        }
        for (const auto& t : lv.at("taps")) {
          KernelTap tap{{t.at(0).get<float>(), t.at(1).get<float>(), t.at(2).get<float>()}, t.at(3).get<float>(),
                        t.at(4).get<float>()};
          if (!std::isfinite(tap.weight) || !std::isfinite(tap.lodOffset)) throw Error(path.string() + ": non-finite tap");
          k.taps.push_back(tap);
        }
        ks.push_back(std::move(k));
      }
      table.levels[uint32_t(std::stoul(it.key()))] = std::move(ks);
    }
  } catch (const nlohmann::json::exception& e) {
    throw Error(path.string() + ": malformed kernel table: " + e.what());
  }
  return table;
}

}  // namespace prism::reference
