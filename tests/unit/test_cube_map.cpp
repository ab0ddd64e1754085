// The direction <-> cube texel and lat-long mappings shared by C++ and GLSL (shaders/cube_map.h).
#include <gtest/gtest.h>

#include <random>

#include "cube_map.h"

using namespace prism::gpu;

TEST(CubeMap, MajorAxisPicksTheFace) {
  EXPECT_EQ(cubeFace(vec3(1, 0.2f, -0.3f)), 0u);
  EXPECT_EQ(cubeFace(vec3(-1, 0.2f, -0.3f)), 1u);
  EXPECT_EQ(cubeFace(vec3(0.1f, 2, 0.3f)), 2u);
  EXPECT_EQ(cubeFace(vec3(0.1f, -2, 0.3f)), 3u);
  EXPECT_EQ(cubeFace(vec3(0.1f, 0.2f, 3)), 4u);
  EXPECT_EQ(cubeFace(vec3(0.1f, 0.2f, -3)), 5u);
}

TEST(CubeMap, TiesPreferZThenY) {
  EXPECT_EQ(cubeFace(vec3(1, 1, 1)), 4u);
  EXPECT_EQ(cubeFace(vec3(-1, -1, -1)), 5u);
  EXPECT_EQ(cubeFace(vec3(1, 1, 0)), 2u);
  EXPECT_EQ(cubeFace(vec3(-1, -1, 0.5f)), 3u);
  EXPECT_EQ(cubeFace(vec3(1, 0, -1)), 5u);
  EXPECT_EQ(cubeFace(vec3(0, 0, 0)), 4u);  // documented: the zero vector gives +Z
}

TEST(CubeMap, FaceTableMatchesTheVulkanSpec) {
  // Spec table: +X sc=-rz tc=-ry; +Y sc=+rx tc=+rz; +Z sc=+rx tc=-ry (s,t = (sc/|ma|+1)/2).
  vec2 st = cubeFaceST(vec3(1, 0.5f, 0.25f), 0);
  EXPECT_FLOAT_EQ(st.x, 0.5f * (-0.25f + 1));
  EXPECT_FLOAT_EQ(st.y, 0.5f * (-0.5f + 1));
  st = cubeFaceST(vec3(0.5f, 1, 0.25f), 2);
  EXPECT_FLOAT_EQ(st.x, 0.75f);
  EXPECT_FLOAT_EQ(st.y, 0.625f);
  st = cubeFaceST(vec3(-0.5f, 0.25f, -1), 5);
  EXPECT_FLOAT_EQ(st.x, 0.75f);
  EXPECT_FLOAT_EQ(st.y, 0.375f);
}

TEST(CubeMap, DirectionIsTheInverseOfFaceST) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1, 1);
  for (int k = 0; k < 20000; ++k) {
    vec3 d(u(rng), u(rng), u(rng));
    if (length(d) < 1e-3f) continue;
    uint f = cubeFace(d);
    vec2 st = cubeFaceST(d, f);
    ASSERT_GE(st.x, 0.0f);
    ASSERT_LE(st.x, 1.0f);
    ASSERT_GE(st.y, 0.0f);
    ASSERT_LE(st.y, 1.0f);
    vec3 back = cubeDirection(f, st);
    EXPECT_LT(length(normalize(back) - normalize(d)), 1e-5f) << k;
    EXPECT_EQ(cubeFace(back), f);
  }
}

TEST(CubeMap, TexelCentersMapBackToTheirTexel) {
  const uint n = 16;
  for (uint f = 0; f < 6; ++f)
    for (uint j = 0; j < n; ++j)
      for (uint i = 0; i < n; ++i) {
        vec3 d = cubeDirection(f, (vec2(i, j) + 0.5f) / float(n));
        ASSERT_EQ(cubeFace(d), f);
        vec2 st = cubeFaceST(d, f) * float(n);
        EXPECT_EQ(uint(st.x), i);
        EXPECT_EQ(uint(st.y), j);
      }
}

TEST(LatLong, FollowsOpenExrConventions) {
  vec2 uv = latLongUV(vec3(0, 0, 1));  // longitude 0 is +Z, at the centre
  EXPECT_NEAR(uv.x, 0.5f, 1e-6f);
  EXPECT_NEAR(uv.y, 0.5f, 1e-6f);
  uv = latLongUV(vec3(1, 0, 0));  // +pi/2 is +X, left of centre (u = 0 is +pi)
  EXPECT_NEAR(uv.x, 0.25f, 1e-6f);
  uv = latLongUV(vec3(0, 1, 0));  // top row is +Y
  EXPECT_NEAR(uv.y, 0.0f, 1e-6f);
  uv = latLongUV(vec3(0, -2, 0));
  EXPECT_NEAR(uv.y, 1.0f, 1e-6f);
}

TEST(LatLong, DirectionRoundTrips) {
  for (float v = 0.01f; v < 1.0f; v += 0.07f)
    for (float u = 0.01f; u < 1.0f; u += 0.05f) {
      vec2 uv = latLongUV(latLongDirection(vec2(u, v)));
      EXPECT_NEAR(uv.x, u, 1e-5f);
      EXPECT_NEAR(uv.y, v, 1e-5f);
    }
}

// The lecture: docs/CONVENTIONS.md, *Sources*.
TEST(CubeMap, TheLecturesWorkedExample) {
  // R = (-4, 3, -1): the major axis is x (|-4|), negative, so face -X; the lecture's (u, v) with v
  // up is (0.375, 0.875), Vulkan's (s, t) with t down is (0.375, 0.125) = (u, 1 - v).
  vec3 R(-4, 3, -1);
  ASSERT_EQ(cubeFace(R), 1u);
  vec2 st = cubeFaceST(R, 1u);
  EXPECT_FLOAT_EQ(st.x, 0.375f);
  EXPECT_FLOAT_EQ(st.y, 0.125f);
  EXPECT_FLOAT_EQ(1.0f - st.y, 0.875f);  // the lecture's v
}

TEST(CubeMap, EdgesAndCornersStayInRange) {
  // Directions exactly on face edges and corners, and huge and tiny components, give (s, t) in
  // [0, 1] on the face the tie rule picks.
  const float big = 1e30f, tiny = 1e-30f;
  for (vec3 d : {vec3(1, 1, 0), vec3(1, -1, 0), vec3(0, 1, 1), vec3(-1, 0, -1), vec3(1, 1, 1), vec3(-1, 1, -1),
                 vec3(big, big, tiny), vec3(tiny, tiny, -tiny), vec3(big, 1, 1), vec3(1e-38f, 0, 0)}) {
    uint f = cubeFace(d);
    vec2 st = cubeFaceST(d, f);
    EXPECT_GE(st.x, 0.0f);
    EXPECT_LE(st.x, 1.0f);
    EXPECT_GE(st.y, 0.0f);
    EXPECT_LE(st.y, 1.0f);
  }
}
