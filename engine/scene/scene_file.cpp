// The scene file: strict JSON (every field checked, unknown keys rejected), parsed into a Scene.
#include "scene/scene.h"


#include <algorithm>
#include <array>
#include <bit>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "base/error.h"
#include "base/strings.h"
#include "scene/bvh.h"
#include "shared.h"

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
  bool isString(const std::string& key) { return has(key) && j_.at(key).is_string(); }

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
    // Unsigned first: 18446744073709551615 read as a signed value would be reported as -1.
    const std::string value = v.is_number_unsigned() ? std::to_string(v.get<unsigned long long>())
                                                     : std::to_string(v.get<long long>());
    const bool inRange = v.is_number_unsigned() ? v.get<unsigned long long>() >= lo && v.get<unsigned long long>() <= hi
                                                : v.get<long long>() >= lo && v.get<long long>() <= hi;
    if (!inRange)
      fail("value " + value + " is out of range [" + std::to_string(lo) + ", " + std::to_string(hi) + "]", key);
    return uint32_t(v.get<long long>());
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

  void require(const std::string& key) {
    if (!has(key)) fail("is required", key);
  }

  // `shape` overrides the wrong-type message.
  template <int N>
  glm::vec<N, float> vec(const std::string& key, glm::vec<N, float> def, float lo = -1e6f, float hi = 1e6f,
                         const std::string& shape = "") {
    if (!has(key)) return def;
    const json& v = j_.at(key);
    const std::string what = shape.empty() ? "must be an array of " + std::to_string(N) + " numbers" : shape;
    if (!v.is_array() || v.size() != N) fail(what, key);
    glm::vec<N, float> r;
    for (int i = 0; i < N; ++i) {
      if (!v[i].is_number()) fail(what, key);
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
  glm::vec3 vec3(const std::string& key, glm::vec3 def, float lo = -1e6f, float hi = 1e6f) { return vec<3>(key, def, lo, hi); }
  // One number for all three components, or three.
  glm::vec3 vec3OrNumber(const std::string& key, glm::vec3 def, float lo, float hi) {
    if (has(key) && j_.at(key).is_number()) return glm::vec3(number(key, 0.0f, lo, hi));
    return vec<3>(key, def, lo, hi, "must be a number or an array of 3 numbers");
  }

  Reader object(const std::string& key) {
    has(key);
    return Reader(j_.at(key), join(key), file_);
  }
  // Element i of the array at `key` (the caller checked that it is one).
  Reader element(const std::string& key, size_t i) {
    has(key);
    return Reader(j_.at(key)[i], join(key) + "[" + std::to_string(i) + "]", file_);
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

// A path resolved against the scene's directory that must name an existing file.
std::filesystem::path existingFile(Reader& r, const std::string& key, const std::filesystem::path& baseDir) {
  std::filesystem::path f = r.string(key, "", true);
  if (f.empty()) r.fail("must not be empty", key);
  f = f.is_absolute() ? f : baseDir / f;
  std::error_code ec;
  if (std::filesystem::is_directory(f, ec)) r.fail("'" + f.string() + "' is a directory, not a file", key);
  if (!std::filesystem::is_regular_file(f, ec)) r.fail("file '" + f.string() + "' does not exist", key);
  return f;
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
  m.thickness = r.number("thickness", m.thickness, 0.0f, 1e6f);
  m.attenuationColor = r.vec3("attenuationColor", m.attenuationColor, 0.0f, 1.0f);
  if (r.has("attenuationDistance")) m.attenuationDistance = r.number("attenuationDistance", 1.0f, 1e-6f, 1e9f);
  m.dispersion = r.number("dispersion", m.dispersion, 0.0f, 10.0f);
  r.finish();
  return m;
}

// A turn about `axis` every `period` seconds (orbit and spin).
void parseTurn(Reader& r, glm::vec3& axis, float& period) {
  axis = nonZero(r, "axis", axis);
  period = r.number("period", period, -1e6f, 1e6f);
  if (std::abs(period) < 1e-3f) r.fail("must not be zero", "period");
}

std::vector<Keyframe> parseKeyframes(Reader& a) {
  const json& list = a.raw("keyframes");
  if (!list.is_array() || list.empty()) a.fail("must be a non-empty array of {\"time\", \"position\"}", "keyframes");
  std::vector<Keyframe> keys;
  for (size_t k = 0; k < list.size(); ++k) {
    Reader r = a.element("keyframes", k);
    r.require("time");
    r.require("position");
    Keyframe key{r.number("time", 0.0f, -1e6f, 1e6f), r.vec3("position", glm::vec3(0.0f))};
    if (k > 0 && !(key.time > keys.back().time)) {
      std::ostringstream msg;
      msg << "must be greater than the previous keyframe's time (" << keys.back().time << ")";
      r.fail(msg.str(), "time");
    }
    r.finish();
    keys.push_back(key);
  }
  return keys;
}

void parseAnimation(Reader a, Object& obj) {
  if (a.has("orbit")) {
    Reader r = a.object("orbit");
    Orbit orbit;
    orbit.center = r.vec3("center", orbit.center);
    parseTurn(r, orbit.axis, orbit.period);
    r.finish();
    obj.orbit = orbit;
  }
  if (a.has("spin")) {
    Reader r = a.object("spin");
    Spin spin;
    parseTurn(r, spin.axis, spin.period);
    r.finish();
    obj.spin = spin;
  }
  if (a.has("keyframes")) obj.keyframes = parseKeyframes(a);
  a.finish();
}

// Each shape's triangles enter the scene's geometry once: the generated sphere, box and square on
// first use, each mesh file (with its BVH) the first time an object names it.
class Shapes {
 public:
  explicit Shapes(SceneGeometry& g) : g_(g) {}

  GeometryRange analytic(Object::Type type) {
    std::optional<GeometryRange>& slot = analytic_[size_t(type)];
    if (!slot && type == Object::Type::Sphere) {
      static_assert(PRISM_SPHERE_RINGS * 2 == PRISM_SPHERE_SEGMENTS && (PRISM_SPHERE_SEGMENTS >> (PRISM_SPHERE_LODS - 1)) >= 8);
      for (uint32_t lod = 0, segments = PRISM_SPHERE_SEGMENTS; lod < PRISM_SPHERE_LODS; ++lod, segments /= 2)
        g_.sphereLods.push_back({segments, g_.append(makeUvSphere(segments, segments / 2))});
      g_.sphereSilhouette = g_.append(makeOctagon());
      slot = g_.sphereLods.front().range;
    }
    if (!slot) slot = g_.append(type == Object::Type::Box ? makeBox() : makeQuad());
    return *slot;
  }

  GeometryRange mesh(const std::filesystem::path& file) {
    auto key = file.lexically_normal();
    auto it = meshes_.find(key);
    if (it != meshes_.end()) return it->second;
    const std::string ext = lowerExtension(file);
    Mesh m = ext == ".gltf" || ext == ".glb" ? loadGltf(file) : loadObj(file);
    std::vector<gpu::GpuBvhNode> bvh = buildBvh(m);
    return meshes_[key] = g_.append(m, bvh);
  }

 private:
  SceneGeometry& g_;
  std::array<std::optional<GeometryRange>, 3> analytic_;
  std::map<std::filesystem::path, GeometryRange> meshes_;
  std::map<float, GeometryRange> tori_;

 public:
  // A ring of radius 1 with tube `tube` (the object scales it by its major radius), with its BVH.
  GeometryRange torus(float tube) {
    auto it = tori_.find(tube);
    if (it != tori_.end()) return it->second;
    Mesh m = makeTorus(tube, 128, 48);
    std::vector<gpu::GpuBvhNode> bvh = buildBvh(m);
    return tori_[tube] = g_.append(m, bvh);
  }
};

const std::map<std::string, Object::Type> kObjectTypes = {{"box", Object::Type::Box},
                                                          {"mesh", Object::Type::Mesh},
                                                          {"plane", Object::Type::Plane},
                                                          {"sphere", Object::Type::Sphere},
                                                          {"torus", Object::Type::Torus}};

// The shape's own fields; everything else is common to all objects.
// ownMaterials: a glTF mesh with no `material` (its geometry comes with its materials, later).
void parseShape(Reader& o, Object& obj, const std::filesystem::path& baseDir, Shapes& shapes, bool ownMaterials) {
  switch (obj.type) {
    case Object::Type::Sphere:
      obj.radius = o.number("radius", obj.radius, 1e-4f, 1e5f);
      if (obj.scale.x != obj.scale.y || obj.scale.y != obj.scale.z)
        o.fail("a sphere's scale must be uniform (one number or three equal ones)", "scale");
      break;
    case Object::Type::Box:
      obj.halfExtents = o.vec3("halfExtents", obj.halfExtents, 1e-4f, 1e5f);
      break;
    case Object::Type::Plane:
      obj.normal = glm::normalize(nonZero(o, "normal", obj.normal));
      obj.size = o.vec<2>("size", obj.size, 1e-4f, 1e5f);
      break;
    case Object::Type::Torus:
      obj.majorRadius = o.number("majorRadius", obj.majorRadius, 1e-4f, 1e5f);
      obj.minorRadius = o.number("minorRadius", obj.minorRadius, 1e-5f, 1e5f);
      if (!(obj.minorRadius < obj.majorRadius)) o.fail("must be smaller than majorRadius", "minorRadius");
      obj.geometry = shapes.torus(obj.minorRadius / obj.majorRadius);
      return;
    case Object::Type::Mesh:
      obj.file = existingFile(o, "file", baseDir);
      if (ownMaterials && !isGltfFile(obj.file))
        o.fail("is required (only a glTF mesh brings materials of its own)", "material");
      if (ownMaterials) return;
      try {
        obj.geometry = shapes.mesh(obj.file);
      } catch (const Error& e) {
        o.fail(e.what(), "file");
      }
      return;
  }
  obj.geometry = shapes.analytic(obj.type);
}

// ownMaterials (out): a glTF mesh that keeps the file's materials (appendGltfObjects places it).
Object parseObject(Reader o, const std::map<std::string, uint32_t>& materialIndex, const std::filesystem::path& baseDir,
                   Shapes& shapes, bool& ownMaterials) {
  Object obj;
  std::string type = o.string("type", "", true);
  auto t = kObjectTypes.find(type);
  if (t == kObjectTypes.end()) {
    std::string known;
    for (const auto& [name, _] : kObjectTypes) known += (known.empty() ? "" : ", ") + name;
    o.fail("unknown object type '" + type + "' (known: " + known + ")", "type");
  }
  obj.type = t->second;
  const bool hasCenter = o.has("center"), hasPosition = o.has("position");
  if (hasCenter && hasPosition) o.fail("give 'center' or 'position', not both");
  const std::string positionKey = hasPosition ? "position" : "center";
  obj.center = o.vec3(positionKey, obj.center);
  obj.rotation = o.vec3("rotation", obj.rotation);
  obj.scale = o.vec3OrNumber("scale", obj.scale, 1e-4f, 1e4f);
  ownMaterials = obj.type == Object::Type::Mesh && !o.has("material");
  if (!ownMaterials) {
    std::string mat = o.string("material", "", true);
    auto m = materialIndex.find(mat);
    if (m == materialIndex.end()) o.fail("unknown material '" + mat + "'", "material");
    obj.material = m->second;
  }
  obj.hero = o.boolean("hero", false);
  if (o.has("animation")) parseAnimation(o.object("animation"), obj);
  if (!obj.keyframes.empty() && (hasCenter || hasPosition))
    o.fail("must not be given with animation.keyframes (the keyframes give the position)", positionKey);
  parseShape(o, obj, baseDir, shapes, ownMaterials);
  o.finish();
  return obj;
}




// nlohmann's messages quote the text they stopped at ("last read: '...'"), bytes as they are: a
// binary file's would reach the terminal raw. Bytes outside printable ASCII are shown as \xNN.
std::string printable(const std::string& s) {
  std::string out;
  for (unsigned char c : s) {
    if (c >= 0x20 && c < 0x7f) {
      out += char(c);
    } else {
      char hex[8];
      std::snprintf(hex, sizeof hex, "\\x%02x", c);
      out += hex;
    }
  }
  return out;
}

// The text as JSON; a syntax error is reported with its line and column.
json parseJson(std::string_view text, const std::string& name) {
  try {
    return json::parse(text.begin(), text.end());
  } catch (const json::parse_error& e) {
    size_t line = 1, column = 1;
    for (size_t i = 0; i + 1 < e.byte && i < text.size(); ++i) {
      if (text[i] == '\n') ++line, column = 1;
      else ++column;
    }
    std::string what = e.what();
    auto pos = what.find("syntax error");
    throw Error(name + ": invalid JSON at line " + std::to_string(line) + ", column " + std::to_string(column) + ": " +
                printable(pos == std::string::npos ? what : what.substr(pos)));
  } catch (const json::exception& e) {
    // Not a syntax error but still the text's fault, e.g. out_of_range.406 "number overflow
    // parsing '1e999'" (no position is given for those).
    std::string what = e.what();
    auto pos = what.find("] ");
    throw Error(name + ": invalid JSON: " + printable(pos == std::string::npos ? what : what.substr(pos + 2)));
  }
}

// "camera": where it is, where it looks, its field of view and exposure.
Camera parseCamera(Reader c) {
  Camera cam;
  cam.position = c.vec3("position", cam.position);
  cam.target = c.vec3("target", cam.target);
  cam.up = nonZero(c, "up", cam.up);
  cam.fovY = c.number("fovY", cam.fovY, 1.0f, 170.0f);
  if (c.has("ymag")) {  // orthographic: half the view's height
    cam.orthographic = true;
    cam.ymag = c.number("ymag", cam.ymag, 1e-6f, 1e6f);
  }
  cam.exposure = c.number("exposure", cam.exposure, 1e-6f, 1e6f);
  if (glm::length(cam.target - cam.position) < 1e-6f) c.fail("position and target must differ");
  c.finish();
  return cam;
}

// "environment": exactly one of a file (lat-long or OpenEXR cube), six face images or a colour.
Environment parseEnvironment(Reader e, const std::filesystem::path& baseDir) {
  Environment env;
  bool hasFile = e.has("file"), hasColor = e.has("color"), hasFaces = e.has("faces");
  if (int(hasFile) + int(hasColor) + int(hasFaces) != 1) e.fail("needs exactly one of 'file', 'faces' or 'color'");
  if (hasFile) {
    env.file = existingFile(e, "file", baseDir);
  } else if (hasFaces) {
    const json& faces = e.raw("faces");
    if (!faces.is_array() || faces.size() != 6)
      e.fail("must be an array of six image files (+X, -X, +Y, -Y, +Z, -Z)", "faces");
    for (size_t f = 0; f < 6; ++f) {
      if (!faces[f].is_string()) e.fail("must be an array of six image files", "faces");
      std::filesystem::path p = faces[f].get<std::string>();
      p = p.is_absolute() ? p : baseDir / p;
      std::error_code ec;
      if (!std::filesystem::is_regular_file(p, ec))
        e.fail("file '" + p.string() + "' does not exist", "faces[" + std::to_string(f) + "]");
      env.faces[f] = p;
    }
  } else {
    env.color = e.vec3("color", env.color, 0.0f, 1e6f);
  }
  env.intensity = e.number("intensity", 1.0f, 0.0f, 1e6f);
  e.finish();
  return env;
}

// "lights": directional and point lights.
std::vector<Light> parseLights(const json& ls, const std::string& name) {
  std::vector<Light> lights;
  for (size_t i = 0; i < ls.size(); ++i) {
    Reader l(ls[i], "lights[" + std::to_string(i) + "]", name);
    Light light;
    std::string type = l.string("type", "", true);
    if (type == "directional") {
      light.type = Light::Type::Directional;
      light.direction = glm::normalize(nonZero(l, "direction", light.direction));
    } else if (type == "point" || type == "spot") {
      light.type = type == "spot" ? Light::Type::Spot : Light::Type::Point;
      light.position = l.vec3("position", light.position);
      if (type == "spot") {  // cone angles in degrees from its direction, as glTF's (in radians)
        light.direction = glm::normalize(nonZero(l, "direction", light.direction));
        light.outerConeAngle = glm::radians(l.number("outerConeAngle", 45.0f, 0.01f, 90.0f));
        light.innerConeAngle = glm::radians(l.number("innerConeAngle", 0.0f, 0.0f, glm::degrees(light.outerConeAngle)));
      }
    } else {
      l.fail("unknown light type '" + type + "' (known: directional, point, spot)", "type");
    }
    light.color = l.vec3("color", light.color, 0.0f, 1e6f);
    light.intensity = l.number("intensity", light.intensity, 0.0f, 1e9f);
    l.finish();
    lights.push_back(light);
  }
  return lights;
}

// "probe": position, size ("auto" or texels), levels, proxy box and update policy.
ProbeSettings parseProbe(Reader p) {
  ProbeSettings probe;
  if (p.has("position")) probe.position = p.vec3("position", glm::vec3(0.0f));
  // The upper bound here is the format's; the device limit (maxImageDimensionCube) is checked
  // when the probe is created.
  if (p.isString("size") && p.string("size", "") != "auto") p.fail("must be an integer or \"auto\"", "size");
  probe.autoSize = p.isString("size");
  if (!probe.autoSize) probe.size = p.integer("size", probe.size, 1, 65536);
  uint32_t chain = uint32_t(std::bit_width(probe.autoSize ? 512u : probe.size));
  probe.levels = p.integer("levels", 0, 1, chain);  // the message gives the range for this size
  if (p.has("box")) {
    Reader b = p.object("box");
    glm::vec3 lo = b.vec3("min", glm::vec3(0.0f)), hi = b.vec3("max", glm::vec3(0.0f));
    if (!b.has("min") || !b.has("max")) b.fail("needs both min and max", b.has("min") ? "max" : "min");
    if (!(lo.x < hi.x && lo.y < hi.y && lo.z < hi.z)) b.fail("must be smaller than max on every axis", "min");
    b.finish();
    probe.box = std::array<glm::vec3, 2>{lo, hi};
  }
  std::string update = p.string("update", "everyFrame");
  if (update == "everyFrame") probe.update = ProbeSettings::Update::EveryFrame;
  else if (update == "onChange") probe.update = ProbeSettings::Update::OnChange;
  else if (update == "timeSliced") probe.update = ProbeSettings::Update::TimeSliced;
  else p.fail("unknown update policy '" + update + "' (known: everyFrame, onChange, timeSliced)", "update");
  probe.facesPerFrame = p.integer("facesPerFrame", 6, 1, 6);
  if (!dividesFaces(probe.facesPerFrame)) p.fail("must divide 6 (1, 2, 3 or 6)", "facesPerFrame");
  probe.filterSlices = p.integer("filterSlices", ProbeSettings{}.filterSlices, 1, 6);
  if (!dividesFaces(probe.filterSlices)) p.fail("must divide 6 (1, 2, 3 or 6)", "filterSlices");
  p.finish();
  return probe;
}

}  // namespace

Scene parseScene(std::string_view text, const std::string& name, const std::filesystem::path& baseDir) {
  const json j = parseJson(text, name);
  Scene s;
  Reader root(j, "", name);
  if (root.has("camera")) s.camera = parseCamera(root.object("camera"));
  if (!root.has("environment")) root.fail("is required", "environment");
  s.environment = parseEnvironment(root.object("environment"), baseDir);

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
    Shapes shapes(s.geometry);
    int heroes = 0;
    for (size_t i = 0; i < objs.size(); ++i) {
      bool ownMaterials = false;
      Object o = parseObject(root.element("objects", i), materialIndex, baseDir, shapes, ownMaterials);
      heroes += o.hero;
      if (!ownMaterials) {
        s.objects.push_back(o);
        continue;
      }
      try {
        appendGltfObjects(s, o.file, o);  // every part of it the hero, if it is
      } catch (const Error& e) {
        throw Error(name + ": objects[" + std::to_string(i) + "].file: " + e.what());
      }
    }
    if (heroes > 1) root.fail("at most one object may be the hero (the probe's owner)", "objects");
  }

  if (root.has("lights")) {
    const json& ls = root.raw("lights");
    if (!ls.is_array()) root.fail("must be an array", "lights");
    s.lights = parseLights(ls, name);
  }
  if (root.has("probe")) s.probe = parseProbe(root.object("probe"));
  root.finish();
  return s;
}

Scene loadScene(const std::filesystem::path& file) {
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) throw Error(file.string() + ": is a directory, not a scene file");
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

void checkDeviceLimits(const Scene& scene, uint32_t maxImageDimensionCube) {
  if (scene.probe.size > maxImageDimensionCube)
    throw Error(scene.file.string() + ": probe.size: " + std::to_string(scene.probe.size) +
                " exceeds the device's maxImageDimensionCube (" + std::to_string(maxImageDimensionCube) + ")");
}




}  // namespace prism
