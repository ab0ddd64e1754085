#include "scene/scene.h"

#include <cmath>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include <glm/gtc/quaternion.hpp>

#include "vk/check.h"

namespace prism {
namespace {

using json = nlohmann::json;

// Reads one JSON object strictly: typed getters record the keys they consume, and finish()
// rejects any key nobody asked for. Every message names the file and the field path.
class Reader {
 public:
  Reader(const json& j, std::string path, const std::string& file) : j_(j), path_(std::move(path)), file_(file) {
    if (!j_.is_object()) fail("must be an object");
  }

  [[noreturn]] void fail(const std::string& what, const std::string& key = "") const {
    std::string field = key.empty() ? path_ : (path_.empty() ? key : path_ + "." + key);
    throw Error(file_ + ": " + (field.empty() ? "" : field + ": ") + what);
  }

  bool has(const std::string& key) {
    seen_.insert(key);
    return j_.contains(key);
  }

  float number(const std::string& key, float def, float lo, float hi) {
    if (!has(key)) return def;
    const json& v = j_.at(key);
    if (!v.is_number()) fail("must be a number", key);
    double d = v.get<double>();
    if (!std::isfinite(d) || d < lo || d > hi) {
      std::ostringstream s;
      s << "value " << d << " is out of range [" << lo << ", " << hi << "]";
      fail(s.str(), key);
    }
    return float(d);
  }

  uint32_t integer(const std::string& key, uint32_t def, uint32_t lo, uint32_t hi) {
    if (!has(key)) return def;
    const json& v = j_.at(key);
    if (!v.is_number_integer() && !v.is_number_unsigned()) fail("must be an integer", key);
    long long x = v.get<long long>();
    if (x < lo || x > hi)
      fail("value " + std::to_string(x) + " is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]", key);
    return uint32_t(x);
  }

  bool boolean(const std::string& key, bool def) {
    if (!has(key)) return def;
    if (!j_.at(key).is_boolean()) fail("must be true or false", key);
    return j_.at(key).get<bool>();
  }

  std::string string(const std::string& key, const std::string& def, bool required = false) {
    if (!has(key)) {
      if (required) fail("is required", key);
      return def;
    }
    if (!j_.at(key).is_string()) fail("must be a string", key);
    return j_.at(key).get<std::string>();
  }

  glm::vec3 vec3(const std::string& key, glm::vec3 def, float lo = -1e6f, float hi = 1e6f) {
    if (!has(key)) return def;
    const json& v = j_.at(key);
    if (!v.is_array() || v.size() != 3) fail("must be an array of 3 numbers", key);
    glm::vec3 r;
    for (int i = 0; i < 3; ++i) {
      if (!v[i].is_number()) fail("must be an array of 3 numbers", key);
      double d = v[i].get<double>();
      if (!std::isfinite(d) || d < lo || d > hi) {
        std::ostringstream s;
        s << "component " << i << " = " << d << " is out of range [" << lo << ", " << hi << "]";
        fail(s.str(), key);
      }
      r[i] = float(d);
    }
    return r;
  }

  Reader object(const std::string& key) {
    has(key);
    return Reader(j_.at(key), join(key), file_);
  }
  const json& raw(const std::string& key) {
    has(key);
    return j_.at(key);
  }
  std::string join(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

  void finish() const {
    for (auto it = j_.begin(); it != j_.end(); ++it)
      if (!seen_.count(it.key())) fail("unknown field", it.key());
  }

 private:
  const json& j_;
  std::string path_;
  const std::string& file_;
  std::set<std::string> seen_;
};

glm::vec3 nonZero(Reader& r, const std::string& key, glm::vec3 def) {
  glm::vec3 v = r.vec3(key, def);
  if (glm::dot(v, v) < 1e-12f) r.fail("must not be the zero vector", key);
  return v;
}

Material parseMaterial(Reader r, const std::string& name) {
  Material m;
  m.name = name;
  m.baseColor = r.vec3("baseColor", m.baseColor, 0.0f, 1.0f);
  m.metallic = r.number("metallic", m.metallic, 0.0f, 1.0f);
  m.roughness = r.number("roughness", m.roughness, 0.0f, 1.0f);
  m.ior = r.number("ior", m.ior, 1.0f, 5.0f);
  m.transmission = r.number("transmission", m.transmission, 0.0f, 1.0f);
  m.emissive = r.vec3("emissive", m.emissive, 0.0f, 1e6f);
  r.finish();
  return m;
}

}  // namespace

Scene parseScene(std::string_view text, const std::string& name, const std::filesystem::path& baseDir) {
  json j;
  try {
    j = json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    size_t line = 1, column = 1;
    for (size_t i = 0; i + 1 < e.byte && i < text.size(); ++i) {
      if (text[i] == '\n') ++line, column = 1;
      else ++column;
    }
    std::string what = e.what();
    auto pos = what.find("syntax error");
    throw Error(name + ": invalid JSON at line " + std::to_string(line) + ", column " + std::to_string(column) + ": " +
                (pos == std::string::npos ? what : what.substr(pos)));
  }
  Scene s;
  Reader root(j, "", name);

  if (root.has("camera")) {
    Reader c = root.object("camera");
    s.camera.position = c.vec3("position", s.camera.position);
    s.camera.target = c.vec3("target", s.camera.target);
    s.camera.up = nonZero(c, "up", s.camera.up);
    s.camera.fovY = c.number("fovY", s.camera.fovY, 1.0f, 170.0f);
    s.camera.exposure = c.number("exposure", s.camera.exposure, 1e-6f, 1e6f);
    if (glm::length(s.camera.target - s.camera.position) < 1e-6f) c.fail("position and target must differ");
    c.finish();
  }

  if (!root.has("environment")) root.fail("is required", "environment");
  {
    Reader e = root.object("environment");
    bool hasFile = e.has("file"), hasColor = e.has("color");
    if (hasFile == hasColor) e.fail("needs exactly one of 'file' or 'color'");
    if (hasFile) {
      std::filesystem::path f = e.string("file", "");
      if (f.empty()) e.fail("must not be empty", "file");
      s.environment.file = f.is_absolute() ? f : baseDir / f;
      std::error_code ec;
      if (!std::filesystem::is_regular_file(s.environment.file, ec))
        e.fail("file '" + s.environment.file.string() + "' does not exist", "file");
    } else {
      s.environment.color = e.vec3("color", s.environment.color, 0.0f, 1e6f);
    }
    s.environment.intensity = e.number("intensity", 1.0f, 0.0f, 1e6f);
    e.finish();
  }

  std::map<std::string, uint32_t> materialIndex;
  if (root.has("materials")) {
    const json& mats = root.raw("materials");
    if (!mats.is_object()) root.fail("must be an object mapping names to materials", "materials");
    for (auto it = mats.begin(); it != mats.end(); ++it) {
      materialIndex[it.key()] = uint32_t(s.materials.size());
      s.materials.push_back(parseMaterial(Reader(it.value(), "materials." + it.key(), name), it.key()));
    }
  }

  if (root.has("objects")) {
    const json& objs = root.raw("objects");
    if (!objs.is_array()) root.fail("must be an array", "objects");
    for (size_t i = 0; i < objs.size(); ++i) {
      Reader o(objs[i], "objects[" + std::to_string(i) + "]", name);
      Object obj;
      std::string type = o.string("type", "", true);
      if (type != "sphere") o.fail("unknown object type '" + type + "' (known: sphere)", "type");
      obj.center = o.vec3("center", obj.center);
      obj.radius = o.number("radius", obj.radius, 1e-4f, 1e5f);
      std::string mat = o.string("material", "", true);
      auto m = materialIndex.find(mat);
      if (m == materialIndex.end()) o.fail("unknown material '" + mat + "'", "material");
      obj.material = m->second;
      obj.hero = o.boolean("hero", false);
      if (o.has("animation")) {
        Reader a = o.object("animation");
        if (a.has("orbit")) {
          Reader ob = a.object("orbit");
          Orbit orbit;
          orbit.center = ob.vec3("center", orbit.center);
          orbit.axis = nonZero(ob, "axis", orbit.axis);
          orbit.period = ob.number("period", orbit.period, -1e6f, 1e6f);
          if (std::abs(orbit.period) < 1e-3f) ob.fail("must not be zero", "period");
          ob.finish();
          obj.orbit = orbit;
        }
        a.finish();
      }
      o.finish();
      s.objects.push_back(obj);
    }
  }
  int heroes = 0;
  for (const auto& o : s.objects) heroes += o.hero;
  if (heroes > 1) root.fail("at most one object may be the hero (the probe's owner)", "objects");

  if (root.has("lights")) {
    const json& ls = root.raw("lights");
    if (!ls.is_array()) root.fail("must be an array", "lights");
    for (size_t i = 0; i < ls.size(); ++i) {
      Reader l(ls[i], "lights[" + std::to_string(i) + "]", name);
      Light light;
      std::string type = l.string("type", "", true);
      if (type == "directional") {
        light.type = Light::Type::Directional;
        light.direction = glm::normalize(nonZero(l, "direction", light.direction));
      } else if (type == "point") {
        light.type = Light::Type::Point;
        light.position = l.vec3("position", light.position);
      } else {
        l.fail("unknown light type '" + type + "' (known: directional, point)", "type");
      }
      light.color = l.vec3("color", light.color, 0.0f, 1e6f);
      light.intensity = l.number("intensity", light.intensity, 0.0f, 1e9f);
      l.finish();
      s.lights.push_back(light);
    }
  }

  if (root.has("probe")) {
    Reader p = root.object("probe");
    if (p.has("position")) s.probe.position = p.vec3("position", glm::vec3(0.0f));
    // The upper bound here is the format's; the device limit (maxImageDimensionCube) is checked
    // when the probe is created.
    s.probe.size = p.integer("size", s.probe.size, 1, 65536);
    p.finish();
  }
  root.finish();
  return s;
}

Scene loadScene(const std::filesystem::path& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw Error(file.string() + ": no such scene file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(file.string() + ": cannot open scene file");
  std::stringstream ss;
  ss << in.rdbuf();
  std::filesystem::path base = std::filesystem::absolute(file, ec).parent_path();
  Scene s = parseScene(ss.str(), file.string(), base);
  s.file = file;
  return s;
}

glm::vec3 objectCenter(const Object& object, double time) {
  if (!object.orbit) return object.center;
  const Orbit& o = *object.orbit;
  double angle = 2.0 * M_PI * std::fmod(time / o.period, 1.0);
  glm::quat q = glm::angleAxis(float(angle), glm::normalize(o.axis));
  return o.center + q * (object.center - o.center);
}

glm::vec3 probePosition(const Scene& scene, double time) {
  if (scene.probe.position) return *scene.probe.position;
  for (const auto& o : scene.objects)
    if (o.hero) return objectCenter(o, time);
  return glm::vec3(0.0f);
}

}  // namespace prism
