// The scene description (docs/SCENE.md): parsed strictly from JSON, every path resolved against
// the scene file's own directory, every error naming the file and the field.
#pragma once
#include <cstdint>
#include <array>
#include <filesystem>
#include <limits>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <glm/glm.hpp>

#include "scene/mesh.h"

namespace prism {

// A material's texture: an image of Scene::images, the set of texture coordinates it reads and how
// it wraps (glTF's sampler). Filtering is always trilinear.
struct TextureRef {
  enum class Wrap : uint32_t { Repeat = 0, Clamp = 1, Mirror = 2 };  // = PRISM_WRAP_*
  int image = -1;         // into Scene::images; -1: none
  uint32_t texCoord = 0;  // TEXCOORD_n, 0 or 1
  Wrap wrapS = Wrap::Repeat, wrapT = Wrap::Repeat;
  // glTF's sampler filters (= PRISM_FILTER_*): magnification nearest or linear; minification
  // without mips (nearest, linear), from the nearest mip (nearest, linear) or between two mips
  // (nearest, linear: trilinear, the default where the file says nothing).
  enum class MinFilter : uint32_t { Trilinear = 0, Nearest = 1, Linear = 2, NearestMipNearest = 3, LinearMipNearest = 4,
                                    NearestMipLinear = 5 };
  bool magNearest = false;
  MinFilter minFilter = MinFilter::Trilinear;
  // KHR_texture_transform: (s', t') = rows * (s, t, 1), glTF's T * R * S (identity without it).
  glm::vec3 transformS{1.0f, 0.0f, 0.0f}, transformT{0.0f, 1.0f, 0.0f};
};

// An image as the file holds it (PNG or JPEG bytes), decoded when the scene is uploaded.
struct TextureImage {
  std::string name;                   // for messages: "<file>: images[2]"
  std::vector<unsigned char> encoded;
  std::string extension;              // ".png" or ".jpg": the decoder, from the bytes' signature
};

struct Material {
  std::string name;
  glm::vec3 baseColor{0.8f};
  float metallic = 0.0f;
  float roughness = 0.5f;
  float ior = 1.5f;
  float transmission = 0.0f;
  glm::vec3 emissive{0.0f};
  // KHR_materials_volume: thickness (object-space metres) and Beer-Lambert attenuation: light that
  // travels attenuationDistance metres keeps attenuationColor of its radiance (infinite: none).
  float thickness = 0.0f;
  glm::vec3 attenuationColor{1.0f};
  float attenuationDistance = std::numeric_limits<float>::infinity();
  // KHR_materials_dispersion: 20 / Abbe number (0: none).
  float dispersion = 0.0f;
  // glTF's textures, each multiplying its factor: baseColorTexture and emissiveTexture (sRGB),
  // metallicRoughnessTexture (linear: B metallic, G roughness), transmissionTexture (R) and
  // thicknessTexture (G). normalTexture (tangent space, its xy scaled by normalScale) bends the
  // shading normal; occlusionTexture (R) darkens indirect light: 1 + strength (R - 1).
  TextureRef baseColorTexture, emissiveTexture, metallicRoughnessTexture, normalTexture, occlusionTexture,
      transmissionTexture, thicknessTexture, specularTexture, specularColorTexture;
  float normalScale = 1.0f, occlusionStrength = 1.0f;
  // KHR_materials_specular: a dielectric's F0 becomes min(F0(ior) specularColor, 1) and its whole
  // Fresnel term is scaled by `specular` (specularTexture's A and specularColorTexture's rgb
  // multiply them). Metals are not affected.
  float specular = 1.0f;
  glm::vec3 specularColor{1.0f};
  static constexpr size_t kTextureSlots = 9;
  // In PRISM_TEXTURE_* order; kSrgb: read as sRGB colour; kNames: glTF's names, for messages.
  std::array<const TextureRef*, kTextureSlots> textures() const {
    return {&baseColorTexture, &emissiveTexture, &metallicRoughnessTexture, &normalTexture, &occlusionTexture,
            &transmissionTexture, &thicknessTexture, &specularTexture, &specularColorTexture};
  }
  std::array<TextureRef*, kTextureSlots> textures() {
    std::array<TextureRef*, kTextureSlots> out;
    const auto slots = std::as_const(*this).textures();  // (one list of the slots)
    for (size_t k = 0; k < kTextureSlots; ++k) out[k] = const_cast<TextureRef*>(slots[k]);
    return out;
  }
  static constexpr std::array<bool, kTextureSlots> kSrgb{true, true, false, false, false, false, false, false, true};
  static constexpr std::array<const char*, kTextureSlots> kNames{
      "baseColorTexture",    "emissiveTexture",  "metallicRoughnessTexture", "normalTexture",       "occlusionTexture",
      "transmissionTexture", "thicknessTexture", "specularTexture",          "specularColorTexture"};
  // glTF's alphaMode: OPAQUE ignores alpha; MASK covers where alpha >= alphaCutoff; BLEND covers
  // alpha of what lies behind ("over"). alpha = baseColorFactor's a times the texture's and COLOR_0's.
  enum class AlphaMode : uint32_t { Opaque = 0, Mask = 1, Blend = 2 };  // = PRISM_ALPHA_*
  AlphaMode alphaMode = AlphaMode::Opaque;
  float alpha = 1.0f, alphaCutoff = 0.5f;
  bool doubleSided = false;  // the raster draws its back faces too (rays always see both sides)
  // Whether KHR_materials_specular changes anything (a factor or colour other than 1, or a texture).
  bool hasSpecular() const {
    return specular != 1.0f || specularColor != glm::vec3(1.0f) || specularTexture.image >= 0 || specularColorTexture.image >= 0;
  }
  // The texture coordinate set whose tangents the normal texture needs (-1: none).
  int tangentSet() const { return normalTexture.image >= 0 ? int(normalTexture.texCoord) : -1; }
};

static_assert(Material::kTextureSlots == PRISM_MATERIAL_TEXTURES);

// Circular motion of an object's center around `center` in the plane orthogonal to `axis`.
struct Orbit {
  glm::vec3 center{0.0f};
  glm::vec3 axis{0.0f, 1.0f, 0.0f};
  float period = 4.0f;  // seconds per revolution (negative: clockwise about axis)
};

// Rotation of an object about its own center (the axis is in world space).
struct Spin {
  glm::vec3 axis{0.0f, 1.0f, 0.0f};
  float period = 4.0f;  // seconds per revolution (negative: clockwise about axis)
};

struct Keyframe {
  float time = 0.0f;  // seconds, strictly increasing along the list
  glm::vec3 position{0.0f};
};

struct Object {
  enum class Type { Sphere, Box, Plane, Mesh, Torus };
  Type type = Type::Sphere;
  glm::vec3 center{0.0f};     // the position ("center" or "position"), unless keyframes give it
  glm::vec3 rotation{0.0f};   // Euler angles in degrees, applied about X, then Y, then Z
  glm::vec3 scale{1.0f};      // in the object's frame; uniform for spheres
  float radius = 1.0f;        // sphere
  glm::vec3 halfExtents{0.5f};  // box
  glm::vec3 normal{0.0f, 1.0f, 0.0f};  // plane: its +Y turns to this
  glm::vec2 size{1.0f};       // plane: extent along its own X and Z
  float majorRadius = 1.0f, minorRadius = 0.3f;  // torus about its own Y axis (traced as a mesh)
  std::filesystem::path file;  // mesh: the OBJ
  GeometryRange geometry;     // its triangles (and BVH) in Scene::geometry
  uint32_t material = 0;
  bool vertexColors = false;  // its mesh has glTF COLOR_0 (multiplying the base colour)
  bool hero = false;  // owns the probe: left out of it
  std::optional<Orbit> orbit;
  std::optional<Spin> spin;
  std::vector<Keyframe> keyframes;  // linear, clamped outside [first, last]
};

struct Light {
  enum class Type { Directional, Point, Spot };
  Type type = Type::Directional;
  glm::vec3 direction{0.0f, -1.0f, 0.0f};  // directional: the way the light travels; spot: the way it points
  glm::vec3 position{0.0f};                // point, spot
  // Spot: full inside the inner cone, none outside the outer (radians from `direction`; glTF's).
  float innerConeAngle = 0.0f, outerConeAngle = 0.785398163f;
  glm::vec3 color{1.0f};
  float intensity = 1.0f;
};

struct Camera {
  glm::vec3 position{0.0f, 1.0f, 5.0f};
  glm::vec3 target{0.0f};
  glm::vec3 up{0.0f, 1.0f, 0.0f};
  float fovY = 45.0f;  // degrees (perspective)
  float exposure = 1.0f;
  // Orthographic instead (glTF's orthographic camera): half the view's height in world units (its
  // width follows the image's aspect), and the depth range.
  bool orthographic = false;
  float ymag = 1.0f;
  float znear = 0.05f, zfar = 1000.0f;
};

struct Environment {
  std::filesystem::path file;  // lat-long HDR/EXR or an OpenEXR cube; empty: `faces`, else constant `color`
  std::array<std::filesystem::path, 6> faces;  // six face images (+X, -X, +Y, -Y, +Z, -Z), or empty
  glm::vec3 color{0.0f};
  float intensity = 1.0f;
};

// ProbeSettings::filterSlices: the levels of at least this many texels a side are the sliced ones.
constexpr uint32_t kSlicedLevelFace = 16;
// A count of slices of a cube's faces that covers them evenly (facesPerFrame, filterSlices): 1, 2, 3 or 6.
constexpr bool dividesFaces(uint32_t k) { return k >= 1 && k <= 6 && 6 % k == 0; }

struct ProbeSettings {
  std::optional<glm::vec3> position;  // default: the hero's center, else the origin
  uint32_t size = 128;                // face size in texels
  bool autoSize = false;              // "size": "auto": the renderer derives it (autoProbeSize)
  uint32_t levels = 0;                // prefiltered levels; 0: the whole chain (log2 size + 1)
  enum class Update { EveryFrame, OnChange, TimeSliced };
  // EveryFrame: render and prefilter the probe every frame. OnChange: only when something it sees
  // moved (an object other than the hero, or the probe itself) since its last update. TimeSliced:
  // facesPerFrame faces a frame, all of one cycle rendered at the scene time of the cycle's first
  // frame (no seams from content that moved between faces), then filtered and published at once;
  // until then the previous cycle's probe is shaded with.
  Update update = Update::EveryFrame;
  uint32_t facesPerFrame = 6;  // TimeSliced: 1, 2, 3 or 6
  // EveryFrame: the sharp filtered levels (level 1 up to the last of at least kSlicedLevelFace
  // texels a side: the costly ones) are filtered 6 / filterSlices of their faces a frame, in turn,
  // so each of their faces follows the probe filterSlices frames apart; the probe, its mirror level,
  // the rougher levels and the irradiance follow it every frame. 1: every level whole every frame.
  // 1, 2, 3 or 6.
  uint32_t filterSlices = 1;
  // The proxy box of box-projected local correction (world, min and max); default: the bounds of
  // everything the probe sees (objectBounds of every object but the hero).
  std::optional<std::array<glm::vec3, 2>> box;
};

struct Scene {
  std::filesystem::path file;  // where it was loaded from ("" for a string)
  Camera camera;
  Environment environment;
  std::vector<Material> materials;
  std::vector<Object> objects;
  std::vector<Light> lights;
  ProbeSettings probe;
  SceneGeometry geometry;  // every object's shape as triangles (meshes with their BVHs), built on load
  std::vector<TextureImage> images;  // what materials' textures read
};

// Whether any material samples a texture.
bool sceneHasTextures(const Scene& scene);
// Whether shading reads anything per point beyond the material's factors: a texture or vertex
// colours (the ray tracers' specialization constant 2).
bool sceneReadsSurfaceData(const Scene& scene);
// Whether some material is not opaque (alphaMode MASK or BLEND: constant 3).
bool sceneHasCoverage(const Scene& scene);
// The scene without its textures and vertex colours: the same geometry and factors (what the
// surface data costs, and what it changes, is measured against it).
Scene factorOnly(Scene scene);

// Throws prism::Error "<file>: <field path>: <what is wrong>".
Scene loadScene(const std::filesystem::path& file);
// `name` is used in messages and `baseDir` resolves relative paths.
Scene parseScene(std::string_view json, const std::string& name, const std::filesystem::path& baseDir);

// A glTF 2.0 file (.gltf, .glb) as a scene (docs/SCENE.md, "glTF files as scenes"): one mesh object
// per material, with the file's materials (core factors; KHR_materials_ior, _transmission, _volume,
// _dispersion, _emissive_strength), its first perspective camera (else one that frames the
// scene's bounds) and its KHR_lights_punctual lights, the probe at the bounds' centre. A file that
// requires an extension prism does not support is refused, naming it; optional ones it ignores get
// one warning. Throws prism::Error naming the file and the glTF object.
struct GltfSceneOptions {
  std::filesystem::path environment;  // the distant environment (lat-long or OpenEXR cube); required
  std::optional<glm::vec3> probe;     // default: the centre of the scene's bounds
};
bool isGltfFile(const std::filesystem::path& file);  // by extension: .gltf or .glb
// A JSON scene's `mesh` object of a glTF file with no `material`: the file's triangles as one mesh
// object per material, each placed as `placement` (transform, animation, hero), with the file's own
// materials and images appended to the scene's. Errors as loadGltfScene's.
void appendGltfObjects(Scene& s, const std::filesystem::path& file, const Object& placement);
Scene loadGltfScene(const std::filesystem::path& file, const GltfSceneOptions& options);
// A glTF file as above, anything else as a JSON scene (whose own environment and probe `gltf`
// must then leave unset).
Scene loadAnyScene(const std::filesystem::path& file, const GltfSceneOptions& gltf);

// The limits only the device knows: throws prism::Error "<file>: probe.size: N exceeds the device's
// maxImageDimensionCube (M)" when the probe cube cannot be created.
void checkDeviceLimits(const Scene& scene, uint32_t maxImageDimensionCube);

// Where an object's center is at `time` seconds: keyframes (or the fixed center), then the orbit.
glm::vec3 objectCenter(const Object& object, double time);
// World from the shape's own space (the unit sphere, the cube [-1, 1]^3, the square [-1, 1]^2 in
// y = 0, or the mesh's coordinates) at `time`: translate(center) * spin * rotation * scale * shape
// size. The probe's ray tracing and the rasterizer both place objects with it.
glm::mat4 objectTransform(const Object& object, double time);
glm::vec3 probePosition(const Scene& scene, double time);
// The camera's world to view space, and view to clip space for an image of the given aspect
// (width / height): reversed-Z (near 1, far 0), Vulkan's y down. The frame draws with their
// product (viewProjection).
glm::mat4 cameraView(const Camera& camera);
glm::mat4 cameraProjection(const Camera& camera, float aspect);
// The view's near and far planes' distances along its axis: an orthographic camera's znear and
// zfar, 0.05 and 1000 for perspective (the glTF perspective camera's own range is not used).
std::array<float, 2> cameraDepthRange(const Camera& camera);
inline glm::mat4 viewProjection(const Camera& camera, float aspect) { return cameraProjection(camera, aspect) * cameraView(camera); }

// World-space axis-aligned bounds {min, max} of an object at `time` (its shape's object-space
// bounds through objectTransform).
std::array<glm::vec3, 2> objectBounds(const Scene& scene, const Object& object, double time);
// A sphere holding the object at `time` (xyz centre, w radius): a sphere's own, the others' bounds'.
glm::vec4 objectBall(const Scene& scene, const Object& object, double time);

// The innermost closed object (a sphere, box, torus or closed mesh; planes never) that contains
// `point` at `time`, by the smallest bounds; -1 for none. A camera there sees the object's inside.
int containingObject(const Scene& scene, const glm::vec3& point, double time);

}  // namespace prism
