#include "scene/mesh.h"

#include <tiny_obj_loader.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include "vk/check.h"

namespace prism {

Mesh makeUvSphere(uint32_t segments, uint32_t rings) {
  Mesh m;
  for (uint32_t r = 0; r <= rings; ++r) {
    double theta = M_PI * double(r) / rings;  // 0 at +Y
    for (uint32_t s = 0; s <= segments; ++s) {
      double phi = 2.0 * M_PI * double(s) / segments;
      glm::vec3 n(float(std::sin(theta) * std::sin(phi)), float(std::cos(theta)),
                  float(std::sin(theta) * std::cos(phi)));
      m.vertices.push_back({glm::vec4(n, 1.0f), glm::vec4(n, 0.0f)});
    }
  }
  const uint32_t row = segments + 1;
  for (uint32_t r = 0; r < rings; ++r)
    for (uint32_t s = 0; s < segments; ++s) {
      uint32_t a = r * row + s, b = a + row;
      // counter-clockwise seen from outside: (a, b, a+1) and (a+1, b, b+1)
      if (r != 0) m.indices.insert(m.indices.end(), {a, b, a + 1});
      if (r != rings - 1) m.indices.insert(m.indices.end(), {a + 1, b, b + 1});
    }
  return m;
}

namespace {

// The square center + [-1, 1] u + [-1, 1] v with normal n = cross(u, v): counter-clockwise seen from n.
void appendSquare(Mesh& m, glm::vec3 center, glm::vec3 u, glm::vec3 v) {
  glm::vec3 n = glm::cross(u, v);
  uint32_t base = uint32_t(m.vertices.size());
  for (glm::vec2 c : {glm::vec2(-1, -1), glm::vec2(1, -1), glm::vec2(1, 1), glm::vec2(-1, 1)})
    m.vertices.push_back({glm::vec4(center + c.x * u + c.y * v, 1.0f), glm::vec4(n, 0.0f)});
  m.indices.insert(m.indices.end(), {base, base + 1, base + 2, base, base + 2, base + 3});
}

glm::vec3 axis(int a) {
  glm::vec3 e(0.0f);
  e[a % 3] = 1.0f;
  return e;
}

}  // namespace

Mesh makeBox() {
  Mesh m;
  for (int a = 0; a < 3; ++a)
    for (float s : {1.0f, -1.0f})  // cross(s e[a+1], e[a+2]) = s e[a]
      appendSquare(m, s * axis(a), s * axis(a + 1), axis(a + 2));
  return m;
}

Mesh makeQuad() {
  Mesh m;
  appendSquare(m, glm::vec3(0.0f), axis(2), axis(0));   // +Y
  appendSquare(m, glm::vec3(0.0f), -axis(2), axis(0));  // -Y
  return m;
}

namespace {

// The lines of an OBJ that tinyobjloader does not number for us: vertex, normal and face records
// in file order (1-based line numbers), with every vertex and normal checked to be 3 finite numbers
// (tinyobjloader reads "nan" or "abc" as 0).
struct ObjLines {
  std::vector<size_t> vertex, normal, face;
};

ObjLines scanObj(const std::string& text, const std::string& name) {
  ObjLines lines;
  std::istringstream in(text);
  std::string line;
  for (size_t number = 1; std::getline(in, line); ++number) {
    std::istringstream words(line);
    std::string tag;
    if (!(words >> tag)) continue;
    if (tag == "f") lines.face.push_back(number);
    if (tag != "v" && tag != "vn") continue;
    (tag == "v" ? lines.vertex : lines.normal).push_back(number);
    for (int i = 0; i < 3; ++i) {
      std::string word;
      char* end = nullptr;
      if (!(words >> word)) throw Error(name + ": line " + std::to_string(number) + ": '" + tag + "' needs 3 numbers");
      double x = std::strtod(word.c_str(), &end);
      if (*end != '\0') throw Error(name + ": line " + std::to_string(number) + ": '" + word + "' is not a number");
      if (!std::isfinite(x)) throw Error(name + ": line " + std::to_string(number) + ": '" + word + "' is not finite");
    }
  }
  return lines;
}

struct ObjData {
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  ObjLines lines;
};

ObjData readObj(const std::filesystem::path& file, const std::string& name) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw Error(name + ": no such mesh file");
  std::ifstream in(file, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  if (!in) throw Error(name + ": cannot read mesh file");
  ObjData d;
  d.lines = scanObj(ss.str(), name);
  std::vector<tinyobj::material_t> materials;
  std::string warn, err;
  std::istringstream text(ss.str());
  // Polygons are kept whole (triangulate = false) so that face k is the k-th 'f' line.
  if (!tinyobj::LoadObj(&d.attrib, &d.shapes, &materials, &warn, &err, &text, nullptr, false)) {
    while (!err.empty() && (err.back() == '\n' || err.back() == ' ')) err.pop_back();
    throw Error(name + ": " + (err.empty() ? "cannot parse" : err));
  }
  return d;
}

// Triangles as (position, normal) index pairs into the OBJ's arrays; normal -1 when absent.
struct Corner {
  int position, normal;
};

std::vector<std::array<Corner, 3>> objTriangles(const ObjData& d, const std::string& name) {
  const int positions = int(d.attrib.vertices.size() / 3), normals = int(d.attrib.normals.size() / 3);
  std::vector<std::array<Corner, 3>> tris;
  size_t face = 0;
  for (const auto& shape : d.shapes) {
    size_t first = 0;
    for (unsigned char count : shape.mesh.num_face_vertices) {
      auto outOfRange = [&](const char* what, int index, int size, const char* plural) {
        size_t line = face < d.lines.face.size() ? d.lines.face[face] : 0;
        return Error(name + ": line " + std::to_string(line) + ": " + what + " index " + std::to_string(index + 1) +
                     " is out of range (the file has " + std::to_string(size) + " " + plural + ")");
      };
      std::vector<Corner> poly;
      for (size_t k = 0; k < count; ++k) {
        const tinyobj::index_t& ix = shape.mesh.indices[first + k];
        if (ix.vertex_index < 0 || ix.vertex_index >= positions)
          throw outOfRange("vertex", ix.vertex_index, positions, "vertices");
        if (ix.normal_index >= normals) throw outOfRange("normal", ix.normal_index, normals, "normals");
        poly.push_back({ix.vertex_index, ix.normal_index});
      }
      for (size_t k = 2; k < poly.size(); ++k) tris.push_back({poly[0], poly[k - 1], poly[k]});  // a fan
      first += count;
      ++face;
    }
  }
  return tris;
}

glm::vec3 objVec3(const std::vector<tinyobj::real_t>& a, int i) { return {a[3 * i], a[3 * i + 1], a[3 * i + 2]}; }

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

Mesh loadObj(const std::filesystem::path& file, ObjStats* stats) {
  const std::string name = file.string();
  ObjData d = readObj(file, name);
  std::vector<std::array<Corner, 3>> tris = objTriangles(d, name);

  ObjStats st;
  bool fileNormals = true;
  std::vector<std::array<Corner, 3>> kept;
  for (const auto& t : tris) {
    if (degenerate(objVec3(d.attrib.vertices, t[0].position), objVec3(d.attrib.vertices, t[1].position),
                   objVec3(d.attrib.vertices, t[2].position))) {
      ++st.degenerateDropped;
      continue;
    }
    for (const Corner& c : t)
      fileNormals = fileNormals && c.normal >= 0 && glm::length(objVec3(d.attrib.normals, c.normal)) > 0.0f;
    kept.push_back(t);
  }
  if (kept.empty())
    throw Error(name + ": no triangles" +
                (st.degenerateDropped ? " (all " + std::to_string(st.degenerateDropped) + " are degenerate)" : ""));
  if (st.degenerateDropped)
    std::cerr << "warning: " << name << ": dropped " << st.degenerateDropped << " degenerate (zero-area) triangles\n";

  Mesh m;
  if (fileNormals) {
    // One vertex per distinct (position, normal) pair.
    std::map<std::pair<int, int>, uint32_t> index;
    for (const auto& t : kept)
      for (const Corner& c : t) {
        auto [it, added] = index.emplace(std::pair{c.position, c.normal}, uint32_t(m.vertices.size()));
        if (added)
          m.vertices.push_back({glm::vec4(objVec3(d.attrib.vertices, c.position), 1.0f),
                                glm::vec4(glm::normalize(objVec3(d.attrib.normals, c.normal)), 0.0f)});
        m.indices.push_back(it->second);
      }
  } else {
    st.normalsComputed = true;
    Welder weld;
    for (const auto& t : kept)
      for (const Corner& c : t) {
        glm::vec3 p = objVec3(d.attrib.vertices, c.position);
        uint32_t i = weld(p);
        if (i == m.vertices.size()) m.vertices.push_back({glm::vec4(p, 1.0f), glm::vec4(0.0f)});
        m.indices.push_back(i);
      }
    // Area-weighted: the unnormalized face normal has length twice the triangle's area.
    for (size_t k = 0; k < m.indices.size(); k += 3) {
      gpu::GpuVertex* v[3] = {&m.vertices[m.indices[k]], &m.vertices[m.indices[k + 1]], &m.vertices[m.indices[k + 2]]};
      glm::vec3 n = glm::cross(glm::vec3(v[1]->position - v[0]->position), glm::vec3(v[2]->position - v[0]->position));
      for (auto* x : v) x->normal += glm::vec4(n, 0.0f);
    }
    for (auto& v : m.vertices) {
      float len = glm::length(glm::vec3(v.normal));
      v.normal = len > 0.0f ? v.normal / len : glm::vec4(0, 1, 0, 0);  // opposite faces cancelled: any unit normal
    }
  }
  if (stats) *stats = st;
  return m;
}

GeometryRange SceneGeometry::append(const Mesh& mesh, std::span<const gpu::GpuBvhNode> bvh) {
  GeometryRange r{uint32_t(nodes.size()), uint32_t(triangles.size()), uint32_t(vertices.size()), mesh.triangleCount()};
  vertices.insert(vertices.end(), mesh.vertices.begin(), mesh.vertices.end());
  for (size_t k = 0; k < mesh.indices.size(); k += 3)
    triangles.push_back({glm::uvec4(mesh.indices[k], mesh.indices[k + 1], mesh.indices[k + 2], 0u)});
  nodes.insert(nodes.end(), bvh.begin(), bvh.end());
  return r;
}

}  // namespace prism
