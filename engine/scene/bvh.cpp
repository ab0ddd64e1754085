#include "scene/bvh.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace prism {
namespace {

constexpr float kNoHit = 3.0e38f;  // as trace.glsl
constexpr uint32_t kBins = 16;
constexpr uint32_t kMaxLeaf = 8;  // larger leaves of triangles are split even when SAH would keep them
constexpr uint32_t kMaxDepth = PRISM_BVH_STACK - 1;
constexpr float kTraversalCost = 1.0f;  // relative to one triangle test

struct Aabb {
  glm::vec3 lo{std::numeric_limits<float>::infinity()}, hi{-std::numeric_limits<float>::infinity()};
  void grow(glm::vec3 p) { lo = glm::min(lo, p), hi = glm::max(hi, p); }
  void grow(const Aabb& b) { lo = glm::min(lo, b.lo), hi = glm::max(hi, b.hi); }
  float area() const {
    glm::vec3 e = glm::max(hi - lo, glm::vec3(0.0f));
    return e.x * e.y + e.y * e.z + e.z * e.x;
  }
};

struct Split {
  int axis = -1;     // -1: no useful split (centroids coincide)
  uint32_t bin = 0;  // triangles in bins < bin go left
  float cost = std::numeric_limits<float>::infinity();
};

class Builder {
 public:
  // Over primitives with these bounds; leaves of at most maxLeaf primitives unless SAH splits them
  // anyway (or the depth limit stops it).
  Builder(std::vector<Aabb> bounds, uint32_t maxLeaf) : bounds_(std::move(bounds)), maxLeaf_(maxLeaf) {
    for (uint32_t t = 0; t < uint32_t(bounds_.size()); ++t) {
      centroids_.push_back(0.5f * (bounds_[t].lo + bounds_[t].hi));
      order_.push_back(t);
      all_.grow(bounds_[t]);
    }
    // Bounds grow by a few ulps of the whole's size: a ray hitting a primitive on a box face is
    // never rejected by the box test's rounding.
    glm::vec3 e = all_.hi - all_.lo;
    pad_ = 1e-6f * std::max({e.x, e.y, e.z, 1e-30f});
  }

  std::vector<gpu::GpuBvhNode> build() {
    if (order_.empty()) return {};
    nodes_.resize(1);
    build(0, 0, uint32_t(order_.size()), 0);
    return std::move(nodes_);
  }
  const std::vector<uint32_t>& order() const { return order_; }

 private:
  void build(uint32_t node, uint32_t first, uint32_t count, uint32_t depth) {
    Aabb b, cb;
    for (uint32_t i = first; i < first + count; ++i) b.grow(bounds_[order_[i]]), cb.grow(centroids_[order_[i]]);
    nodes_[node].boundsMin = glm::vec4(b.lo - pad_, 0.0f);
    nodes_[node].boundsMax = glm::vec4(b.hi + pad_, 0.0f);
    uint32_t mid = depth + 1 < kMaxDepth && count > 1 ? splitPoint(first, count, b, cb) : first;
    if (mid == first) {
      nodes_[node].info = glm::uvec4(first, count, 0u, 0u);
      return;
    }
    uint32_t child = uint32_t(nodes_.size());
    nodes_.resize(child + 2);
    nodes_[node].info = glm::uvec4(child, 0u, 0u, 0u);
    build(child, first, mid - first, depth + 1);
    build(child + 1, mid, first + count - mid, depth + 1);
  }

  // Where to split order_[first, first + count): `first` keeps it a leaf.
  uint32_t splitPoint(uint32_t first, uint32_t count, const Aabb& b, const Aabb& cb) {
    Split s = bestSplit(first, count, b, cb);
    bool worthIt = s.axis >= 0 && s.cost < float(count);
    if (!worthIt && count <= maxLeaf_) return first;
    auto* begin = order_.data() + first;
    auto* end = begin + count;
    if (s.axis >= 0) {
      auto* m = std::partition(begin, end, [&](uint32_t t) { return binOf(centroids_[t], cb, s.axis) < s.bin; });
      if (m != begin && m != end) return first + uint32_t(m - begin);
    }
    // Coincident centroids: halve by count along the widest axis.
    glm::vec3 e = cb.hi - cb.lo;
    int axis = e.x >= e.y && e.x >= e.z ? 0 : (e.y >= e.z ? 1 : 2);
    auto* m = begin + count / 2;
    std::nth_element(begin, m, end, [&](uint32_t a, uint32_t c) { return centroids_[a][axis] < centroids_[c][axis]; });
    return first + count / 2;
  }

  static uint32_t binOf(glm::vec3 c, const Aabb& cb, int axis) {
    float extent = cb.hi[axis] - cb.lo[axis];
    return std::min(kBins - 1, uint32_t(float(kBins) * (c[axis] - cb.lo[axis]) / extent));
  }

  // Binned surface-area heuristic: cost = traversal + (A_left N_left + A_right N_right) / A_node.
  Split bestSplit(uint32_t first, uint32_t count, const Aabb& b, const Aabb& cb) const {
    Split best;
    for (int axis = 0; axis < 3; ++axis) {
      if (!(cb.hi[axis] > cb.lo[axis])) continue;
      std::array<Aabb, kBins> bins;
      std::array<uint32_t, kBins> counts{};
      for (uint32_t i = first; i < first + count; ++i) {
        uint32_t t = order_[i], k = binOf(centroids_[t], cb, axis);
        bins[k].grow(bounds_[t]);
        ++counts[k];
      }
      std::array<float, kBins> rightCost{};  // A * N of bins >= k
      Aabb acc;
      uint32_t n = 0;
      for (uint32_t k = kBins - 1; k > 0; --k) {
        acc.grow(bins[k]);
        n += counts[k];
        rightCost[k] = acc.area() * float(n);
      }
      acc = Aabb();
      n = 0;
      for (uint32_t k = 1; k < kBins; ++k) {
        acc.grow(bins[k - 1]);
        n += counts[k - 1];
        if (n == 0 || n == count) continue;
        float cost = kTraversalCost + (acc.area() * float(n) + rightCost[k]) / std::max(b.area(), 1e-30f);
        if (cost < best.cost) best = {axis, k, cost};
      }
    }
    return best;
  }

  std::vector<Aabb> bounds_;
  std::vector<glm::vec3> centroids_;
  std::vector<uint32_t> order_;
  std::vector<gpu::GpuBvhNode> nodes_;
  uint32_t maxLeaf_ = kMaxLeaf;
  Aabb all_;
  float pad_ = 0.0f;
};

// Entry distance of the ray into the node's box within (PRISM_RAY_TMIN, tMax), else kNoHit.
float nodeEntry(const gpu::GpuBvhNode& n, glm::vec3 o, glm::vec3 inv, float tMax) {
  glm::vec3 t0 = (glm::vec3(n.boundsMin) - o) * inv, t1 = (glm::vec3(n.boundsMax) - o) * inv;
  glm::vec3 lo = glm::min(t0, t1), hi = glm::max(t0, t1);
  float tNear = std::max(std::max(lo.x, lo.y), std::max(lo.z, float(PRISM_RAY_TMIN)));
  float tFar = std::min(std::min(hi.x, hi.y), std::min(hi.z, tMax));
  return tNear <= tFar ? tNear : kNoHit;
}

glm::vec3 corner(const Mesh& mesh, uint32_t triangle, int k) {
  return glm::vec3(mesh.vertices[mesh.indices[3 * triangle + k]].position);
}

// Tests `triangle` and keeps it in `hit` when nearer.
void testTriangle(const Mesh& mesh, uint32_t triangle, glm::vec3 o, glm::vec3 d, std::optional<TriangleHit>& hit) {
  float tMax = hit ? hit->t : kNoHit;
  if (auto h = intersectTriangle(o, d, corner(mesh, triangle, 0), corner(mesh, triangle, 1), corner(mesh, triangle, 2),
                                 tMax)) {
    hit = h;
    hit->triangle = triangle;
  }
}

uint32_t depthOf(std::span<const gpu::GpuBvhNode> nodes, uint32_t node) {
  if (nodes[node].info.y != 0) return 0;
  return 1 + std::max(depthOf(nodes, nodes[node].info.x), depthOf(nodes, nodes[node].info.x + 1));
}

}  // namespace

std::vector<gpu::GpuBvhNode> buildBvh(Mesh& mesh) {
  std::vector<Aabb> bounds;
  for (uint32_t t = 0; t < mesh.triangleCount(); ++t) {
    Aabb b;
    for (int k = 0; k < 3; ++k) b.grow(glm::vec3(mesh.vertices[mesh.indices[3 * t + k]].position));
    bounds.push_back(b);
  }
  Builder builder(std::move(bounds), kMaxLeaf);
  std::vector<gpu::GpuBvhNode> nodes = builder.build();
  std::vector<uint32_t> indices;
  indices.reserve(mesh.indices.size());
  for (uint32_t t : builder.order())
    indices.insert(indices.end(), mesh.indices.begin() + 3 * t, mesh.indices.begin() + 3 * t + 3);
  mesh.indices = std::move(indices);
  return nodes;
}

namespace {
// Node `node` of `nodes` and its subtree into `out` in depth-first order (left first), each node's
// info.z the index after its subtree; leaves keep their object range, inner nodes info.x = 0.
void emitDepthFirst(const std::vector<gpu::GpuBvhNode>& nodes, uint32_t node, std::vector<gpu::GpuBvhNode>& out) {
  const uint32_t at = uint32_t(out.size());
  out.push_back(nodes[node]);
  if (nodes[node].info.y == 0) {
    out[at].info.x = 0;
    emitDepthFirst(nodes, nodes[node].info.x, out);
    emitDepthFirst(nodes, nodes[node].info.x + 1, out);
  }
  out[at].info.z = uint32_t(out.size());
}
}  // namespace

ObjectBvh buildObjectBvh(std::span<const std::array<glm::vec3, 2>> boxes) {
  std::vector<Aabb> bounds;
  for (const auto& b : boxes) {
    // A few ulps of the box's own size more (a plane's box is flat): the shaders' box test, in
    // world space, never rejects a hit found in object space.
    const glm::vec3 e = b[1] - b[0];
    const float pad = 1e-5f * std::max({e.x, e.y, e.z, 1e-30f}) + 1e-30f;
    bounds.push_back({b[0] - pad, b[1] + pad});
  }
  Builder builder(std::move(bounds), 1);
  const std::vector<gpu::GpuBvhNode> nodes = builder.build();
  ObjectBvh bvh;
  if (!nodes.empty()) emitDepthFirst(nodes, 0, bvh.nodes);
  bvh.objects = builder.order();
  return bvh;
}

std::optional<uint32_t> traceObjectBvh(const ObjectBvh& bvh, glm::vec3 o, glm::vec3 d,
                                       const std::function<float(uint32_t object, float tMax)>& hit) {
  std::optional<uint32_t> nearest;
  if (bvh.nodes.empty()) return nearest;
  const glm::vec3 inv = 1.0f / d;
  float best = kNoHit;
  uint32_t bestObject = 0;
  const uint32_t end = bvh.nodes[0].info.z;
  for (uint32_t node = 0; node < end;) {
    const gpu::GpuBvhNode& n = bvh.nodes[node];
    if (nodeEntry(n, o, inv, best) >= kNoHit) {
      node = n.info.z;  // past its subtree
      continue;
    }
    for (uint32_t k = 0; k < n.info.y; ++k) {
      const uint32_t object = bvh.objects[n.info.x + k];
      // As a loop over the objects in order would: of equal distances the lowest index.
      const bool earlier = !nearest || object < bestObject;
      const float t = hit(object, earlier ? std::nextafter(best, kNoHit) : best);
      if (t < best || (earlier && t == best && t < kNoHit)) best = t, bestObject = object, nearest = object;
    }
    ++node;  // its first child, or (a leaf) what follows it
  }
  return nearest;
}

BvhStats bvhStats(std::span<const gpu::GpuBvhNode> nodes) {
  BvhStats s;
  s.nodes = uint32_t(nodes.size());
  for (const auto& n : nodes)
    if (n.info.y != 0) ++s.leaves, s.maxLeafSize = std::max(s.maxLeafSize, n.info.y);
  s.depth = nodes.empty() ? 0 : depthOf(nodes, 0);
  return s;
}

std::optional<TriangleHit> intersectTriangle(glm::vec3 o, glm::vec3 d, glm::vec3 a, glm::vec3 b, glm::vec3 c,
                                             float tMax) {
  glm::vec3 e1 = b - a, e2 = c - a, p = glm::cross(d, e2);
  float det = glm::dot(e1, p);
  if (det == 0.0f) return {};
  float inv = 1.0f / det;
  glm::vec3 s = o - a;
  float u = glm::dot(s, p) * inv;
  if (u < 0.0f || u > 1.0f) return {};
  glm::vec3 q = glm::cross(s, e1);
  float v = glm::dot(d, q) * inv;
  if (v < 0.0f || u + v > 1.0f) return {};
  float t = glm::dot(e2, q) * inv;
  if (!(t > float(PRISM_RAY_TMIN) && t < tMax)) return {};
  return TriangleHit{t, 0, u, v};
}

std::optional<TriangleHit> traceBvh(std::span<const gpu::GpuBvhNode> nodes, const Mesh& mesh, glm::vec3 o,
                                    glm::vec3 d) {
  std::optional<TriangleHit> hit;
  if (nodes.empty()) return hit;
  const glm::vec3 inv = 1.0f / d;
  auto best = [&] { return hit ? hit->t : kNoHit; };
  if (nodeEntry(nodes[0], o, inv, best()) >= kNoHit) return hit;
  std::array<uint32_t, PRISM_BVH_STACK> stack;
  std::array<float, PRISM_BVH_STACK> stackT;
  uint32_t sp = 0, node = 0;
  while (true) {
    const gpu::GpuBvhNode& n = nodes[node];
    if (n.info.y != 0) {
      for (uint32_t k = 0; k < n.info.y; ++k) testTriangle(mesh, n.info.x + k, o, d, hit);
    } else {
      uint32_t left = n.info.x;
      float tl = nodeEntry(nodes[left], o, inv, best()), tr = nodeEntry(nodes[left + 1], o, inv, best());
      bool leftFirst = tl <= tr;
      float tFar = leftFirst ? tr : tl;
      if (tFar < kNoHit) stack[sp] = leftFirst ? left + 1 : left, stackT[sp++] = tFar;
      if (std::min(tl, tr) < kNoHit) {
        node = leftFirst ? left : left + 1;
        continue;
      }
    }
    // Next: the nearest pushed node still in front of the best hit.
    while (sp > 0 && stackT[sp - 1] >= best()) --sp;
    if (sp == 0) break;
    node = stack[--sp];
  }
  return hit;
}

std::optional<TriangleHit> traceTriangles(const Mesh& mesh, glm::vec3 o, glm::vec3 d) {
  std::optional<TriangleHit> hit;
  for (uint32_t t = 0; t < mesh.triangleCount(); ++t) testTriangle(mesh, t, o, d, hit);
  return hit;
}

}  // namespace prism
