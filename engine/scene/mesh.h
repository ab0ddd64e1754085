// Triangle meshes: the generated stand-ins of the analytic shapes (rasterized), meshes loaded from
// OBJ files, and the packed geometry of a scene (what the GPU's vertex, triangle and BVH buffers hold).
#pragma once
#include <cstdint>
#include <filesystem>
#include <span>
#include <vector>

#include "shared.h"

namespace prism {

// A vertex: no tangent unless given, vertex colour 1 unless given.
inline gpu::GpuVertex makeVertex(glm::vec3 position, glm::vec3 normal, glm::vec4 uv = glm::vec4(0.0f),
                                 glm::vec4 tangent = glm::vec4(0.0f), glm::vec4 color = glm::vec4(1.0f)) {
  return {glm::vec4(position, 1.0f), glm::vec4(normal, 0.0f), uv, tangent, color};
}

struct Mesh {
  std::vector<gpu::GpuVertex> vertices;
  std::vector<uint32_t> indices;  // counter-clockwise triangles seen from outside
  uint32_t triangleCount() const { return uint32_t(indices.size() / 3); }
};

// A unit sphere at the origin: `rings` latitude bands, `segments` longitude segments.
Mesh makeUvSphere(uint32_t segments, uint32_t rings);
// The cube [-1, 1]^3 with one normal per face (24 vertices, 12 triangles).
Mesh makeBox();
// A torus about the y axis: ring radius 1, tube radius `tube` (< 1), smooth normals,
// counter-clockwise seen from outside.
// An octagon around the unit circle's centre in z = 0 (vertices on the unit circle, half a side off
// the axes), counter-clockwise seen from +z: a sphere's silhouette (silhouettePlacement).
Mesh makeOctagon();
Mesh makeTorus(float tube, uint32_t ringSegments, uint32_t tubeSegments);
// The square [-1, 1]^2 in y = 0, both sides: normal +Y seen from above, -Y from below.
Mesh makeQuad();

struct MeshStats {
  uint32_t degenerateDropped = 0;  // zero-area triangles left out
  bool normalsComputed = false;    // the file had no (usable) normals: they were computed
  bool tangentsGenerated = false;  // tangents were generated (generateTangents)
};

// Loads a Wavefront OBJ: polygons fanned into triangles, zero-area triangles dropped (one warning
// on stderr saying how many), smooth area-weighted normals over welded positions when the file
// has none. Throws prism::Error "<file>: [line N: ]<what>" for a missing or unreadable file,
// malformed or non-finite numbers, out-of-range indices, or no triangles.
Mesh loadObj(const std::filesystem::path& file, MeshStats* stats = nullptr);

// Loads a glTF 2.0 file (.gltf with embedded or external buffers, or .glb) through tinygltf: every
// triangle primitive of the default scene's nodes, with the nodes' world transforms applied (so the
// mesh is in the file's scene space), then as loadObj (degenerate triangles dropped), but with flat
// normals where a primitive has no NORMAL, as glTF says. Materials are ignored. Throws
// prism::Error naming the file and the primitive for anything it cannot use.
Mesh loadGltf(const std::filesystem::path& file, MeshStats* stats = nullptr);

// Tangents for a normal texture read through TEXCOORD set `texCoordSet` (0 or 1), with MikkTSpace's
// semantics (what glTF asks for when a file has no TANGENT): each triangle's tangent and bitangent
// are the directions of increasing u and v; at each vertex the triangles' tangents, projected into
// the plane of the vertex normal, are summed weighted by the corner angle; a vertex where triangles
// of both handednesses meet is split in two; w is the handedness (B = w cross(N, T)). A vertex with
// no usable triangle (zero texture area) gets some unit tangent orthogonal to its normal, w = 1.
// (Not MikkTSpace's code: its welding and degenerate-triangle rules may differ in corner cases.)
void generateTangents(Mesh& mesh, uint32_t texCoordSet);

// Where one shape's entries start in SceneGeometry (GpuObject.geometry).
struct GeometryRange {
  uint32_t firstNode = 0, firstTriangle = 0, firstVertex = 0, triangleCount = 0;
};

// One tessellation of the generated sphere (a UV sphere of `segments` and segments / 2 rings).
struct SphereLod {
  uint32_t segments = 0;
  GeometryRange range;
};

// Every shape's vertices, triangles and BVH nodes, concatenated; each shape's own indices stay
// relative to its range (shaders/shared.h).
struct SceneGeometry {
  std::vector<gpu::GpuVertex> vertices;
  std::vector<gpu::GpuTriangle> triangles;
  std::vector<gpu::GpuBvhNode> nodes;
  // The generated sphere's tessellations, finest first (PRISM_SPHERE_LODS; the first is every
  // sphere object's own range): empty without spheres.
  std::vector<SphereLod> sphereLods;
  // With sphereLods: the octagon a sphere is drawn as where it is drawn as its silhouette
  // (drawsSilhouette, silhouettePlacement).
  GeometryRange sphereSilhouette;

  // `bvh` is the mesh's (buildBvh); the analytic shapes are traced without one.
  GeometryRange append(const Mesh& mesh, std::span<const gpu::GpuBvhNode> bvh = {});
};

}  // namespace prism
