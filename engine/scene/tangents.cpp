// Tangent frames for normal textures (mesh.h, generateTangents): MikkTSpace's semantics, per vertex.
#include <cmath>
#include <map>
#include <utility>

#include "scene/mesh.h"

namespace prism {
namespace {

// Some unit vector orthogonal to unit n.
glm::vec3 anyOrthogonal(glm::vec3 n) {
  const glm::vec3 a = std::abs(n.x) < 0.9f ? glm::vec3(1, 0, 0) : glm::vec3(0, 1, 0);
  return glm::normalize(glm::cross(a, n));
}

// The angle at corner p0 of the triangle (p0, p1, p2).
float cornerAngle(glm::vec3 p0, glm::vec3 p1, glm::vec3 p2) {
  const glm::vec3 a = p1 - p0, b = p2 - p0;
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b));
}

}  // namespace

void generateTangents(Mesh& mesh, uint32_t texCoordSet) {
  auto uvOf = [&](uint32_t v) {
    const glm::vec4 uv = mesh.vertices[v].uv;
    return texCoordSet == 0 ? glm::vec2(uv.x, uv.y) : glm::vec2(uv.z, uv.w);
  };
  // Per (vertex, handedness): the angle-weighted sum of the projected face tangents.
  std::map<std::pair<uint32_t, int>, glm::vec3> sums;
  std::vector<int> cornerSign(mesh.indices.size(), 0);  // 0: the triangle has no usable texture area
  for (size_t k = 0; k + 2 < mesh.indices.size(); k += 3) {
    const uint32_t v[3] = {mesh.indices[k], mesh.indices[k + 1], mesh.indices[k + 2]};
    const glm::vec3 p[3] = {glm::vec3(mesh.vertices[v[0]].position), glm::vec3(mesh.vertices[v[1]].position),
                            glm::vec3(mesh.vertices[v[2]].position)};
    const glm::vec2 uv[3] = {uvOf(v[0]), uvOf(v[1]), uvOf(v[2])};
    const glm::vec3 e1 = p[1] - p[0], e2 = p[2] - p[0];
    const glm::vec2 d1 = uv[1] - uv[0], d2 = uv[2] - uv[0];
    const float det = d1.x * d2.y - d2.x * d1.y;
    // dP/du and -dP/dv (up to the common positive factor 1 / |det|): glTF's v runs down the image
    // and a normal texture's green points up it, so its bitangent is the direction of decreasing v
    // (MikkTSpace's, run with v up, as the exporters run it).
    const float sign = det < 0.0f ? -1.0f : 1.0f;
    const glm::vec3 tangent = (e1 * d2.y - e2 * d1.y) * sign;
    const glm::vec3 bitangent = -(e2 * d1.x - e1 * d2.x) * sign;
    const float area = glm::length(glm::cross(e1, e2));
    if (!(std::abs(det) > 1e-12f * std::max(1.0f, glm::dot(d1, d1) + glm::dot(d2, d2))) || !(glm::length(tangent) > 1e-20f * area))
      continue;
    for (int c = 0; c < 3; ++c) {
      const glm::vec3 n(mesh.vertices[v[c]].normal);
      glm::vec3 t = tangent - n * glm::dot(n, tangent);
      const float len = glm::length(t);
      if (!(len > 0.0f)) continue;
      const int sign = glm::dot(glm::cross(n, tangent), bitangent) < 0.0f ? -1 : 1;
      cornerSign[k + size_t(c)] = sign;
      sums[{v[c], sign}] += t / len * cornerAngle(p[c], p[(c + 1) % 3], p[(c + 2) % 3]);
    }
  }
  // A vertex keeps its index for the first handedness it has; another one gets a copy.
  std::map<std::pair<uint32_t, int>, uint32_t> index;
  const size_t original = mesh.vertices.size();
  for (const auto& [key, sum] : sums) {
    const auto [v, sign] = key;
    gpu::GpuVertex vertex = mesh.vertices[v];
    const glm::vec3 n(vertex.normal);
    const float len = glm::length(sum);
    vertex.tangent = glm::vec4(len > 0.0f ? sum / len : anyOrthogonal(n), float(sign));
    const bool first = index.lower_bound({v, -2}) == index.lower_bound({v, 2});  // no key of v yet
    if (first) {
      mesh.vertices[v] = vertex;
      index[key] = v;
    } else {
      index[key] = uint32_t(mesh.vertices.size());
      mesh.vertices.push_back(vertex);
    }
  }
  for (size_t c = 0; c < mesh.indices.size(); ++c) {
    const uint32_t v = mesh.indices[c];
    if (cornerSign[c] != 0) {
      mesh.indices[c] = index.at({v, cornerSign[c]});
    } else if (auto it = index.lower_bound({v, -2}); it != index.end() && it->first.first == v) {
      mesh.indices[c] = it->second;  // a corner of an unusable triangle: any frame the vertex has
    }
  }
  // Vertices no usable triangle reached.
  for (size_t v = 0; v < original; ++v)
    if (glm::length(glm::vec3(mesh.vertices[v].tangent)) == 0.0f)
      mesh.vertices[v].tangent = glm::vec4(anyOrthogonal(glm::vec3(mesh.vertices[v].normal)), 1.0f);
}

}  // namespace prism
