// A glTF 2.0 file read and walked once (internal to scene/): its triangle primitives in scene space
// with the material each names, and the cameras and lights its nodes place, in traversal order.
// loadGltf (a mesh object) and loadGltfScene (the file as a scene) are built on it.
#pragma once
#include <tiny_gltf.h>

#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "scene/mesh_build.h"

namespace prism::detail {

struct GltfFile {
  std::string name;  // the path, for messages
  tinygltf::Model model;
  std::vector<RawTriangle> triangles;  // every triangle primitive of the default scene, in scene space
  std::vector<int> triangleMaterial;   // per triangle: its primitive's material (-1: the default material)
  std::vector<bool> triangleColored;   // per triangle: its primitive has COLOR_0
  struct Placed {
    int index;         // into model.cameras, or into the KHR_lights_punctual lights
    int node;
    glm::mat4 world;   // the node's world transform
  };
  std::vector<Placed> cameras, lights;
  struct Primitive {
    int material;           // -1: the default material
    uint32_t texCoordSets;  // bit n: it has TEXCOORD_n
    bool colors;            // it has COLOR_0
    std::string what;       // "<file>: meshes[m].primitives[p]"
  };
  std::vector<Primitive> primitives;  // every triangle primitive placed, in traversal order
  // (model.images[i].image holds image i's encoded bytes, not its pixels)
};

// Throws prism::Error naming the file (and the glTF object) for anything it cannot use. Images are
// not decoded.
GltfFile readGltfFile(const std::filesystem::path& file);

}  // namespace prism::detail
