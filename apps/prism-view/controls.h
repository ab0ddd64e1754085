// The viewer's keys: what each does to the shading options and the hero's material, the help
// text, and the labels shown in the title bar.
#pragma once
#include <array>
#include <string>

#include "passes/shade_pass.h"
#include "scene/scene.h"
#include "window.h"

namespace prism::view {

extern const char* const kKeyHelp;

// What the viewer must do after a key; the options and material are already edited in place.
enum class KeyAction { None, Quit, Shading, Shadows, Material, ProbeSize, ReloadShaders };  // Shadows: the tracers too (a new renderer)

struct MaterialPreset {
  const char* name;
  float ior;
};
inline constexpr std::array<MaterialPreset, 4> kMaterialPresets{
    {{"water", 1.33f}, {"glass", 1.52f}, {"sapphire", 1.77f}, {"diamond", 2.42f}}};

// `material` may be null (a scene without objects: material keys do nothing). `nextPreset`
// indexes kMaterialPresets: the one M applies next.
KeyAction applyKey(const KeyPress& key, ShadingOptions& shading, Material* material, uint32_t& nextPreset);

// Sets the preset's IOR with transmission 1, metallic 0 and roughness 0.
void applyPreset(const MaterialPreset& preset, Material& material);

// 64 -> 128 -> 256 -> 64 (any other size goes to 64).
uint32_t nextProbeSize(uint32_t size);

std::string shadingLabel(const ShadingOptions& shading);
std::string materialLabel(const Material& material);

}  // namespace prism::view
