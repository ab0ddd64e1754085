#include "scene/mesh.h"

#include <cmath>

namespace prism {

Mesh makeUvSphere(uint32_t segments, uint32_t rings) {
  Mesh m;
  for (uint32_t r = 0; r <= rings; ++r) {
    double theta = M_PI * double(r) / rings;  // 0 at +Y
    for (uint32_t s = 0; s <= segments; ++s) {
      double phi = 2.0 * M_PI * double(s) / segments;
      glm::vec3 n(float(std::sin(theta) * std::sin(phi)), float(std::cos(theta)), float(std::sin(theta) * std::cos(phi)));
      m.vertices.push_back({glm::vec4(n, 1.0f), glm::vec4(n, 0.0f)});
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

}  // namespace prism
