// Small glTF files the texture and material tests write for themselves (tinygltf writes them): one
// quad with one material, a camera straight in front of it, and helpers to render the file as a
// scene and read the quad's pixels.
#pragma once
#include <tiny_gltf.h>

#include <array>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>

#include <glm/glm.hpp>

#include "frame/renderer.h"
#include "io/image_io.h"
#include "scene/scene.h"
#include "vk/commands.h"
#include "vk/context.h"

namespace prism::test {

namespace fs = std::filesystem;

// Where these tests write their files.
fs::path quadDir();

// An 8 x 8 RGBA PNG (alpha 1 unless given), its left four columns `left`, its right four `right`
// (8-bit values as given: colour files are sRGB-encoded by meaning, data files are as they are).
fs::path writeHalvesTexture(const std::string& name, glm::vec3 left, glm::vec3 right, float leftAlpha = 1.0f,
                            float rightAlpha = 1.0f);

float srgbToLinear(float v);
glm::vec3 srgbToLinear(glm::vec3 v);

// The quad [-1, 1]^2 in z = 0 facing +Z, with texture coordinates u = (x + 1) / 2 * uScale and
// v = (1 - y) / 2 * vScale (glTF: v down), so its tangent is +X and its bitangent +Y, its material as given.
enum class Slot { BaseColor, Emissive, MetallicRoughness, Normal, Occlusion, Transmission, Thickness, Count };
struct QuadSpec {
  glm::vec4 baseColor{1.0f};
  float metallic = 0.0f, roughness = 1.0f;
  glm::vec3 emissive{0.0f};
  std::array<fs::path, size_t(Slot::Count)> textures;  // an image per slot, or empty
  float uScale = 1.0f, vScale = 1.0f;
  int wrapS = TINYGLTF_TEXTURE_WRAP_REPEAT;
  int magFilter = -1, minFilter = -1;  // the sampler's (-1: not written)
  glm::vec2 offset{0.0f};  // KHR_texture_transform on the base colour texture
  float normalScale = 1.0f, occlusionStrength = 1.0f;
  std::optional<float> ior, transmission;  // KHR_materials_ior, _transmission
  // KHR_materials_volume (when thickness is given)
  std::optional<float> thickness;
  glm::vec3 attenuationColor{1.0f};
  float attenuationDistance = 0.0f;  // 0: not written (infinite)
  std::string alphaMode;  // empty: OPAQUE (not written)
  float alphaCutoff = 0.5f;
  bool doubleSided = false;
  bool behindCamera = false;  // the camera looks at the quad's back (from -Z)
  std::optional<glm::vec4> vertexColor;  // COLOR_0 (float VEC4), the same at every corner
  std::optional<float> orthographicYmag;  // an orthographic camera of this half height instead
  std::optional<float> specular;            // KHR_materials_specular's factor (written with the colour)
  glm::vec3 specularColor{1.0f};
};
fs::path writeQuad(const std::string& name, const QuadSpec& spec);

// The file as a scene lit by a constant sky (white by default), or by `faces` (six cube face
// images) when given.
Scene loadQuad(const fs::path& file, glm::vec3 sky = glm::vec3(1.0f), const std::array<fs::path, 6>* faces = nullptr);

// One frame at 64 x 64: the shading pass or the reference renderer (16 rays per lobe: the same
// sample pattern in every render compared, so noise cancels). Linear radiance.
ImageData renderQuad(const Context& ctx, const Scene& scene, bool reference);

// One frame of `scene` (at 16 x 16: only the probe is read) and its probe's level-0 face `face`.
ImageData renderProbeFace(const Context& ctx, CommandRunner& runner, const Scene& scene, uint32_t face);

// The mean rgb of the texels of probe face `face` (size x size, `image`) whose ray from `origin`
// meets the plane where coordinate `axis` (0 x, 1 y, 2 z) is 0 at a point `inside` accepts; fails
// the test when fewer than `atLeast` do.
glm::vec3 meanOverPlane(const ImageData& image, uint32_t face, glm::vec3 origin, int axis, const std::function<bool(glm::vec3)>& inside,
                        int atLeast);

// The mean rgb over a box of pixels [x0, x1) x [y0, y1).
glm::vec3 meanRgb(const ImageData& img, uint32_t x0, uint32_t x1, uint32_t y0, uint32_t y1);

// The quad spans pixels 6.4..57.6 of 64 both ways; its left and right halves away from the middle
// and the rims: the mean rgb of each.
struct Halves {
  glm::vec3 left, right;
};
Halves halves(const ImageData& img);

}  // namespace prism::test
