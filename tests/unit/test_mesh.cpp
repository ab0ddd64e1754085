#include <gtest/gtest.h>

#include "scene/mesh.h"

TEST(Mesh, UvSphereIsClosedUnitAndOutwardWound) {
  prism::Mesh m = prism::makeUvSphere(32, 16);
  ASSERT_EQ(m.indices.size() % 3, 0u);
  for (const auto& v : m.vertices) EXPECT_NEAR(glm::length(glm::vec3(v.position)), 1.0f, 1e-5f);
  double volume = 0.0;  // divergence theorem: positive only if every triangle faces outwards
  for (size_t t = 0; t < m.indices.size(); t += 3) {
    glm::vec3 a = m.vertices[m.indices[t]].position, b = m.vertices[m.indices[t + 1]].position,
              c = m.vertices[m.indices[t + 2]].position;
    glm::vec3 n = glm::cross(b - a, c - a);
    ASSERT_GT(glm::dot(n, a + b + c), 0.0f) << "triangle " << t / 3 << " faces inwards";
    volume += glm::dot(a, glm::cross(b, c)) / 6.0;
  }
  // An inscribed polyhedron is smaller than the sphere; a 32x16 tessellation by a few percent.
  double sphere = 4.0 / 3.0 * M_PI;
  EXPECT_LT(volume, sphere);
  EXPECT_GT(volume, 0.95 * sphere);
}
