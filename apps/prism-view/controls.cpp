#include "controls.h"

#include <algorithm>
#include <cstdio>

namespace prism::view {

const char* const kKeyHelp =
    "prism-view keys:\n"
    "  left drag   orbit around the camera target        wheel   zoom\n"
    "  1 / 2 / 3   reflection only / refraction only / Fresnel mix\n"
    "  F           Fresnel: exact / Schlick\n"
    "  C           local correction: none / box / march / trace\n"
    "  S           lookup: cube / sphere map\n"
    "  D           dispersion on / off\n"
    "  H           shadows of direct lights on / off\n"
    "  G           shadows in the shading pass: auto / shadow rays / shadow maps\n"
    "  M           hero material preset: water 1.33 / glass 1.52 / sapphire 1.77 / diamond 2.42\n"
    "  [ / ]       IOR - / +\n"
    "  , / .       roughness - / +\n"
    "  P           probe resolution: 64 / 128 / 256\n"
    "  R           recompile the shaders and reload them\n"
    "  Esc, Q      quit\n";

namespace {

constexpr float kIorStep = 0.01f, kMinIor = 1.0f, kMaxIor = 5.0f;  // the scene format's range
constexpr float kRoughnessStep = 0.05f;

template <class E>
E cycle(E value, uint32_t count) {
  return E((uint32_t(value) + 1) % count);
}

KeyAction setMode(ShadingOptions& s, ShadingOptions::Mode mode) {
  s.mode = mode;
  return KeyAction::Shading;
}

// Keys that edit the material; repeats allowed.
KeyAction applyMaterialKey(int key, Material& m) {
  switch (key) {
    case GLFW_KEY_LEFT_BRACKET: m.ior = std::clamp(m.ior - kIorStep, kMinIor, kMaxIor); return KeyAction::Material;
    case GLFW_KEY_RIGHT_BRACKET: m.ior = std::clamp(m.ior + kIorStep, kMinIor, kMaxIor); return KeyAction::Material;
    case GLFW_KEY_COMMA: m.roughness = std::clamp(m.roughness - kRoughnessStep, 0.0f, 1.0f); return KeyAction::Material;
    case GLFW_KEY_PERIOD: m.roughness = std::clamp(m.roughness + kRoughnessStep, 0.0f, 1.0f); return KeyAction::Material;
    default: return KeyAction::None;
  }
}

}  // namespace

void applyPreset(const MaterialPreset& preset, Material& material) {
  material.ior = preset.ior;
  material.transmission = 1.0f;
  material.metallic = 0.0f;
  material.roughness = 0.0f;
}

KeyAction applyKey(const KeyPress& key, ShadingOptions& s, Material* material, uint32_t& nextPreset) {
  if (material)
    if (KeyAction a = applyMaterialKey(key.key, *material); a != KeyAction::None) return a;
  if (key.repeat) return KeyAction::None;  // toggles react to the press only
  using O = ShadingOptions;
  switch (key.key) {
    case GLFW_KEY_ESCAPE:
    case GLFW_KEY_Q: return KeyAction::Quit;
    case GLFW_KEY_1: return setMode(s, O::Mode::Reflection);
    case GLFW_KEY_2: return setMode(s, O::Mode::Refraction);
    case GLFW_KEY_3: return setMode(s, O::Mode::Mix);
    case GLFW_KEY_F: s.fresnel = cycle(s.fresnel, 2); return KeyAction::Shading;
    case GLFW_KEY_C: s.correction = cycle(s.correction, 4); return KeyAction::Shading;
    case GLFW_KEY_S: s.lookup = cycle(s.lookup, 2); return KeyAction::Shading;
    case GLFW_KEY_D: s.dispersion = !s.dispersion; return KeyAction::Shading;
    case GLFW_KEY_H: s.shadows = !s.shadows; return KeyAction::Shadows;
    case GLFW_KEY_G: s.shadowTechnique = cycle(s.shadowTechnique, 3); return KeyAction::Shadows;
    case GLFW_KEY_P: return KeyAction::ProbeSize;
    case GLFW_KEY_R: return KeyAction::ReloadShaders;
    case GLFW_KEY_M:
      if (!material) return KeyAction::None;
      applyPreset(kMaterialPresets[nextPreset % kMaterialPresets.size()], *material);
      nextPreset = uint32_t((nextPreset + 1) % kMaterialPresets.size());
      return KeyAction::Material;
    default: return KeyAction::None;
  }
}

uint32_t nextProbeSize(uint32_t size) {
  switch (size) {
    case 64: return 128;
    case 128: return 256;
    default: return 64;
  }
}

std::string shadingLabel(const ShadingOptions& s) {
  using O = ShadingOptions;
  const char* mode = s.mode == O::Mode::Mix ? "Fresnel mix" : s.mode == O::Mode::Reflection ? "reflection" : "refraction";
  const char* fresnel = s.fresnel == O::Fresnel::Exact ? "exact" : "Schlick";
  const char* correction = s.correction == O::Correction::None ? "no correction"
                           : s.correction == O::Correction::Box   ? "box corrected"
                           : s.correction == O::Correction::March ? "marched"
                                                                   : "traced";
  const char* lookup = s.lookup == O::Lookup::Cube ? "cube" : "sphere map";
  return std::string(mode) + ", " + fresnel + ", " + correction + ", " + lookup + ", " +
         (s.dispersion ? "dispersion" : "no dispersion") + ", " + (s.shadows ? std::string("shadows (") + name(s.shadowTechnique) + ")" : std::string("no shadows"));
}

std::string materialLabel(const Material& m) {
  char text[128];
  std::snprintf(text, sizeof text, "%s: ior %.2f, roughness %.2f", m.name.c_str(), m.ior, m.roughness);
  return text;
}

}  // namespace prism::view
