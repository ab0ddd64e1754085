// The shared headers' numerics on hard cases, through both compilers: optics.h (reflect, refract,
// exact and Schlick Fresnel), cube_map.h (direction to texel) and ggx.h (Hammersley points, GGX
// sampling, the basis around a direction) evaluated by test_numerics.comp on the device and by the
// same functions on the CPU. Each CPU result is also checked against what it must be; then the
// device must agree with the CPU (exactly for texels, flags and Hammersley points; to float
// rounding for the rest).
#include <cmath>
#include <cstring>
#include <limits>

#include "cube_map.h"
#include "ggx.h"
#include "gpu/gpu_test.h"
#include "optics.h"
#include "shared.h"
#include "vk/barriers.h"
#include "vk/pipeline.h"
#include "vk/resources.h"

using prism::test::GpuTest;
using namespace prism::gpu;

namespace {

struct Case {
  glm::vec3 I, N;
  float eta = 1.0f, alpha = 0.5f;
  uint32_t index = 0, count = 1, cubeSize = 8;
  std::string what;
};

struct Out {
  glm::vec4 v[6];
};

Out cpu(const Case& c) {
  const float cosI = -glm::dot(c.N, c.I);
  const glm::vec2 xi = hammersley(c.index, c.count);
  const glm::vec4 hD = sampleGgx(xi, c.alpha);
  const glm::vec3 h(hD);
  Out o;
  o.v[0] = glm::vec4(reflectDir(c.I, c.N), fresnelDielectric(cosI, c.eta));
  o.v[1] = glm::vec4(refractDir(c.I, c.N, c.eta), fresnelSchlickDielectric(cosI, c.eta));
  o.v[2] = glm::vec4(glm::vec3(cubeTexel(c.I, c.cubeSize)), totalInternalReflection(cosI, c.eta) ? 1.0f : 0.0f);
  o.v[3] = glm::vec4(xi, hD.w, ggxD(h.z, c.alpha));
  o.v[4] = glm::vec4(h, glm::determinant(basisAround(glm::normalize(c.N))));
  o.v[5] = glm::vec4(facingNormal(c.N, -c.I), 0.0f);
  return o;
}

glm::vec3 incidentAt(double theta) {  // towards the surface z = 0 from above, at theta to the normal +z
  return glm::vec3(float(std::sin(theta)), 0.0f, float(-std::cos(theta)));
}

std::vector<Case> hardCases() {
  std::vector<Case> cases;
  const glm::vec3 n(0, 0, 1);
  const double deg = M_PI / 180.0;
  // Interfaces: air into water, glass, sapphire, diamond and beyond; leaving them (eta > 1); eta = 1.
  for (float ior : {1.0003f, 1.33f, 1.52f, 1.77f, 2.42f, 4.0f})
    for (float eta : {1.0f / ior, ior}) {
      for (double a : {0.0, 30.0, 60.0, 85.0, 89.9, 89.999})
        cases.push_back({incidentAt(a * deg), n, eta, 0.5f, 0, 1, 8, "eta " + std::to_string(eta) + " at " + std::to_string(a)});
      if (eta > 1.0f) {  // just below and just above the critical angle
        const double critical = std::asin(1.0 / eta);
        for (double d : {-1e-3, 1e-3})
          cases.push_back({incidentAt(critical + d), n, eta, 0.5f, 0, 1, 8, "critical " + std::to_string(d) + ", eta " + std::to_string(eta)});
      }
    }
  cases.push_back({incidentAt(0.7), n, 1.0f, 0.5f, 0, 1, 8, "eta 1"});
  cases.push_back({incidentAt(0.7), n, 0.4f, 0.5f, 0, 1, 8, "eta 0.4"});
  // Directions for the cube texel: ties, edges, corners, huge, tiny, denormal, infinite, NaN, zero.
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  for (glm::vec3 d : {glm::vec3(1, 1, 0), glm::vec3(1, -1, 0), glm::vec3(0, 1, 1), glm::vec3(-1, 0, -1), glm::vec3(1, 1, 1),
                      glm::vec3(-1, -1, -1), glm::vec3(1e30f, 1e30f, 1e-30f), glm::vec3(1e38f, -1e38f, 1e38f),
                      glm::vec3(1e-30f, 1e-30f, -1e-30f), glm::vec3(1e-39f, 0, 0), glm::vec3(1e-39f, 1e-39f, 1e-39f),
                      glm::vec3(inf, 1, 0), glm::vec3(inf, -inf, 0), glm::vec3(-inf, -inf, -inf), glm::vec3(nan, 1, 0),
                      glm::vec3(nan, nan, nan), glm::vec3(0, 0, 0), glm::vec3(-4, 3, -1), glm::vec3(1, 0.999999f, 0)})
    cases.push_back({d, n, 1.5f, 0.5f, 0, 1, 8, "direction"});
  // GGX: roughness 1, tiny and very tiny alpha, every point of a 65536-point Hammersley set's ends.
  for (float alpha : {1.0f, 0.5f, 1e-2f, 1e-4f, 1e-8f})
    for (uint32_t i : {0u, 1u, 32767u, 65535u})
      cases.push_back({incidentAt(0.3), n, 1.5f, alpha, i, 65536, 8, "ggx alpha " + std::to_string(alpha)});
  // Shading normals: front-facing, back-facing, pointing exactly away from the viewer (along I),
  // at the horizon, unnormalized (long and short), tiny, zero.
  const glm::vec3 I0 = incidentAt(0.5);
  for (glm::vec3 nn : {glm::vec3(0, 0, 1), glm::vec3(0.9f, 0, -0.2f), I0, glm::vec3(std::cos(0.5f), 0, std::sin(0.5f)),
                       glm::vec3(0, 0, 7), glm::vec3(0, 3e-3f, -4e-3f), glm::vec3(1e-15f, 0, 1e-15f), glm::vec3(0, 0, 0)})
    cases.push_back({I0, nn, 1.5f, 0.5f, 0, 1, 8, "facing"});
  // The basis around directions at and next to -z (its branch), and +z.
  for (glm::vec3 d : {glm::vec3(0, 0, -1), glm::vec3(1e-4f, 0, -1), glm::vec3(0, 0, 1), glm::vec3(0.6f, 0, 0.8f)})
    cases.push_back({incidentAt(0.3), d, 1.5f, 0.5f, 0, 1, 8, "basis"});
  return cases;
}

}  // namespace

TEST(NumericsCpu, HardCasesHaveTheirDefinedResults) {
  for (const Case& c : hardCases()) {
    const Out o = cpu(c);
    SCOPED_TRACE(c.what);
    const bool direction = c.what == "direction";  // only the texel is meaningful for these inputs
    const bool facing = c.what == "facing";        // only the shading normal is
    for (int r = 0; r < 6; ++r)
      for (int k = 0; k < 4; ++k)
        if ((!direction || r == 2) && (!facing || r == 5)) {
          ASSERT_TRUE(std::isfinite(o.v[r][k])) << "row " << r << " component " << k;
        }
    // The texel is always in range; the zero vector and NaN give the centre of +Z.
    ASSERT_LE(o.v[2].x, 5.0f);
    ASSERT_LT(o.v[2].y, float(c.cubeSize));
    ASSERT_LT(o.v[2].z, float(c.cubeSize));
    if (direction && (c.I == glm::vec3(0.0f) || glm::all(glm::isnan(c.I)) || c.I == glm::vec3(1e-39f, 1e-39f, 1e-39f))) {
      EXPECT_EQ(glm::vec3(o.v[2]), glm::vec3(4, 4, 4)) << "zero, NaN and denormal give the centre texel of +Z";
    }
    if (direction || facing) continue;
    // Fresnel in [0, 1]; 1 under total internal reflection; refraction zero there and unit elsewhere.
    EXPECT_GE(o.v[0].w, 0.0f);
    EXPECT_LE(o.v[0].w, 1.0f);
    EXPECT_GE(o.v[1].w, 0.0f);
    EXPECT_LE(o.v[1].w, 1.0f + 1e-6f);
    if (c.what == "facing") {  // unit, and facing the viewer by at least the bend's margin
      const glm::vec3 f(o.v[5]);
      EXPECT_NEAR(glm::length(f), 1.0f, 1e-5f);
      EXPECT_GE(glm::dot(f, -c.I), 0.0f);
      const float len = glm::length(c.N);
      if (len > 0.0f && glm::dot(c.N / len, -c.I) >= 1e-4f) {
        EXPECT_LT(glm::length(f - c.N / len), 1e-6f) << "front-facing: unchanged";
      }
      if (len == 0.0f) {
        EXPECT_LT(glm::length(f + c.I), 1e-6f) << "zero normal: the view direction";
      }
    }
    if (direction || c.what == "basis" || c.what == "facing" || c.what.rfind("ggx", 0) == 0) continue;
    if (o.v[2].w != 0.0f) {
      EXPECT_EQ(o.v[0].w, 1.0f);
      EXPECT_EQ(glm::vec3(o.v[1]), glm::vec3(0.0f));
    } else {
      EXPECT_NEAR(glm::length(glm::vec3(o.v[1])), 1.0f, 1e-5f);
    }
    if (c.what.rfind("critical -", 0) == 0) {
      EXPECT_EQ(o.v[2].w, 0.0f) << "below the critical angle: transmitted";
    }
    if (c.what.rfind("critical 0", 0) == 0) {
      EXPECT_EQ(o.v[2].w, 1.0f) << "above the critical angle: total internal reflection";
    }
  }
  // GGX sampling at tiny alpha against double precision: cos(theta_h), sin(theta_h) and D(h) from
  // the inverse CDF cos^2 = (1 - u) / ((1 - u) + a^2 u), to float rounding (relative 1e-6 for
  // D's square). The textbook 1 + (a^2 - 1) u form fails this at a = 1e-4 (cos = 1 for 0.9993).
  for (float alpha : {1.0f, 0.5f, 1e-2f, 1e-4f, 1e-8f})
    for (uint32_t i : {0u, 1u, 257u, 32767u, 65534u, 65535u}) {
      const glm::vec2 xi = hammersley(i, 65536);
      const double u = xi.y, a2 = double(alpha) * alpha, q = (1.0 - u) + a2 * u;
      const glm::vec4 hD = sampleGgx(xi, alpha);
      SCOPED_TRACE("alpha " + std::to_string(alpha) + ", point " + std::to_string(i));
      EXPECT_NEAR(hD.z, std::sqrt((1.0 - u) / q), 1e-6);
      EXPECT_NEAR(std::hypot(hD.x, hD.y), std::sqrt(a2 * u / q), 1e-6 * std::max(1.0, std::sqrt(a2 * u / q)) + 1e-7);
      EXPECT_NEAR(hD.w, q * q / (M_PI * a2), 3e-6 * q * q / (M_PI * a2));
      EXPECT_NEAR(glm::length(glm::vec3(hD)), 1.0f, 1e-6f);
    }
  // The basis is orthonormal and right-handed at -z too.
  for (glm::vec3 d : {glm::vec3(0, 0, -1), glm::vec3(1e-4f, 0, -1), glm::vec3(0, 0, 1)})
    EXPECT_NEAR(glm::determinant(basisAround(glm::normalize(d))), 1.0f, 1e-5f);
  // Hammersley: the 65536 points' radical inverses are distinct (24 bits keep every one exact).
  std::vector<float> second;
  for (uint32_t i = 0; i < 65536; ++i) second.push_back(hammersley(i, 65536).y);
  std::sort(second.begin(), second.end());
  EXPECT_EQ(std::adjacent_find(second.begin(), second.end()), second.end()) << "two Hammersley points coincide";
  EXPECT_LT(second.back(), 1.0f);
}

TEST_F(GpuTest, NumericsAgreeBetweenDeviceAndCpuOnHardCases) {
  const std::vector<Case> cases = hardCases();
  std::vector<glm::vec4> in;
  for (const Case& c : cases) {
    in.push_back(glm::vec4(c.I, c.eta));
    in.push_back(glm::vec4(c.N, c.alpha));
    in.push_back(glm::vec4(float(c.index), float(c.count), float(c.cubeSize), 0.0f));
  }
  prism::Buffer inBuf = prism::createBuffer(*ctx, in.size() * sizeof(glm::vec4), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                            prism::MemoryUse::Upload);
  std::memcpy(inBuf.mapped, in.data(), in.size() * sizeof(glm::vec4));
  prism::Buffer out = prism::createBuffer(*ctx, cases.size() * sizeof(Out), VK_BUFFER_USAGE_STORAGE_BUFFER_BIT,
                                          prism::MemoryUse::Readback);
  prism::Program program = prism::createComputeProgram(*ctx, prism::test::loadTestShader(*ctx, "test_numerics.comp"),
                                                       sizeof(glm::uvec4), {PRISM_TEST_GROUP, 1, 1});
  VkCommandBuffer cmd = runner->begin();
  prism::bindProgram(*ctx, cmd, program, {prism::Bind::buf(PRISM_BIND_SOURCE, inBuf.buffer), prism::Bind::buf(PRISM_BIND_TARGET, out.buffer)});
  prism::pushConstants(cmd, program, glm::uvec4(uint32_t(cases.size()), 0u, 0u, 0u));
  vkCmdDispatch(cmd, prism::groupCount(uint32_t(cases.size()), PRISM_TEST_GROUP), 1, 1);
  prism::pipelineBarrier(cmd,
                         {prism::bufferBarrier(out.buffer, VK_PIPELINE_STAGE_2_COMPUTE_SHADER_BIT, VK_ACCESS_2_SHADER_STORAGE_WRITE_BIT,
                                               VK_PIPELINE_STAGE_2_HOST_BIT, VK_ACCESS_2_HOST_READ_BIT)},
                         {});
  runner->submitAndWait();
  const auto* got = static_cast<const Out*>(out.mapped);
  for (size_t k = 0; k < cases.size(); ++k) {
    const Out want = cpu(cases[k]);
    SCOPED_TRACE(cases[k].what + " (case " + std::to_string(k) + ")");
    if (cases[k].what == "facing") {
      EXPECT_LT(glm::length(glm::vec3(got[k].v[5]) - glm::vec3(want.v[5])), 2e-5f) << "shading normal";
      continue;
    }
    if (cases[k].what == "direction") {
      EXPECT_EQ(glm::vec3(got[k].v[2]), glm::vec3(want.v[2])) << "cube texel (face, i, j) is exact";
      continue;
    }
    EXPECT_EQ(got[k].v[2], want.v[2]) << "cube texel (face, i, j) and the TIR flag are exact";
    EXPECT_EQ(glm::vec2(got[k].v[3]), glm::vec2(want.v[3])) << "Hammersley points are exact";
    for (int r : {0, 1, 4, 5})
      for (int c = 0; c < 4; ++c) {
        const float w = want.v[r][c], g = got[k].v[r][c];
        ASSERT_TRUE(std::isfinite(g)) << "row " << r << " component " << c;
        // Fresnel is steep right at the critical angle and at grazing incidence: 1e-4 there.
        EXPECT_NEAR(g, w, 2e-5f + 1e-4f * std::abs(w)) << "row " << r << " component " << c;
      }
    for (int c : {2, 3})  // D(h) from the sample and from cos(theta_h): relative 1e-5
      EXPECT_NEAR(got[k].v[3][c], want.v[3][c], 1e-5f * std::abs(want.v[3][c]) + 1e-6f) << "GGX D, column " << c;
  }
}
