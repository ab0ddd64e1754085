#include "passes/sphere_lod.h"

#include <algorithm>
#include <cmath>

#include "shared.h"

namespace prism {

SphereLod sphereLodFor(const Scene& scene, const Object& o, double time, uint32_t height, bool finest) {
  const std::vector<SphereLod>& lods = scene.geometry.sphereLods;
  if (lods.empty()) return {PRISM_SPHERE_SEGMENTS, o.geometry};
  const glm::mat4 model = objectTransform(o, time);
  const float radius = glm::length(glm::vec3(model[0]));
  const Camera& camera = scene.camera;
  const float nearest = glm::length(glm::vec3(model[3]) - camera.position) - radius;  // along the view ray
  if (finest || !(nearest > 0.0f)) return lods.front();
  const float pixelsPerUnit = camera.orthographic ? 0.5f * float(height) / camera.ymag
                                                  : 0.5f * float(height) / (nearest * std::tan(glm::radians(0.5f * camera.fovY)));
  for (size_t k = lods.size(); k-- > 1;) {
    const double a = PRISM_SPHERE_FACE_ANGLE(lods[k].segments);  // (as shade.vert circumscribes)
    if (double(radius) * (1.0 / std::cos(a) - 1.0) * double(pixelsPerUnit) <= PRISM_SPHERE_LOD_PIXELS) return lods[k];
  }
  return lods.front();
}

bool drawsSilhouette(const Scene& scene, uint32_t object, double time, std::span<const std::array<glm::vec3, 2>> bounds) {
  const Object& o = scene.objects.at(object);
  if (o.type != Object::Type::Sphere || scene.geometry.sphereLods.empty() || bounds.size() != scene.objects.size()) return false;
  const glm::mat4 model = objectTransform(o, time);
  const float radius = glm::length(glm::vec3(model[0]));
  const float r1 = glm::length(glm::vec3(model[1])), r2 = glm::length(glm::vec3(model[2]));
  if (!(radius > 0.0f) || std::abs(r1 - radius) > 1e-5f * radius || std::abs(r2 - radius) > 1e-5f * radius) return false;
  const glm::vec3 c(model[3]);
  // The ball, with a margin for rounding (the octagon placed in float, transformed on the device).
  const float ball = float(PRISM_SILHOUETTE_SCALE) * radius * 1.001f;
  const Camera& camera = scene.camera;
  const glm::vec3 forward = glm::normalize(camera.target - camera.position);
  const float along = glm::dot(c - camera.position, forward);
  const auto [zn, zf] = cameraDepthRange(camera);
  if (!(along - ball > zn * 1.001f && along + ball < zf * 0.999f)) return false;
  for (uint32_t j = 0; j < uint32_t(bounds.size()); ++j) {
    if (j == object) continue;
    const glm::vec3 nearest = glm::clamp(c, bounds[j][0], bounds[j][1]);
    const glm::vec3 gap = c - nearest;
    if (!(glm::dot(gap, gap) > ball * ball)) return false;  // (bounds not finite: near)
  }
  return true;
}

glm::mat4 silhouettePlacement(const Camera& camera, const Object& o, double time) {
  const glm::mat4 model = objectTransform(o, time);
  const glm::dvec3 c = glm::dvec3(glm::vec3(model[3]));
  const double r = glm::length(glm::dvec3(glm::vec3(model[0])));
  glm::dvec3 u, centre;
  double rho;
  if (!camera.orthographic) {
    const glm::dvec3 e = c - glm::dvec3(camera.position);
    const double d = glm::length(e);
    u = e / d;
    centre = c - (r * r / d) * u;
    rho = r * std::sqrt(std::max(d * d - r * r, 0.0)) / d;
  } else {
    u = glm::normalize(glm::dvec3(camera.target - camera.position));
    centre = c;
    rho = r;
  }
  const glm::dvec3 e1 = glm::normalize(glm::cross(u, std::abs(u.y) < 0.9 ? glm::dvec3(0.0, 1.0, 0.0) : glm::dvec3(1.0, 0.0, 0.0)));
  const glm::dvec3 e2 = glm::cross(e1, u);  // (cross(e1, e2) = -u: +z of the octagon faces the camera)
  const double s = rho * PRISM_SILHOUETTE_SCALE;
  return glm::mat4(glm::vec4(glm::vec3(s * e1), 0.0f), glm::vec4(glm::vec3(s * e2), 0.0f), glm::vec4(glm::vec3(-u), 0.0f),
                   glm::vec4(glm::vec3(centre), 1.0f));
}

}  // namespace prism
