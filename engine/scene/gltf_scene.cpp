// A glTF 2.0 file as a scene: its materials (the core metallic-roughness factors and the material
// extensions prism shades), its cameras and KHR_lights_punctual lights, every triangle primitive
// placed by the node hierarchy. docs/SCENE.md, "glTF files as scenes".
#include <algorithm>
#include <cmath>
#include <cstring>
#include <iostream>
#include <limits>
#include <optional>
#include <map>
#include <set>

#include "base/error.h"
#include "base/strings.h"
#include "scene/bvh.h"
#include "scene/gltf_file.h"
#include "scene/scene.h"

namespace prism {
namespace {

using detail::GltfFile;

// What prism reads of each material extension; the others are named in one warning (or refused
// when the file requires them).
const std::set<std::string> kSupportedExtensions = {"KHR_materials_ior",        "KHR_materials_transmission",
                                                    "KHR_materials_volume",     "KHR_materials_dispersion",
                                                    "KHR_materials_emissive_strength", "KHR_lights_punctual",
                                                    "KHR_texture_transform", "KHR_materials_specular"};

// Reads numbers of one glTF object (a material or one of its extensions), each checked against the
// range prism accepts, with messages naming the file, the object and the field.
class Fields {
 public:
  Fields(const tinygltf::Value* v, std::string what) : v_(v), what_(std::move(what)) {}
  double number(const char* key, double def, double lo, double hi) const {
    if (!v_ || !v_->IsObject() || !v_->Has(key)) return def;
    const tinygltf::Value& x = v_->Get(key);
    if (!x.IsNumber()) throw Error(what_ + "." + key + ": must be a number");
    return checked(key, x.GetNumberAsDouble(), lo, hi);
  }
  glm::vec3 vec3(const char* key, glm::vec3 def, double lo, double hi) const {
    if (!v_ || !v_->IsObject() || !v_->Has(key)) return def;
    const tinygltf::Value& x = v_->Get(key);
    if (!x.IsArray() || x.ArrayLen() != 3) throw Error(what_ + "." + key + ": must be an array of 3 numbers");
    glm::vec3 out;
    for (int c = 0; c < 3; ++c) {
      if (!x.Get(c).IsNumber()) throw Error(what_ + "." + key + ": must be an array of 3 numbers");
      out[c] = float(checked(key, x.Get(c).GetNumberAsDouble(), lo, hi));
    }
    return out;
  }
  double checked(const std::string& key, double v, double lo, double hi) const {
    if (!std::isfinite(v) || v < lo || v > hi)
      throw Error(what_ + "." + key + ": " + std::to_string(v) + " is outside " + std::to_string(lo) + ".." + std::to_string(hi));
    return v;
  }

 private:
  const tinygltf::Value* v_;
  std::string what_;
};

const tinygltf::Value* extension(const tinygltf::ExtensionMap& map, const char* name) {
  auto it = map.find(name);
  return it == map.end() ? nullptr : &it->second;
}

TextureRef::Wrap wrapMode(int gl, const std::string& what) {
  switch (gl) {
    case TINYGLTF_TEXTURE_WRAP_REPEAT: return TextureRef::Wrap::Repeat;
    case TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE: return TextureRef::Wrap::Clamp;
    case TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT: return TextureRef::Wrap::Mirror;
  }
  throw Error(what + ": unknown wrap mode " + std::to_string(gl));
}

// The scene image of the file's image `index` (each copied once), its format from its bytes.
int sceneImage(const GltfFile& f, int index, const std::string& what, std::map<int, int>& images, Scene& s) {
  if (index < 0 || size_t(index) >= f.model.images.size())
    throw Error(what + ": image " + std::to_string(index) + " does not exist (the file has " +
                std::to_string(f.model.images.size()) + " images)");
  if (auto it = images.find(index); it != images.end()) return it->second;
  const tinygltf::Image& image = f.model.images[size_t(index)];
  TextureImage t;
  t.name = f.name + ": images[" + std::to_string(index) + "]" + (image.uri.empty() || image.uri.rfind("data:", 0) == 0 ? "" : " (" + image.uri + ")");
  t.encoded = image.image;
  const auto& b = t.encoded;
  if (b.empty()) throw Error(t.name + ": no image data (its file is missing or empty)");
  if (b.size() >= 8 && std::memcmp(b.data(), "\x89PNG\r\n\x1a\n", 8) == 0) t.extension = ".png";
  else if (b.size() >= 3 && b[0] == 0xff && b[1] == 0xd8 && b[2] == 0xff) t.extension = ".jpg";
  else throw Error(t.name + ": neither PNG nor JPEG (" + std::to_string(b.size()) + " bytes)");
  s.images.push_back(std::move(t));
  return images[index] = int(s.images.size() - 1);
}

// A texture an extension names (a textureInfo object in its JSON): index, texCoord and extensions.
tinygltf::TextureInfo extensionTexture(const tinygltf::Value* ext, const char* key, const std::string& what) {
  tinygltf::TextureInfo info;
  if (!ext || !ext->IsObject() || !ext->Has(key)) return info;
  const tinygltf::Value& v = ext->Get(key);
  const std::string at = what + "." + key;
  if (!v.IsObject() || !v.Has("index") || !v.Get("index").IsNumber()) throw Error(at + ": must be an object with a numeric index");
  info.index = int(Fields(&v, at).number("index", -1.0, 0.0, 1e9));
  info.texCoord = int(Fields(&v, at).number("texCoord", 0.0, 0.0, 1e9));
  if (v.Has("extensions") && v.Get("extensions").IsObject())
    for (const std::string& name : v.Get("extensions").Keys()) info.extensions[name] = v.Get("extensions").Get(name);
  return info;
}

// A material's texture: its image, its TEXCOORD set and its sampler's wrap modes.
template <class Info>
TextureRef textureRef(const GltfFile& f, const Info& info, const std::string& what, std::map<int, int>& images, Scene& s) {
  TextureRef r;
  if (info.index < 0) return r;
  if (size_t(info.index) >= f.model.textures.size())
    throw Error(what + ": texture " + std::to_string(info.index) + " does not exist (the file has " +
                std::to_string(f.model.textures.size()) + " textures)");
  if (info.texCoord < 0 || info.texCoord > 1)
    throw Error(what + ".texCoord: " + std::to_string(info.texCoord) + " (prism reads TEXCOORD_0 and TEXCOORD_1)");
  const tinygltf::Texture& t = f.model.textures[size_t(info.index)];
  const std::string here = f.name + ": textures[" + std::to_string(info.index) + "]";
  if (t.source < 0) throw Error(here + ": no source image (prism reads PNG and JPEG images)");
  r.image = sceneImage(f, t.source, here, images, s);
  r.texCoord = uint32_t(info.texCoord);
  if (const tinygltf::Value* x = extension(info.extensions, "KHR_texture_transform")) {
    const Fields tf(x, what + ".KHR_texture_transform");
    const std::string at = what + ".KHR_texture_transform";
    auto pair = [&](const char* key, glm::vec2 def) {
      if (!x->IsObject() || !x->Has(key)) return def;
      const tinygltf::Value& v = x->Get(key);
      if (!v.IsArray() || v.ArrayLen() != 2 || !v.Get(0).IsNumber() || !v.Get(1).IsNumber())
        throw Error(at + "." + key + ": must be an array of 2 numbers");
      return glm::vec2(float(tf.checked(key, v.Get(0).GetNumberAsDouble(), -1e6, 1e6)),
                       float(tf.checked(key, v.Get(1).GetNumberAsDouble(), -1e6, 1e6)));
    };
    const glm::vec2 offset = pair("offset", glm::vec2(0.0f)), scale = pair("scale", glm::vec2(1.0f));
    const float rotation = float(tf.number("rotation", 0.0, -1e6, 1e6));
    if (x->IsObject() && x->Has("texCoord")) {
      const double set = tf.number("texCoord", 0.0, 0.0, 1.0);
      if (set != 0.0 && set != 1.0) throw Error(at + ".texCoord: must be 0 or 1");
      r.texCoord = uint32_t(set);
    }
    // T * R * S as the extension writes them, its rotation mat3(cos, sin, 0, -sin, cos, 0, 0, 0, 1)
    // column by column, i.e. the rows (cos, -sin) and (sin, cos).
    const float c = std::cos(rotation), sn = std::sin(rotation);
    r.transformS = glm::vec3(c * scale.x, -sn * scale.y, offset.x);
    r.transformT = glm::vec3(sn * scale.x, c * scale.y, offset.y);
  }
  if (t.sampler >= 0) {
    if (size_t(t.sampler) >= f.model.samplers.size())
      throw Error(here + ": sampler " + std::to_string(t.sampler) + " does not exist (the file has " +
                  std::to_string(f.model.samplers.size()) + " samplers)");
    const tinygltf::Sampler& sampler = f.model.samplers[size_t(t.sampler)];
    const std::string which = f.name + ": samplers[" + std::to_string(t.sampler) + "]";
    r.wrapS = wrapMode(sampler.wrapS, which + ".wrapS");
    r.wrapT = wrapMode(sampler.wrapT, which + ".wrapT");
    r.magNearest = sampler.magFilter == TINYGLTF_TEXTURE_FILTER_NEAREST;
    switch (sampler.minFilter) {
      case TINYGLTF_TEXTURE_FILTER_NEAREST: r.minFilter = TextureRef::MinFilter::Nearest; break;
      case TINYGLTF_TEXTURE_FILTER_LINEAR: r.minFilter = TextureRef::MinFilter::Linear; break;
      case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_NEAREST: r.minFilter = TextureRef::MinFilter::NearestMipNearest; break;
      case TINYGLTF_TEXTURE_FILTER_LINEAR_MIPMAP_NEAREST: r.minFilter = TextureRef::MinFilter::LinearMipNearest; break;
      case TINYGLTF_TEXTURE_FILTER_NEAREST_MIPMAP_LINEAR: r.minFilter = TextureRef::MinFilter::NearestMipLinear; break;
      default: r.minFilter = TextureRef::MinFilter::Trilinear;  // LINEAR_MIPMAP_LINEAR, or unset
    }
  }
  return r;
}

// glTF's material: the core factors and the extensions prism shades. (glTF's defaults: base colour
// 1, metallic 1, roughness 1, IOR 1.5.)
Material material(const tinygltf::Material& m, const std::string& what) {
  Material out;
  out.name = m.name.empty() ? what.substr(what.rfind(' ') + 1) : m.name;
  const auto& pbr = m.pbrMetallicRoughness;
  Fields f(nullptr, what);
  if (!pbr.baseColorFactor.empty()) {
    if (pbr.baseColorFactor.size() != 4) throw Error(what + ".pbrMetallicRoughness.baseColorFactor: must have 4 numbers");
    for (int c = 0; c < 3; ++c)
      out.baseColor[c] = float(f.checked("pbrMetallicRoughness.baseColorFactor", pbr.baseColorFactor[size_t(c)], 0.0, 1.0));
    out.alpha = float(f.checked("pbrMetallicRoughness.baseColorFactor", pbr.baseColorFactor[3], 0.0, 1.0));
  } else {
    out.baseColor = glm::vec3(1.0f);
  }
  if (m.alphaMode == "MASK") out.alphaMode = Material::AlphaMode::Mask;
  else if (m.alphaMode == "BLEND") out.alphaMode = Material::AlphaMode::Blend;
  else if (m.alphaMode != "OPAQUE" && !m.alphaMode.empty())
    throw Error(what + ".alphaMode: '" + m.alphaMode + "' (known: OPAQUE, MASK, BLEND)");
  out.alphaCutoff = float(f.checked("alphaCutoff", m.alphaCutoff, 0.0, 1e6));
  out.doubleSided = m.doubleSided;
  out.metallic = float(f.checked("pbrMetallicRoughness.metallicFactor", pbr.metallicFactor, 0.0, 1.0));
  out.roughness = float(f.checked("pbrMetallicRoughness.roughnessFactor", pbr.roughnessFactor, 0.0, 1.0));
  if (!m.emissiveFactor.empty()) {
    if (m.emissiveFactor.size() != 3) throw Error(what + ".emissiveFactor: must have 3 numbers");
    for (int c = 0; c < 3; ++c) out.emissive[c] = float(f.checked("emissiveFactor", m.emissiveFactor[size_t(c)], 0.0, 1.0));
  }
  const Fields strength(extension(m.extensions, "KHR_materials_emissive_strength"), what + ".KHR_materials_emissive_strength");
  out.emissive *= float(strength.number("emissiveStrength", 1.0, 0.0, 1e6));
  // ior 0 (the extension's "infinite" index) is not among what prism shades: refused by the range.
  out.ior = float(Fields(extension(m.extensions, "KHR_materials_ior"), what + ".KHR_materials_ior").number("ior", 1.5, 1.0, 5.0));
  out.transmission = float(Fields(extension(m.extensions, "KHR_materials_transmission"), what + ".KHR_materials_transmission")
                               .number("transmissionFactor", 0.0, 0.0, 1.0));
  const Fields volume(extension(m.extensions, "KHR_materials_volume"), what + ".KHR_materials_volume");
  out.thickness = float(volume.number("thicknessFactor", 0.0, 0.0, 1e6));
  out.attenuationColor = volume.vec3("attenuationColor", glm::vec3(1.0f), 0.0, 1.0);
  out.attenuationDistance = float(volume.number("attenuationDistance", std::numeric_limits<double>::infinity(), 1e-6,
                                                std::numeric_limits<double>::infinity()));
  const Fields specular(extension(m.extensions, "KHR_materials_specular"), what + ".KHR_materials_specular");
  out.specular = float(specular.number("specularFactor", 1.0, 0.0, 1.0));
  out.specularColor = specular.vec3("specularColorFactor", glm::vec3(1.0f), 0.0, 1e3);
  out.dispersion = float(Fields(extension(m.extensions, "KHR_materials_dispersion"), what + ".KHR_materials_dispersion")
                             .number("dispersion", 0.0, 0.0, 10.0));
  return out;
}

glm::vec3 transformPoint(const glm::mat4& m, glm::vec3 p) { return glm::vec3(m * glm::vec4(p, 1.0f)); }
glm::vec3 transformDirection(const glm::mat4& m, glm::vec3 d) { return glm::vec3(m * glm::vec4(d, 0.0f)); }

// The file's first camera (in traversal order, perspective or orthographic): where its node puts it.
std::optional<Camera> fileCamera(const GltfFile& f) {
  for (const GltfFile::Placed& placed : f.cameras) {
    const tinygltf::Camera& c = f.model.cameras[size_t(placed.index)];
    const std::string what = f.name + ": cameras[" + std::to_string(placed.index) + "]";
    Camera cam;
    if (c.type == "orthographic") {
      const Fields f(nullptr, what + ".orthographic");
      cam.orthographic = true;
      cam.ymag = float(f.checked("ymag", std::abs(c.orthographic.ymag), 1e-6, 1e6));
      cam.znear = float(f.checked("znear", c.orthographic.znear, 0.0, 1e6));
      cam.zfar = float(f.checked("zfar", c.orthographic.zfar, 1e-6, 1e9));
      if (!(cam.zfar > cam.znear)) throw Error(what + ".orthographic.zfar: must be greater than znear");
    } else if (c.type == "perspective") {
      const double fov = c.perspective.yfov * 180.0 / M_PI;
      if (!(fov >= 1.0 && fov <= 170.0))
        throw Error(what + ".perspective.yfov: " + std::to_string(c.perspective.yfov) + " rad is outside 1..170 degrees");
      cam.fovY = float(fov);
    } else {
      throw Error(what + ".type: unknown camera type '" + c.type + "' (known: perspective, orthographic)");
    }
    cam.position = transformPoint(placed.world, glm::vec3(0.0f));
    const glm::vec3 forward = transformDirection(placed.world, glm::vec3(0, 0, -1)), up = transformDirection(placed.world, glm::vec3(0, 1, 0));
    if (!(glm::length(forward) > 1e-6f) || !(glm::length(glm::cross(forward, up)) > 1e-6f))
      throw Error(what + ": its node's transform (nodes[" + std::to_string(placed.node) + "]) is degenerate");
    cam.target = cam.position + glm::normalize(forward);
    cam.up = glm::normalize(up);
    return cam;
  }
  return std::nullopt;
}

// A camera that sees all of `lo`..`hi` from the front (+Z), a little above.
Camera framingCamera(glm::vec3 lo, glm::vec3 hi) {
  Camera cam;
  const glm::vec3 centre = 0.5f * (lo + hi);
  const float radius = std::max(0.5f * glm::length(hi - lo), 1e-3f);
  const float distance = radius / std::sin(0.5f * glm::radians(cam.fovY)) * 1.05f;
  cam.target = centre;
  cam.position = centre + glm::normalize(glm::vec3(0.0f, 0.35f, 1.0f)) * distance;
  cam.up = glm::vec3(0.0f, 1.0f, 0.0f);
  return cam;
}

std::vector<Light> fileLights(const GltfFile& f) {
  std::vector<Light> lights;
  for (const GltfFile::Placed& placed : f.lights) {
    const tinygltf::Light& l = f.model.lights[size_t(placed.index)];
    const std::string what = f.name + ": KHR_lights_punctual.lights[" + std::to_string(placed.index) + "]";
    Light light;
    if (!l.color.empty()) {
      if (l.color.size() != 3) throw Error(what + ".color: must have 3 numbers");
      for (int c = 0; c < 3; ++c) light.color[c] = float(Fields(nullptr, what).checked("color", l.color[size_t(c)], 0.0, 1e6));
    }
    light.intensity = float(Fields(nullptr, what).checked("intensity", l.intensity, 0.0, 1e9));
    if (l.type == "directional") {
      light.type = Light::Type::Directional;
      const glm::vec3 d = transformDirection(placed.world, glm::vec3(0, 0, -1));  // the light shines along its node's -Z
      if (!(glm::length(d) > 1e-6f)) throw Error(what + ": its node's transform is degenerate");
      light.direction = glm::normalize(d);
    } else if (l.type == "point" || l.type == "spot") {
      light.type = l.type == "spot" ? Light::Type::Spot : Light::Type::Point;
      light.position = transformPoint(placed.world, glm::vec3(0.0f));
      if (l.type == "spot") {
        const glm::vec3 d = transformDirection(placed.world, glm::vec3(0, 0, -1));  // along its node's -Z
        if (!(glm::length(d) > 1e-6f)) throw Error(what + ": its node's transform is degenerate");
        light.direction = glm::normalize(d);
        const Fields cone(nullptr, what + ".spot");
        light.outerConeAngle = float(cone.checked("outerConeAngle", l.spot.outerConeAngle, 1e-4, M_PI / 2));
        light.innerConeAngle = float(cone.checked("innerConeAngle", l.spot.innerConeAngle, 0.0, light.outerConeAngle));
      }
    } else {
      throw Error(what + ".type: unknown light type '" + l.type + "' (known: directional, point, spot)");
    }
    lights.push_back(light);
  }
  return lights;
}

void checkExtensions(const GltfFile& f) {
  for (const std::string& e : f.model.extensionsRequired)
    if (!kSupportedExtensions.count(e)) throw Error(f.name + ": requires the glTF extension " + e + ", which prism does not support");
  std::string unsupported;
  for (const std::string& e : f.model.extensionsUsed)
    if (!kSupportedExtensions.count(e)) unsupported += (unsupported.empty() ? "" : ", ") + e;
  if (!unsupported.empty()) std::cerr << "warning: " << f.name << ": ignoring the glTF extensions " << unsupported << "\n";
}

// The file's triangles as mesh objects of `s`, one per material, placed as `placement` says (its
// transform, animation and hero flag; the file's node transforms within it), with the file's
// materials and images appended to the scene's (glTF's default material for primitives that name
// none).
void appendFileObjects(Scene& s, const GltfFile& f, const Object& placement) {
  const uint32_t firstMaterial = uint32_t(s.materials.size());
  std::map<int, int> images;
  for (size_t m = 0; m < f.model.materials.size(); ++m) {
    const tinygltf::Material& gm = f.model.materials[m];
    const std::string what = f.name + ": materials[" + std::to_string(m) + "]";
    s.materials.push_back(material(gm, what));
    Material& mat = s.materials.back();
    mat.baseColorTexture =
        textureRef(f, gm.pbrMetallicRoughness.baseColorTexture, what + ".pbrMetallicRoughness.baseColorTexture", images, s);
    mat.metallicRoughnessTexture = textureRef(f, gm.pbrMetallicRoughness.metallicRoughnessTexture,
                                              what + ".pbrMetallicRoughness.metallicRoughnessTexture", images, s);
    mat.emissiveTexture = textureRef(f, gm.emissiveTexture, what + ".emissiveTexture", images, s);
    mat.normalTexture = textureRef(f, gm.normalTexture, what + ".normalTexture", images, s);
    mat.normalScale = float(Fields(nullptr, what).checked("normalTexture.scale", gm.normalTexture.scale, -1e3, 1e3));
    mat.occlusionTexture = textureRef(f, gm.occlusionTexture, what + ".occlusionTexture", images, s);
    mat.occlusionStrength = float(Fields(nullptr, what).checked("occlusionTexture.strength", gm.occlusionTexture.strength, 0.0, 1.0));
    const std::string transmission = what + ".KHR_materials_transmission", volume = what + ".KHR_materials_volume";
    mat.transmissionTexture = textureRef(
        f, extensionTexture(extension(gm.extensions, "KHR_materials_transmission"), "transmissionTexture", transmission),
        transmission + ".transmissionTexture", images, s);
    mat.thicknessTexture = textureRef(f, extensionTexture(extension(gm.extensions, "KHR_materials_volume"), "thicknessTexture", volume),
                                      volume + ".thicknessTexture", images, s);
    const std::string specular = what + ".KHR_materials_specular";
    const tinygltf::Value* specularExt = extension(gm.extensions, "KHR_materials_specular");
    mat.specularTexture = textureRef(f, extensionTexture(specularExt, "specularTexture", specular), specular + ".specularTexture", images, s);
    mat.specularColorTexture =
        textureRef(f, extensionTexture(specularExt, "specularColorTexture", specular), specular + ".specularColorTexture", images, s);
  }
  // Every primitive has the texture coordinates its material's texture reads.
  for (const GltfFile::Primitive& p : f.primitives) {
    if (p.material < 0) continue;
    const auto textures = s.materials[firstMaterial + size_t(p.material)].textures();
    for (size_t k = 0; k < textures.size(); ++k) {
      const TextureRef& t = *textures[k];
      if (t.image >= 0 && !(p.texCoordSets & (1u << t.texCoord)))
        throw Error(p.what + ": its material " + std::to_string(p.material) + "'s " + Material::kNames[k] + " reads TEXCOORD_" +
                    std::to_string(t.texCoord) + ", which the primitive does not have");
    }
  }
  const uint32_t defaultMaterial = uint32_t(s.materials.size());
  bool usesDefault = false;

  // One mesh object per material: every triangle of the file that uses it, already in scene space.
  std::map<int, std::vector<detail::RawTriangle>> groups;
  std::set<int> colored;  // the groups with a COLOR_0 primitive
  for (size_t t = 0; t < f.triangles.size(); ++t) {
    groups[f.triangleMaterial[t]].push_back(f.triangles[t]);
    if (f.triangleColored[t]) colored.insert(f.triangleMaterial[t]);
  }
  if (groups.empty()) throw Error(f.name + ": the default scene has no triangles");
  for (const auto& [materialIndex, triangles] : groups) {
    Object o = placement;
    o.type = Object::Type::Mesh;
    o.file = f.name;
    const std::string what = f.name + (materialIndex >= 0 ? " (material " + std::to_string(materialIndex) + ")" : " (default material)");
    const int tangentSet = materialIndex >= 0 ? s.materials[firstMaterial + size_t(materialIndex)].tangentSet() : -1;
    Mesh mesh = detail::buildMesh(triangles, what, nullptr, {.flatNormals = true, .tangentSet = tangentSet});
    o.geometry = s.geometry.append(mesh, buildBvh(mesh));
    o.material = materialIndex >= 0 ? firstMaterial + uint32_t(materialIndex) : defaultMaterial;
    o.vertexColors = colored.count(materialIndex) > 0;
    usesDefault = usesDefault || materialIndex < 0;
    s.objects.push_back(o);
  }
  if (usesDefault) {
    Material m;
    m.name = "glTF default";
    m.baseColor = glm::vec3(1.0f);
    m.metallic = 1.0f;
    m.roughness = 1.0f;
    s.materials.push_back(m);
  }

}

}  // namespace

bool isGltfFile(const std::filesystem::path& file) {
  const std::string ext = lowerExtension(file);
  return ext == ".gltf" || ext == ".glb";
}

void appendGltfObjects(Scene& s, const std::filesystem::path& file, const Object& placement) {
  const GltfFile f = detail::readGltfFile(file);
  checkExtensions(f);
  appendFileObjects(s, f, placement);
}

Scene loadGltfScene(const std::filesystem::path& file, const GltfSceneOptions& options) {
  if (options.environment.empty()) throw Error(file.string() + ": a glTF scene needs an environment (--env)");
  GltfFile f = detail::readGltfFile(file);
  checkExtensions(f);
  Scene s;
  s.file = file;
  s.environment.file = options.environment;

  appendFileObjects(s, f, Object{});

  // The scene's bounds: the camera frames them, the probe sits at their centre.
  glm::vec3 lo(std::numeric_limits<float>::infinity()), hi(-std::numeric_limits<float>::infinity());
  for (const Object& o : s.objects) {
    const auto b = objectBounds(s, o, 0.0);
    lo = glm::min(lo, b[0]);
    hi = glm::max(hi, b[1]);
  }
  s.camera = fileCamera(f).value_or(framingCamera(lo, hi));
  s.lights = fileLights(f);
  const glm::vec3 probe = options.probe.value_or(0.5f * (lo + hi));
  s.probe.position = probe;
  // The object that holds the probe (the largest whose bounds contain it) is left out of its own
  // probe, as a JSON scene's hero: the probe sees what surrounds it, not the asset's inside.
  float largest = -1.0f;
  Object* hero = nullptr;
  for (Object& o : s.objects) {
    const auto b = objectBounds(s, o, 0.0);
    const bool inside = glm::all(glm::greaterThanEqual(probe, b[0])) && glm::all(glm::lessThanEqual(probe, b[1]));
    const glm::vec3 e = b[1] - b[0];
    if (inside && e.x * e.y * e.z > largest) {
      largest = e.x * e.y * e.z;
      hero = &o;
    }
  }
  if (hero) hero->hero = true;
  return s;
}

bool sceneHasTextures(const Scene& scene) {
  for (const Material& m : scene.materials)
    for (const TextureRef* t : m.textures())
      if (t->image >= 0) return true;
  return false;
}

bool sceneReadsSurfaceData(const Scene& scene) {
  if (sceneHasTextures(scene)) return true;
  for (const Object& o : scene.objects)
    if (o.vertexColors) return true;
  return false;
}

Scene factorOnly(Scene s) {
  for (Material& m : s.materials)
    for (TextureRef* t : m.textures()) t->image = -1;
  for (Object& o : s.objects) o.vertexColors = false;
  return s;
}

bool sceneHasCoverage(const Scene& scene) {
  for (const Material& m : scene.materials)
    if (m.alphaMode != Material::AlphaMode::Opaque) return true;
  return false;
}

Scene loadAnyScene(const std::filesystem::path& file, const GltfSceneOptions& gltf) {
  if (isGltfFile(file)) return loadGltfScene(file, gltf);
  if (!gltf.environment.empty() || gltf.probe)
    throw Error(file.string() + ": --env and --probe are for glTF scenes (a JSON scene names its environment and probe)");
  return loadScene(file);
}

}  // namespace prism
