// The generated stand-ins of the analytic shapes (what the rasterizer draws) and the torus.
#include <cmath>

#include <glm/gtc/matrix_transform.hpp>

#include "scene/mesh.h"

namespace prism {

Mesh makeUvSphere(uint32_t segments, uint32_t rings) {
  Mesh m;
  for (uint32_t r = 0; r <= rings; ++r) {
    double theta = M_PI * double(r) / rings;  // 0 at +Y
    for (uint32_t s = 0; s <= segments; ++s) {
      double phi = 2.0 * M_PI * double(s) / segments;
      glm::vec3 n(float(std::sin(theta) * std::sin(phi)), float(std::cos(theta)),
                  float(std::sin(theta) * std::cos(phi)));
      m.vertices.push_back(makeVertex(n, n));
    }
  }
  const uint32_t row = segments + 1;
  for (uint32_t r = 0; r < rings; ++r)
    for (uint32_t s = 0; s < segments; ++s) {
      uint32_t a = r * row + s, b = a + row;
      // counter-clockwise seen from outside: (a, b, a+1) and (a+1, b, b+1)
      if (r != 0) m.indices.insert(m.indices.end(), {a, b, a + 1});
      if (r != rings - 1) m.indices.insert(m.indices.end(), {a + 1, b, b + 1});
    }
  return m;
}

Mesh makeOctagon() {
  Mesh m;
  for (uint32_t k = 0; k < 8; ++k) {
    const double a = M_PI * (double(k) + 0.5) / 4.0;
    m.vertices.push_back(makeVertex(glm::vec3(float(std::cos(a)), float(std::sin(a)), 0.0f), glm::vec3(0.0f, 0.0f, 1.0f)));
  }
  for (uint32_t k = 1; k + 1 < 8; ++k) m.indices.insert(m.indices.end(), {0u, k, k + 1});  // counter-clockwise seen from +z
  return m;
}

Mesh makeTorus(float tube, uint32_t ringSegments, uint32_t tubeSegments) {
  Mesh m;
  for (uint32_t i = 0; i <= ringSegments; ++i) {
    double u = 2.0 * M_PI * double(i) / ringSegments;
    glm::dvec3 ring(std::cos(u), 0.0, -std::sin(u));
    for (uint32_t j = 0; j <= tubeSegments; ++j) {
      double v = 2.0 * M_PI * double(j) / tubeSegments;
      glm::dvec3 n = std::cos(v) * ring + glm::dvec3(0.0, std::sin(v), 0.0);
      glm::dvec3 p = ring + double(tube) * n;
      m.vertices.push_back(makeVertex(glm::vec3(p), glm::vec3(n)));
    }
  }
  const uint32_t row = tubeSegments + 1;
  for (uint32_t i = 0; i < ringSegments; ++i)
    for (uint32_t j = 0; j < tubeSegments; ++j) {
      uint32_t a = i * row + j, b = a + row;
      m.indices.insert(m.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
    }
  return m;
}

namespace {

// The square center + [-1, 1] u + [-1, 1] v with normal n = cross(u, v): counter-clockwise seen from n.
void appendSquare(Mesh& m, glm::vec3 center, glm::vec3 u, glm::vec3 v) {
  glm::vec3 n = glm::cross(u, v);
  uint32_t base = uint32_t(m.vertices.size());
  for (glm::vec2 c : {glm::vec2(-1, -1), glm::vec2(1, -1), glm::vec2(1, 1), glm::vec2(-1, 1)})
    m.vertices.push_back(makeVertex(center + c.x * u + c.y * v, n));
  m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
}

glm::vec3 axis(int a) {
  glm::vec3 e(0.0f);
  e[a % 3] = 1.0f;
  return e;
}

}  // namespace

Mesh makeBox() {
  Mesh m;
  for (int a = 0; a < 3; ++a)
    for (float s : {1.0f, -1.0f})  // cross(s e[a+1], e[a+2]) = s e[a]
      appendSquare(m, s * axis(a), s * axis(a + 1), axis(a + 2));
  return m;
}

Mesh makeQuad() {
  Mesh m;
  appendSquare(m, glm::vec3(0.0f), axis(2), axis(0));   // +Y
  appendSquare(m, glm::vec3(0.0f), -axis(2), axis(0));  // -Y
  return m;
}

}  // namespace prism
