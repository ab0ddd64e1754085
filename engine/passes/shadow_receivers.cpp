// Which objects receive shadows, which objects can shadow them, and whether through a surface that
// lets light through (shade_pass.h: shadowReceivers, seesThrough).
#include <algorithm>
#include <cmath>

#include "passes/shade_pass.h"

namespace prism {

// (A metallic texture can make the metallic below its factor's 1.)
bool seesThrough(const Material& m) {
  return m.alphaMode != Material::AlphaMode::Opaque ||
         (m.transmission > 0.0f && (m.metallic < 1.0f || m.metallicRoughnessTexture.image >= 0));
}

void shadowReceivers(const Scene& scene, double time, std::vector<uint8_t>& receives, std::vector<glm::vec4>& balls,
                     std::vector<uint32_t>* casters, std::vector<uint8_t>* seeThrough) {
  const size_t n = scene.objects.size();
  receives.assign(n, 0);
  const bool masks = casters && n <= 32;  // (else every bit: the search stops at the first caster)
  if (casters) casters->assign(n, masks ? 0u : ~0u);
  if (seeThrough) seeThrough->assign(n, 0);
  balls.resize(n);
  for (size_t i = 0; i < n; ++i) balls[i] = objectBall(scene, scene.objects[i], time);
  // The distance from p to the points a + t d, t in [0, tMax].
  auto distance = [](glm::vec3 p, glm::vec3 a, glm::vec3 d, float tMax) {
    const float t = std::clamp(glm::dot(p - a, d) / std::max(glm::dot(d, d), 1e-30f), 0.0f, tMax);
    return glm::length(p - (a + t * d));
  };
  auto selfShadows = [&](size_t i) {
    const Object::Type type = scene.objects[i].type;
    return type == Object::Type::Mesh || type == Object::Type::Torus;
  };
  // Whether object j can stand between object i and some light (i's own shadow: selfShadows).
  auto canShadow = [&](size_t i, size_t j) {
    if (j == i) return selfShadows(i);
    const Object::Type type = scene.objects[i].type;
    const float reach = (balls[i].w + balls[j].w) * 1.001f + 1e-5f;  // (a margin for rounding)
    const glm::vec3 ci(balls[i]), cj(balls[j]);
    for (const Light& l : scene.lights) {
      const bool directional = l.type == Light::Type::Directional;
      bool near;
      if (directional && type == Object::Type::Sphere) {
        // A sphere's lit half (N . L > 0: the others trace no shadow ray) swept towards the light:
        // the half-cylinder of its radius from the plane through its centre.
        const glm::vec3 L = -glm::normalize(l.direction);
        const float s = glm::dot(cj - ci, L), radial = std::max(glm::length(cj - ci - s * L) - balls[i].w, 0.0f);
        near = (s >= 0.0f ? radial : std::sqrt(s * s + radial * radial)) < balls[j].w * 1.001f + 1e-5f;
      } else {
        near = (directional ? distance(cj, ci, -glm::normalize(l.direction), 3e38f) : distance(cj, ci, l.position - ci, 1.0f)) < reach;
      }
      if (near) return true;
    }
    return false;
  };
  for (size_t i = 0; i < n; ++i) {
    for (size_t j = 0; j < n && (masks || !receives[i]); ++j) {
      if (canShadow(i, j)) {
        receives[i] = 1;
        if (masks) (*casters)[i] |= 1u << j;
      }
    }
  }
  if (!seeThrough) return;
  for (size_t j = 0; j < n; ++j) {
    if (!seesThrough(scene.materials.at(scene.objects[j].material))) continue;
    // (Itself too, whatever its shape: a ray that rounds to just inside a box, or that a normal map
    // turns into its own object, meets it.)
    for (size_t i = 0; i < n; ++i)
      if (receives[i] && (i == j || canShadow(i, j))) (*seeThrough)[i] = 1;
  }
}

}  // namespace prism
