#include <algorithm>
#include <array>
#include <iostream>
#include <map>

#include "base/error.h"
#include "scene/mesh_build.h"

namespace prism {
namespace detail {
namespace {

// Zero area, up to rounding: the triangle's height is below 1e-7 of its longest edge.
bool degenerate(glm::vec3 a, glm::vec3 b, glm::vec3 c) {
  float longest = std::max({glm::dot(b - a, b - a), glm::dot(c - b, c - b), glm::dot(a - c, a - c)});
  float area2 = glm::length(glm::cross(b - a, c - a));
  return !(area2 > 1e-7f * longest);
}

// Identical positions share one vertex, so normals are smoothed across unwelded patch seams.
struct Welder {
  std::map<std::array<float, 3>, uint32_t> index;
  uint32_t operator()(glm::vec3 p) {
    return index.emplace(std::array{p.x, p.y, p.z}, uint32_t(index.size())).first->second;
  }
};

}  // namespace

Mesh buildMesh(const std::vector<RawTriangle>& tris, const std::string& name, MeshStats* stats, BuildOptions options) {
  MeshStats st;
  bool fileNormals = true, fileTangents = true;
  std::vector<const RawTriangle*> kept;
  for (const RawTriangle& t : tris) {
    if (degenerate(t.p[0], t.p[1], t.p[2])) {
      ++st.degenerateDropped;
      continue;
    }
    for (const glm::vec3& n : t.n) fileNormals = fileNormals && t.hasNormals && glm::length(n) > 0.0f;
    for (const glm::vec4& tg : t.t) fileTangents = fileTangents && t.hasTangents && glm::length(glm::vec3(tg)) > 0.0f;
    kept.push_back(&t);
  }
  if (kept.empty())
    throw Error(name + ": no triangles" +
                (st.degenerateDropped ? " (all " + std::to_string(st.degenerateDropped) + " are degenerate)" : ""));
  if (st.degenerateDropped)
    std::cerr << "warning: " << name << ": dropped " << st.degenerateDropped << " degenerate (zero-area) triangles\n";
  // glTF: tangents without normals are ignored (the computed normals would not match them).
  fileTangents = fileTangents && fileNormals && options.tangentSet >= 0;

  Mesh m;
  if (fileNormals || options.flatNormals) {
    // One vertex per distinct position, normal, tangent, texture coordinates and colour; flat
    // normals for the triangles that have none (glTF: per primitive).
    std::map<std::array<float, 18>, uint32_t> index;
    for (const RawTriangle* t : kept) {
      const glm::vec3 face = glm::normalize(glm::cross(t->p[1] - t->p[0], t->p[2] - t->p[0]));
      const bool own = t->hasNormals && glm::length(t->n[0]) > 0.0f && glm::length(t->n[1]) > 0.0f && glm::length(t->n[2]) > 0.0f;
      st.normalsComputed = st.normalsComputed || !own;
      for (int c = 0; c < 3; ++c) {
        const glm::vec3 p = t->p[c], n = own ? glm::normalize(t->n[c]) : face;
        const glm::vec4 uv = t->uv[c];
        glm::vec4 tg(0.0f);
        if (fileTangents) tg = glm::vec4(glm::normalize(glm::vec3(t->t[c])), t->t[c].w < 0.0f ? -1.0f : 1.0f);
        const glm::vec4 col = t->color[c];
        auto [it, added] = index.emplace(std::array{p.x, p.y, p.z, n.x, n.y, n.z, uv.x, uv.y, uv.z, uv.w, tg.x, tg.y, tg.z, tg.w,
                                                    col.r, col.g, col.b, col.a},
                                         uint32_t(m.vertices.size()));
        if (added) m.vertices.push_back(makeVertex(p, n, uv, tg, col));
        m.indices.push_back(it->second);
      }
    }
  } else {
    st.normalsComputed = true;
    // Normals are smoothed over welded positions; a vertex is a distinct (position, texture
    // coordinates, colour) triple, so a texture seam keeps its two sides' coordinates (without coordinates
    // there is one vertex per position).
    Welder weld;
    std::vector<uint32_t> welded;  // per corner: its position's index
    std::map<std::pair<uint32_t, std::array<float, 8>>, uint32_t> index;
    std::vector<uint32_t> positionOf;  // per vertex: its position's index
    for (const RawTriangle* t : kept)
      for (int c = 0; c < 3; ++c) {
        const uint32_t w = weld(t->p[c]);
        welded.push_back(w);
        const glm::vec4 uv = t->uv[c], col = t->color[c];
        auto [it, added] = index.emplace(std::pair{w, std::array{uv.x, uv.y, uv.z, uv.w, col.r, col.g, col.b, col.a}},
                                         uint32_t(m.vertices.size()));
        if (added) {
          m.vertices.push_back(makeVertex(t->p[c], glm::vec3(0.0f), uv, glm::vec4(0.0f), col));
          positionOf.push_back(w);
        }
        m.indices.push_back(it->second);
      }
    // Area-weighted: the unnormalized face normal has length twice the triangle's area.
    std::vector<glm::vec3> normals(weld.index.size(), glm::vec3(0.0f));
    for (size_t k = 0; k < m.indices.size(); k += 3) {
      const glm::vec3 a(m.vertices[m.indices[k]].position), b(m.vertices[m.indices[k + 1]].position),
          c(m.vertices[m.indices[k + 2]].position);
      const glm::vec3 n = glm::cross(b - a, c - a);
      for (size_t j = 0; j < 3; ++j) normals[welded[k + j]] += n;
    }
    for (size_t i = 0; i < m.vertices.size(); ++i) {
      const glm::vec3 n = normals[positionOf[i]];
      const float len = glm::length(n);
      m.vertices[i].normal = len > 0.0f ? glm::vec4(n / len, 0.0f) : glm::vec4(0, 1, 0, 0);  // opposite faces cancelled: any unit normal
    }
  }
  if (options.tangentSet >= 0 && !fileTangents) {
    generateTangents(m, uint32_t(options.tangentSet));
    st.tangentsGenerated = true;
  }
  if (stats) *stats = st;
  return m;
}

}  // namespace detail

GeometryRange SceneGeometry::append(const Mesh& mesh, std::span<const gpu::GpuBvhNode> bvh) {
  GeometryRange r{uint32_t(nodes.size()), uint32_t(triangles.size()), uint32_t(vertices.size()), mesh.triangleCount()};
  vertices.insert(vertices.end(), mesh.vertices.begin(), mesh.vertices.end());
  for (size_t k = 0; k < mesh.indices.size(); k += 3)
    triangles.push_back({glm::uvec4(mesh.indices[k], mesh.indices[k + 1], mesh.indices[k + 2], 0u)});
  nodes.insert(nodes.end(), bvh.begin(), bvh.end());
  return r;
}

}  // namespace prism
