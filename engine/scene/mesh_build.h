// What the OBJ and glTF loaders share (internal to scene/): a loaded triangle, and the mesh built
// from a list of them.
#pragma once
#include <array>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "scene/mesh.h"

namespace prism::detail {

// Mesh coordinates (after any glTF node transform) must be within this of the origin: beyond it the
// BVH's box areas and surface-area costs overflow float (and a ray tracer has no business there).
constexpr float kMaxCoordinate = 1e15f;

// One loaded triangle: corner positions, (optionally, all three or none) normals and tangents
// (xyz, w the bitangent's sign), and texture coordinates (xy TEXCOORD_0, zw TEXCOORD_1; zero where
// the file has none).
struct RawTriangle {
  std::array<glm::vec3, 3> p;
  std::array<glm::vec3, 3> n;
  bool hasNormals;
  std::array<glm::vec4, 3> uv{};
  std::array<glm::vec4, 3> t{};
  bool hasTangents = false;
  std::array<glm::vec4, 3> color{glm::vec4(1.0f), glm::vec4(1.0f), glm::vec4(1.0f)};  // glTF COLOR_0 (linear rgba)
};

struct BuildOptions {
  bool flatNormals = false;  // without the file's normals: flat ones (glTF), else smooth (OBJ)
  int tangentSet = -1;       // the TEXCOORD set to make tangents for where the file has none (-1: none)
};

// Zero-area triangles dropped (one warning), and either the file's normals and tangents (one
// vertex per distinct position, normal, tangent, texture coordinates and colour) or computed normals:
// smooth area-weighted ones over welded positions, or flat ones. Tangents the file does not give
// (or that come with computed normals, which glTF says to ignore) are generated for
// options.tangentSet (generateTangents). Throws prism::Error "<name>: no triangles" when none is left.
Mesh buildMesh(const std::vector<RawTriangle>& tris, const std::string& name, MeshStats* stats, BuildOptions options = {});

}  // namespace prism::detail
