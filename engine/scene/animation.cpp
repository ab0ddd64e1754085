// Where things are at a time: object transforms (orbits, spins, keyframes), the probe's position
// and world-space bounds. The probe render and the rasterizer both place objects with these.
#include <algorithm>
#include <cmath>
#include <limits>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>
#include <glm/gtx/quaternion.hpp>

#include "scene/scene.h"

namespace prism {
namespace {

// 2 pi (time / period), as a rotation about `axis`.
glm::quat turn(glm::vec3 axis, float period, double time) {
  double angle = 2.0 * M_PI * std::fmod(time / period, 1.0);
  return glm::angleAxis(float(angle), glm::normalize(axis));
}

glm::vec3 keyframePosition(const std::vector<Keyframe>& keys, double time) {
  if (time <= keys.front().time) return keys.front().position;
  if (time >= keys.back().time) return keys.back().position;
  auto next = std::upper_bound(keys.begin(), keys.end(), time, [](double t, const Keyframe& k) { return t < k.time; });
  auto prev = next - 1;
  double s = (time - prev->time) / (double(next->time) - prev->time);
  return glm::vec3(glm::mix(glm::dvec3(prev->position), glm::dvec3(next->position), s));
}

// The canonical shape (unit sphere, cube [-1, 1]^3, square [-1, 1]^2 in y = 0) at its size.
glm::mat4 shapeMatrix(const Object& o) {
  const glm::mat4 id(1.0f);
  switch (o.type) {
    case Object::Type::Sphere: return glm::scale(id, glm::vec3(o.radius));
    case Object::Type::Box: return glm::scale(id, o.halfExtents);
    case Object::Type::Plane:
      return glm::mat4_cast(glm::rotation(glm::vec3(0.0f, 1.0f, 0.0f), o.normal)) *
             glm::scale(id, glm::vec3(0.5f * o.size.x, 1.0f, 0.5f * o.size.y));
    case Object::Type::Torus: return glm::scale(id, glm::vec3(o.majorRadius));
    case Object::Type::Mesh: break;
  }
  return id;
}

}  // namespace

glm::vec3 objectCenter(const Object& object, double time) {
  glm::vec3 p = object.keyframes.empty() ? object.center : keyframePosition(object.keyframes, time);
  if (!object.orbit) return p;
  const Orbit& o = *object.orbit;
  return o.center + turn(o.axis, o.period, time) * (p - o.center);
}

glm::mat4 objectTransform(const Object& object, double time) {
  const glm::vec3 r = glm::radians(object.rotation);
  glm::quat q = glm::angleAxis(r.z, glm::vec3(0, 0, 1)) * glm::angleAxis(r.y, glm::vec3(0, 1, 0)) *
                glm::angleAxis(r.x, glm::vec3(1, 0, 0));
  if (object.spin) q = turn(object.spin->axis, object.spin->period, time) * q;
  return glm::translate(glm::mat4(1.0f), objectCenter(object, time)) * glm::mat4_cast(q) *
         glm::scale(glm::mat4(1.0f), object.scale) * shapeMatrix(object);
}

glm::vec3 probePosition(const Scene& scene, double time) {
  if (scene.probe.position) return *scene.probe.position;
  for (const auto& o : scene.objects)
    if (o.hero) return objectCenter(o, time);
  return glm::vec3(0.0f);
}

std::array<glm::vec3, 2> objectBounds(const Scene& scene, const Object& object, double time) {
  glm::vec3 lo(-1.0f), hi(1.0f);
  if (object.type == Object::Type::Plane) lo.y = hi.y = 0.0f;
  bool meshLike = object.type == Object::Type::Mesh || object.type == Object::Type::Torus;
  if (meshLike && object.geometry.firstNode < scene.geometry.nodes.size()) {
    const gpu::GpuBvhNode& root = scene.geometry.nodes[object.geometry.firstNode];
    lo = glm::vec3(root.boundsMin);
    hi = glm::vec3(root.boundsMax);
  }
  glm::mat4 m = objectTransform(object, time);
  glm::vec3 wlo(std::numeric_limits<float>::infinity()), whi(-std::numeric_limits<float>::infinity());
  for (int corner = 0; corner < 8; ++corner) {
    glm::vec3 c((corner & 1) ? hi.x : lo.x, (corner & 2) ? hi.y : lo.y, (corner & 4) ? hi.z : lo.z);
    glm::vec3 w = glm::vec3(m * glm::vec4(c, 1.0f));
    wlo = glm::min(wlo, w);
    whi = glm::max(whi, w);
  }
  return {wlo, whi};
}

glm::mat4 cameraView(const Camera& cam) { return glm::lookAt(cam.position, cam.target, cam.up); }

std::array<float, 2> cameraDepthRange(const Camera& cam) {
  return cam.orthographic ? std::array<float, 2>{cam.znear, cam.zfar} : std::array<float, 2>{0.05f, 1000.0f};
}

glm::mat4 cameraProjection(const Camera& cam, float aspect) {
  const auto [zn, zf] = cameraDepthRange(cam);
  glm::mat4 proj = cam.orthographic ? glm::orthoRH_ZO(-cam.ymag * aspect, cam.ymag * aspect, -cam.ymag, cam.ymag, zf, zn)
                                    : glm::perspectiveRH_ZO(glm::radians(cam.fovY), aspect, zf, zn);
  proj[1][1] *= -1.0f;
  return proj;
}

glm::vec4 objectBall(const Scene& scene, const Object& object, double time) {
  if (object.type == Object::Type::Sphere) {  // exact
    const glm::mat4 model = objectTransform(object, time);
    return glm::vec4(glm::vec3(model[3]), glm::length(glm::vec3(model[0])));
  }
  const auto b = objectBounds(scene, object, time);
  return glm::vec4(0.5f * (b[0] + b[1]), 0.5f * glm::length(b[1] - b[0]));
}

}  // namespace prism
