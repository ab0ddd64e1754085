// Tangent frames for normal textures (generateTangents, MikkTSpace's semantics) against frames
// computed by hand: a flat quad, a quad whose second half mirrors its texture, a UV sphere whose
// tangents must follow its parameterization, and triangles with no texture area.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <set>

#include "scene/mesh.h"

namespace {

prism::gpu::GpuVertex vertex(glm::vec3 p, glm::vec3 n, glm::vec2 uv) {
  return {glm::vec4(p, 1.0f), glm::vec4(n, 0.0f), glm::vec4(uv, 0.0f, 0.0f)};
}

float angleDegrees(glm::vec3 a, glm::vec3 b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)) * 180.0f / std::numbers::pi_v<float>;
}

glm::vec3 bitangent(const prism::gpu::GpuVertex& v) {
  return v.tangent.w * glm::cross(glm::vec3(v.normal), glm::vec3(v.tangent));
}

}  // namespace

TEST(Tangents, AQuadsTangentIsUAndItsBitangentPointsUpTheImage) {
  // The quad [-1, 1]^2 in z = 0 facing +Z with glTF's coordinates (u right, v down the image):
  // T = +X (increasing u), and B = w cross(N, T) must be +Y, the way the image's rows go up
  // (decreasing v), where a normal texture's green points; so w = +1.
  prism::Mesh m;
  const glm::vec3 n(0, 0, 1);
  m.vertices = {vertex({-1, -1, 0}, n, {0, 1}), vertex({1, -1, 0}, n, {1, 1}), vertex({1, 1, 0}, n, {1, 0}),
                vertex({-1, 1, 0}, n, {0, 0})};
  m.indices = {0, 1, 2, 0, 2, 3};
  prism::generateTangents(m, 0);
  ASSERT_EQ(m.vertices.size(), 4u);
  for (const auto& v : m.vertices) {
    EXPECT_LT(angleDegrees(glm::vec3(v.tangent), {1, 0, 0}), 1e-3f);
    EXPECT_EQ(v.tangent.w, 1.0f);
    EXPECT_LT(angleDegrees(bitangent(v), {0, 1, 0}), 1e-3f);
  }
}

TEST(Tangents, TheSecondTexCoordSetHasItsOwnFrame) {
  // TEXCOORD_1 turned a quarter: u runs up the quad (+Y), v along +X. T = +Y; B = -dP/dv = -X;
  // cross(N, T) = cross(+Z, +Y) = -X, so w = +1.
  prism::Mesh m;
  const glm::vec3 n(0, 0, 1);
  m.vertices = {vertex({-1, -1, 0}, n, {}), vertex({1, -1, 0}, n, {}), vertex({1, 1, 0}, n, {}), vertex({-1, 1, 0}, n, {})};
  for (auto& v : m.vertices) v.uv = glm::vec4(0.0f, 0.0f, 0.5f * (v.position.y + 1.0f), 0.5f * (v.position.x + 1.0f));
  m.indices = {0, 1, 2, 0, 2, 3};
  prism::generateTangents(m, 1);
  for (const auto& v : m.vertices) {
    EXPECT_LT(angleDegrees(glm::vec3(v.tangent), {0, 1, 0}), 1e-3f);
    EXPECT_EQ(v.tangent.w, 1.0f);
  }
}

TEST(Tangents, AMirroredHalfSplitsTheSharedVerticesByHandedness) {
  // Two quads side by side sharing the edge x = 0; the right one's texture is mirrored (u falls
  // with x). Left: T = +X, w = +1. Right: T = -X, B still +Y, cross(N, T) = -Y, so w = -1. The two
  // shared vertices meet both handednesses: each is split in two, one per side (6 -> 8 vertices).
  prism::Mesh m;
  const glm::vec3 n(0, 0, 1);
  m.vertices = {vertex({-1, -1, 0}, n, {0, 1}), vertex({0, -1, 0}, n, {1, 1}), vertex({0, 1, 0}, n, {1, 0}),
                vertex({-1, 1, 0}, n, {0, 0}),  vertex({1, -1, 0}, n, {0, 1}), vertex({1, 1, 0}, n, {0, 0})};
  m.indices = {0, 1, 2, 0, 2, 3, 1, 4, 5, 1, 5, 2};
  prism::generateTangents(m, 0);
  EXPECT_EQ(m.vertices.size(), 8u);
  for (size_t k = 0; k < m.indices.size(); ++k) {
    const auto& v = m.vertices[m.indices[k]];
    const bool right = k >= 6;
    EXPECT_EQ(v.tangent.w, right ? -1.0f : 1.0f) << "corner " << k;
    EXPECT_LT(angleDegrees(glm::vec3(v.tangent), right ? glm::vec3(-1, 0, 0) : glm::vec3(1, 0, 0)), 1e-3f) << "corner " << k;
    EXPECT_LT(angleDegrees(bitangent(v), {0, 1, 0}), 1e-3f) << "corner " << k;
  }
  // Both copies of a shared vertex keep its position.
  std::set<std::pair<float, float>> positions;
  for (const auto& v : m.vertices) positions.insert({v.position.x, v.position.y});
  EXPECT_EQ(positions.size(), 6u);
}

TEST(Tangents, ASpheresTangentsFollowItsLongitude) {
  // A UV sphere, u = longitude / 2 pi, v = colatitude / pi (v down from the north pole): away from
  // the poles each vertex's tangent must be unit, orthogonal to its normal and along dP/du, the
  // direction of increasing longitude, within 1 degree (the angle-weighted mean of the faces'
  // tangents around a vertex of a 32 x 16 grid). On the texture's seam (u = 0 and u = 1, separate
  // vertices) only one side's faces meet: their flat tangents lie half a segment (5.6 degrees) off.
  prism::Mesh m;
  const uint32_t segments = 32, rings = 16;
  const float pi = std::numbers::pi_v<float>;
  for (uint32_t r = 0; r <= rings; ++r)
    for (uint32_t s = 0; s <= segments; ++s) {
      const float theta = pi * float(r) / float(rings), phi = 2.0f * pi * float(s) / float(segments);
      const glm::vec3 p(std::sin(theta) * std::cos(phi), std::cos(theta), -std::sin(theta) * std::sin(phi));
      m.vertices.push_back(vertex(p, p, {float(s) / float(segments), float(r) / float(rings)}));
    }
  for (uint32_t r = 0; r < rings; ++r)
    for (uint32_t s = 0; s < segments; ++s) {
      const uint32_t a = r * (segments + 1) + s, b = a + 1, c = a + segments + 1, d = c + 1;
      // Counter-clockwise seen from outside.
      m.indices.insert(m.indices.end(), {a, c, d, a, d, b});
    }
  prism::generateTangents(m, 0);
  uint32_t checked = 0;
  for (const auto& v : m.vertices) {
    const glm::vec3 p(v.position), t(v.tangent);
    EXPECT_NEAR(glm::length(t), 1.0f, 1e-5f);
    EXPECT_NEAR(glm::dot(t, glm::vec3(v.normal)), 0.0f, 1e-5f);
    if (std::abs(p.y) > 0.95f) continue;  // the poles: longitude has no direction there
    const float phi = 2.0f * pi * v.uv.x;
    const glm::vec3 dPdu(-std::sin(phi), 0.0f, -std::cos(phi));
    const bool seam = v.uv.x == 0.0f || v.uv.x == 1.0f;
    EXPECT_LT(angleDegrees(t, dPdu), seam ? 180.0f / float(segments) : 1.0f) << "at (" << p.x << ", " << p.y << ", " << p.z << ")";
    EXPECT_EQ(v.tangent.w, 1.0f);
    ++checked;
  }
  EXPECT_GT(checked, 400u);
}

TEST(Tangents, NoTextureAreaGivesSomeOrthogonalUnitTangent) {
  // Every corner at the same texture coordinate: no direction of u exists. Each vertex still gets
  // a unit tangent orthogonal to its normal, w = 1 (what a shader needs to stay finite).
  prism::Mesh m;
  const glm::vec3 n = glm::normalize(glm::vec3(1, 2, 3));
  m.vertices = {vertex({0, 0, 0}, n, {0.5f, 0.5f}), vertex({1, 0, 0}, n, {0.5f, 0.5f}), vertex({0, 1, 0}, n, {0.5f, 0.5f})};
  m.indices = {0, 1, 2};
  prism::generateTangents(m, 0);
  for (const auto& v : m.vertices) {
    EXPECT_NEAR(glm::length(glm::vec3(v.tangent)), 1.0f, 1e-5f);
    EXPECT_NEAR(glm::dot(glm::vec3(v.tangent), n), 0.0f, 1e-5f);
    EXPECT_EQ(v.tangent.w, 1.0f);
  }
}
