// The scene a user names on the command line (capture, prism-view): a JSON scene, or a glTF file
// lit by --env (default: io/paths.h's defaultGltfEnvironment) with its probe at --probe (default:
// the centre of its bounds).
#pragma once
#include <filesystem>
#include <optional>

#include <glm/glm.hpp>

#include "scene/scene.h"

namespace prism {

struct SceneInput {
  std::filesystem::path scene;
  std::filesystem::path env;        // glTF only
  std::optional<glm::vec3> probe;   // glTF only
};

// Throws prism::Error naming the file, or --env / --probe when given with a JSON scene.
Scene loadSceneInput(const SceneInput& input);

}  // namespace prism
