#include <cmath>
#include <limits>

#include "scene/scene.h"

namespace prism {

namespace {

// Where the ray o + t d (t > 0) crosses the triangle (a, b, c) (Moller-Trumbore): t, else -1.
double crossing(const glm::dvec3& o, const glm::dvec3& d, const glm::dvec3& a, const glm::dvec3& b, const glm::dvec3& c) {
  const glm::dvec3 e1 = b - a, e2 = c - a, p = glm::cross(d, e2);
  const double det = glm::dot(e1, p);
  if (std::abs(det) < 1e-300) return -1.0;
  const double inv = 1.0 / det;
  const glm::dvec3 s = o - a;
  const double u = glm::dot(s, p) * inv;
  if (u < 0.0 || u > 1.0) return -1.0;
  const glm::dvec3 q = glm::cross(s, e1);
  const double v = glm::dot(d, q) * inv;
  if (v < 0.0 || u + v > 1.0) return -1.0;
  const double t = glm::dot(e2, q) * inv;
  return t > 0.0 ? t : -1.0;
}

// A mesh contains the point q (object space) when rays along three unrelated directions each
// cross its surface an odd number of times (a closed mesh gives every ray the same parity, an open
// one, a quad or a bowl, not all three) and each leaves through the back of the nearest triangle
// it crosses (counter-clockwise seen from outside): a room modelled with its faces turned inwards
// is seen from inside as it was made to be, not as an object's inside.
bool meshContains(const Scene& scene, const Object& o, const glm::dvec3& q) {
  static const glm::dvec3 dirs[3] = {glm::normalize(glm::dvec3(0.5377, 0.8034, 0.2551)),
                                     glm::normalize(glm::dvec3(-0.6513, 0.1147, 0.7503)),
                                     glm::normalize(glm::dvec3(0.3162, -0.8813, -0.3519))};
  const GeometryRange& g = o.geometry;
  for (const glm::dvec3& d : dirs) {
    uint32_t crossings = 0;
    double nearest = std::numeric_limits<double>::infinity();
    bool leaves = false;
    for (uint32_t t = 0; t < g.triangleCount; ++t) {
      const glm::uvec4 v = scene.geometry.triangles[g.firstTriangle + t].v;
      auto at = [&](uint32_t k) { return glm::dvec3(scene.geometry.vertices[g.firstVertex + v[k]].position); };
      const glm::dvec3 a = at(0), b = at(1), c = at(2);
      const double hit = crossing(q, d, a, b, c);
      if (hit < 0.0) continue;
      ++crossings;
      if (hit < nearest) {
        nearest = hit;
        leaves = glm::dot(glm::cross(b - a, c - a), d) > 0.0;
      }
    }
    if (crossings % 2 == 0 || !leaves) return false;
  }
  return true;
}

}  // namespace

int containingObject(const Scene& scene, const glm::vec3& point, double time) {
  int best = -1;
  double bestVolume = std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const Object& o = scene.objects[i];
    if (o.type == Object::Type::Plane) continue;
    const auto b = objectBounds(scene, o, time);
    if (glm::any(glm::lessThanEqual(point, b[0])) || glm::any(glm::greaterThanEqual(point, b[1]))) continue;
    const glm::dvec3 q = glm::dvec3(glm::inverse(glm::dmat4(objectTransform(o, time))) * glm::dvec4(glm::dvec3(point), 1.0));
    bool inside = false;
    if (o.type == Object::Type::Sphere) inside = glm::dot(q, q) < 1.0;
    else if (o.type == Object::Type::Box) inside = glm::all(glm::lessThan(glm::abs(q), glm::dvec3(1.0)));
    else inside = meshContains(scene, o, q);  // meshes and tori (traced as their meshes)
    const glm::dvec3 size = glm::dvec3(b[1] - b[0]);
    const double volume = size.x * size.y * size.z;
    if (inside && volume < bestVolume) {
      best = int(i);
      bestVolume = volume;
    }
  }
  return best;
}

}  // namespace prism
