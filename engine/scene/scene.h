// The scene description (docs/SCENE.md): parsed strictly from JSON, every path resolved against
// the scene file's own directory, every error naming the file and the field.
#pragma once
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <glm/glm.hpp>

namespace prism {

struct Material {
  std::string name;
  glm::vec3 baseColor{0.8f};
  float metallic = 0.0f;
  float roughness = 0.5f;
  float ior = 1.5f;
  float transmission = 0.0f;
  glm::vec3 emissive{0.0f};
};

// Circular motion of an object's center around `center` in the plane orthogonal to `axis`.
struct Orbit {
  glm::vec3 center{0.0f};
  glm::vec3 axis{0.0f, 1.0f, 0.0f};
  float period = 4.0f;  // seconds per revolution (negative: clockwise about axis)
};

struct Object {
  enum class Type { Sphere };
  Type type = Type::Sphere;
  glm::vec3 center{0.0f};
  float radius = 1.0f;
  uint32_t material = 0;
  bool hero = false;  // owns the probe: left out of it
  std::optional<Orbit> orbit;
};

struct Light {
  enum class Type { Directional, Point };
  Type type = Type::Directional;
  glm::vec3 direction{0.0f, -1.0f, 0.0f};  // directional: the way the light travels
  glm::vec3 position{0.0f};                // point
  glm::vec3 color{1.0f};
  float intensity = 1.0f;
};

struct Camera {
  glm::vec3 position{0.0f, 1.0f, 5.0f};
  glm::vec3 target{0.0f};
  glm::vec3 up{0.0f, 1.0f, 0.0f};
  float fovY = 45.0f;  // degrees
  float exposure = 1.0f;
};

struct Environment {
  std::filesystem::path file;  // lat-long HDR/EXR; empty: constant `color`
  glm::vec3 color{0.0f};
  float intensity = 1.0f;
};

struct ProbeSettings {
  std::optional<glm::vec3> position;  // default: the hero's center, else the origin
  uint32_t size = 128;                // face size in texels
};

struct Scene {
  std::filesystem::path file;  // where it was loaded from ("" for a string)
  Camera camera;
  Environment environment;
  std::vector<Material> materials;
  std::vector<Object> objects;
  std::vector<Light> lights;
  ProbeSettings probe;
};

// Throws prism::Error "<file>: <field path>: <what is wrong>".
Scene loadScene(const std::filesystem::path& file);
// `name` is used in messages and `baseDir` resolves relative paths.
Scene parseScene(std::string_view json, const std::string& name, const std::filesystem::path& baseDir);

// Where an object's center is at `time` seconds.
glm::vec3 objectCenter(const Object& object, double time);
glm::vec3 probePosition(const Scene& scene, double time);

}  // namespace prism
