#include "tools/scene_input.h"

#include "base/error.h"
#include "io/paths.h"

namespace prism {

Scene loadSceneInput(const SceneInput& input) {
  GltfSceneOptions gltf;
  gltf.probe = input.probe;
  gltf.environment = input.env;
  if (isGltfFile(input.scene) && gltf.environment.empty()) gltf.environment = defaultGltfEnvironment();
  return loadAnyScene(input.scene, gltf);
}

}  // namespace prism
