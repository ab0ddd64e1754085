// An orbit camera around the scene camera's target: yaw about world +Y, pitch above/below the
// horizon (kept short of the poles), distance along the view direction.
#pragma once
#include <algorithm>
#include <cmath>

#include <glm/glm.hpp>

#include "scene/scene.h"

namespace prism::view {

struct OrbitCamera {
  glm::vec3 target{0.0f};
  float distance = 5.0f;
  float yaw = 0.0f;    // radians, 0: looking down -Z (the camera on +Z)
  float pitch = 0.0f;  // radians, positive: the camera above the target

  static constexpr float kRadiansPerPixel = 0.005f;
  static constexpr float kZoomPerStep = 0.9f;  // distance factor per wheel step towards the target
  static constexpr float kMaxPitch = 1.55f;    // about 89 degrees
  static constexpr float kMinDistance = 0.05f, kMaxDistance = 500.0f;

  // The orbit that reproduces `camera` (its up vector becomes world +Y).
  static OrbitCamera from(const Camera& camera) {
    OrbitCamera o;
    o.target = camera.target;
    glm::vec3 offset = camera.position - camera.target;
    o.distance = std::clamp(glm::length(offset), kMinDistance, kMaxDistance);
    glm::vec3 d = glm::length(offset) > 0.0f ? offset / glm::length(offset) : glm::vec3(0, 0, 1);
    o.pitch = std::clamp(std::asin(std::clamp(d.y, -1.0f, 1.0f)), -kMaxPitch, kMaxPitch);
    o.yaw = std::atan2(d.x, d.z);
    return o;
  }

  // A drag of (dx, dy) pixels: right turns the camera around to the right, down lifts it.
  void orbit(double dx, double dy) {
    yaw -= float(dx) * kRadiansPerPixel;
    pitch = std::clamp(pitch + float(dy) * kRadiansPerPixel, -kMaxPitch, kMaxPitch);
  }

  // Positive steps move towards the target.
  void zoom(double steps) {
    distance = std::clamp(distance * std::pow(kZoomPerStep, float(steps)), kMinDistance, kMaxDistance);
  }

  void apply(Camera& camera) const {
    glm::vec3 d{std::cos(pitch) * std::sin(yaw), std::sin(pitch), std::cos(pitch) * std::cos(yaw)};
    camera.target = target;
    camera.position = target + distance * d;
    camera.up = {0.0f, 1.0f, 0.0f};
  }
};

}  // namespace prism::view
