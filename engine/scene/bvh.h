// A binary BVH over a mesh's triangles (binned SAH), flattened into GpuBvhNode for the shaders'
// stack traversal (shaders/trace.glsl), and the CPU traversal that mirrors it (tests, tools).
#pragma once
#include <array>
#include <cstdint>
#include <functional>
#include <optional>
#include <span>
#include <vector>

#include "scene/mesh.h"

namespace prism {

// Builds the BVH of `mesh` in object space, reordering mesh.indices so that each leaf's triangles
// are contiguous. Node 0 is the root; indices in the nodes are relative (shaders/shared.h). The
// depth stays below PRISM_BVH_STACK.
std::vector<gpu::GpuBvhNode> buildBvh(Mesh& mesh);

// The scene's top level: a BVH over the objects' world boxes (binned SAH, leaves of one object
// unless the depth limit stops the split), rebuilt whenever they move. Its nodes are in
// depth-first order (a node's first child follows it) and info.z is the index past the node's
// subtree, so the shaders walk it without a stack (a stack array in a fragment shader is lowered
// by lavapipe to code that made the shading pass 600x slower). A leaf's info.x / info.y are its
// first entry in `objects` and its count; `objects` holds object indices.
struct ObjectBvh {
  std::vector<gpu::GpuBvhNode> nodes;
  std::vector<uint32_t> objects;
};
ObjectBvh buildObjectBvh(std::span<const std::array<glm::vec3, 2>> boxes);

// The nearest object along origin + t dir through the top level, as trace.glsl walks it:
// hit(object, tMax) returns the object's nearest t below tMax (else 3e38). Of equal distances the
// lowest index wins, as in a loop over the objects in order.
std::optional<uint32_t> traceObjectBvh(const ObjectBvh& bvh, glm::vec3 origin, glm::vec3 dir,
                                       const std::function<float(uint32_t object, float tMax)>& hit);

struct BvhStats {
  uint32_t nodes = 0, leaves = 0, depth = 0, maxLeafSize = 0;
};
BvhStats bvhStats(std::span<const gpu::GpuBvhNode> nodes);

struct TriangleHit {
  float t = 0.0f;            // in units of the ray direction's length
  uint32_t triangle = 0;     // index into mesh.indices / 3
  float u = 0.0f, v = 0.0f;  // barycentrics of the second and third vertex
};

// Möller–Trumbore: the hit of origin + t dir (dir need not be unit) with PRISM_RAY_TMIN < t < tMax.
std::optional<TriangleHit> intersectTriangle(glm::vec3 origin, glm::vec3 dir, glm::vec3 a, glm::vec3 b, glm::vec3 c,
                                             float tMax);

// The nearest hit through the BVH, as trace.glsl traverses it; and by testing every triangle.
std::optional<TriangleHit> traceBvh(std::span<const gpu::GpuBvhNode> nodes, const Mesh& mesh, glm::vec3 origin,
                                    glm::vec3 dir);
std::optional<TriangleHit> traceTriangles(const Mesh& mesh, glm::vec3 origin, glm::vec3 dir);

}  // namespace prism
