#include "scene/mesh.h"

#include <tiny_gltf.h>
#include <tiny_obj_loader.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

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

Mesh makeTorus(float tube, uint32_t ringSegments, uint32_t tubeSegments) {
  Mesh m;
  for (uint32_t i = 0; i <= ringSegments; ++i) {
    double u = 2.0 * M_PI * double(i) / ringSegments;
    glm::dvec3 ring(std::cos(u), 0.0, -std::sin(u));
    for (uint32_t j = 0; j <= tubeSegments; ++j) {
      double v = 2.0 * M_PI * double(j) / tubeSegments;
      glm::dvec3 n = std::cos(v) * ring + glm::dvec3(0.0, std::sin(v), 0.0);
      glm::dvec3 p = ring + double(tube) * n;
      m.vertices.push_back({glm::vec4(glm::vec3(p), 1.0f), glm::vec4(glm::vec3(n), 0.0f)});
    }
  }
  const uint32_t row = tubeSegments + 1;
  for (uint32_t i = 0; i < ringSegments; ++i)
    for (uint32_t j = 0; j < tubeSegments; ++j) {
      uint32_t a = i * row + j, b = a + row;
      m.indices.insert(m.indices.end(), {a, b, a + 1, a + 1, b, b + 1});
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

namespace {

// One loaded triangle: corner positions and (optionally, all three or none) normals.
struct RawTriangle {
  std::array<glm::vec3, 3> p;
  std::array<glm::vec3, 3> n;
  bool hasNormals;
};

// What OBJ and glTF loading share: zero-area triangles dropped (one warning), and either the
// file's normals (one vertex per distinct position and normal) or smooth area-weighted normals
// over welded positions.
Mesh buildMesh(const std::vector<RawTriangle>& tris, const std::string& name, MeshStats* stats) {
  MeshStats st;
  bool fileNormals = true;
  std::vector<const RawTriangle*> kept;
  for (const RawTriangle& t : tris) {
    if (degenerate(t.p[0], t.p[1], t.p[2])) {
      ++st.degenerateDropped;
      continue;
    }
    for (const glm::vec3& n : t.n) fileNormals = fileNormals && t.hasNormals && glm::length(n) > 0.0f;
    kept.push_back(&t);
  }
  if (kept.empty())
    throw Error(name + ": no triangles" +
                (st.degenerateDropped ? " (all " + std::to_string(st.degenerateDropped) + " are degenerate)" : ""));
  if (st.degenerateDropped)
    std::cerr << "warning: " << name << ": dropped " << st.degenerateDropped << " degenerate (zero-area) triangles\n";

  Mesh m;
  if (fileNormals) {
    std::map<std::array<float, 6>, uint32_t> index;
    for (const RawTriangle* t : kept)
      for (int c = 0; c < 3; ++c) {
        glm::vec3 p = t->p[c], n = glm::normalize(t->n[c]);
        auto [it, added] = index.emplace(std::array{p.x, p.y, p.z, n.x, n.y, n.z}, uint32_t(m.vertices.size()));
        if (added) m.vertices.push_back({glm::vec4(p, 1.0f), glm::vec4(n, 0.0f)});
        m.indices.push_back(it->second);
      }
  } else {
    st.normalsComputed = true;
    Welder weld;
    for (const RawTriangle* t : kept)
      for (const glm::vec3& p : t->p) {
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

}  // namespace

Mesh loadObj(const std::filesystem::path& file, MeshStats* stats) {
  const std::string name = file.string();
  ObjData d = readObj(file, name);
  std::vector<RawTriangle> raw;
  for (const auto& t : objTriangles(d, name)) {
    RawTriangle r{};
    r.hasNormals = true;
    for (int c = 0; c < 3; ++c) {
      r.p[c] = objVec3(d.attrib.vertices, t[c].position);
      r.hasNormals = r.hasNormals && t[c].normal >= 0;
      if (t[c].normal >= 0) r.n[c] = objVec3(d.attrib.normals, t[c].normal);
    }
    raw.push_back(r);
  }
  return buildMesh(raw, name, stats);
}

namespace {

// Element `i` of a float VEC3 accessor.
glm::vec3 readVec3(const tinygltf::Model& model, const tinygltf::Accessor& acc, size_t i, const std::string& what) {
  const tinygltf::BufferView& view = model.bufferViews.at(size_t(acc.bufferView));
  const tinygltf::Buffer& buffer = model.buffers.at(size_t(view.buffer));
  size_t stride = view.byteStride ? view.byteStride : 12;
  size_t at = view.byteOffset + acc.byteOffset + i * stride;
  if (at + 12 > buffer.data.size()) throw Error(what + " reads past its buffer");
  float v[3];
  std::memcpy(v, buffer.data.data() + at, 12);
  return {v[0], v[1], v[2]};
}

uint32_t readIndex(const tinygltf::Model& model, const tinygltf::Accessor& acc, size_t i, const std::string& what) {
  const tinygltf::BufferView& view = model.bufferViews.at(size_t(acc.bufferView));
  const tinygltf::Buffer& buffer = model.buffers.at(size_t(view.buffer));
  size_t size = acc.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE    ? 1
                : acc.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? 2
                : acc.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT   ? 4
                                                                               : 0;
  if (size == 0) throw Error(what + ": indices must be unsigned integers");
  size_t stride = view.byteStride ? view.byteStride : size;
  size_t at = view.byteOffset + acc.byteOffset + i * stride;
  if (at + size > buffer.data.size()) throw Error(what + " reads past its buffer");
  uint32_t v = 0;
  std::memcpy(&v, buffer.data.data() + at, size);  // little-endian, as glTF
  return v;
}

glm::mat4 nodeMatrix(const tinygltf::Node& n) {
  if (n.matrix.size() == 16) {
    glm::mat4 m;
    for (int i = 0; i < 16; ++i) m[i / 4][i % 4] = float(n.matrix[size_t(i)]);  // column-major, as glTF
    return m;
  }
  glm::mat4 m(1.0f);
  if (n.translation.size() == 3) m = glm::translate(m, glm::vec3(n.translation[0], n.translation[1], n.translation[2]));
  if (n.rotation.size() == 4)
    m *= glm::mat4_cast(glm::quat(float(n.rotation[3]), float(n.rotation[0]), float(n.rotation[1]), float(n.rotation[2])));
  if (n.scale.size() == 3) m = glm::scale(m, glm::vec3(n.scale[0], n.scale[1], n.scale[2]));
  return m;
}

void gltfNode(const tinygltf::Model& model, int index, const glm::mat4& parent, int depth, const std::string& name,
              std::vector<RawTriangle>& out) {
  if (index < 0 || size_t(index) >= model.nodes.size() || depth > 64) throw Error(name + ": bad node hierarchy");
  const tinygltf::Node& node = model.nodes[size_t(index)];
  glm::mat4 world = parent * nodeMatrix(node);
  glm::mat3 normalMatrix = glm::transpose(glm::inverse(glm::mat3(world)));
  if (node.mesh >= 0) {
    if (size_t(node.mesh) >= model.meshes.size()) throw Error(name + ": node " + std::to_string(index) + ": bad mesh index");
    const tinygltf::Mesh& mesh = model.meshes[size_t(node.mesh)];
    for (size_t p = 0; p < mesh.primitives.size(); ++p) {
      const tinygltf::Primitive& prim = mesh.primitives[p];
      std::string what = name + ": meshes[" + std::to_string(node.mesh) + "].primitives[" + std::to_string(p) + "]";
      if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1) continue;  // points and lines have no surface
      auto pos = prim.attributes.find("POSITION");
      if (pos == prim.attributes.end()) throw Error(what + ": no POSITION");
      const tinygltf::Accessor& pa = model.accessors.at(size_t(pos->second));
      if (pa.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT || pa.type != TINYGLTF_TYPE_VEC3 || pa.sparse.isSparse ||
          pa.bufferView < 0)
        throw Error(what + ": POSITION must be a dense float VEC3 accessor");
      const tinygltf::Accessor* na = nullptr;
      if (auto nit = prim.attributes.find("NORMAL"); nit != prim.attributes.end()) {
        na = &model.accessors.at(size_t(nit->second));
        if (na->componentType != TINYGLTF_COMPONENT_TYPE_FLOAT || na->type != TINYGLTF_TYPE_VEC3 || na->count != pa.count ||
            na->sparse.isSparse || na->bufferView < 0)
          throw Error(what + ": NORMAL must be a dense float VEC3 accessor of POSITION's count");
      }
      std::vector<uint32_t> indices;
      if (prim.indices >= 0) {
        const tinygltf::Accessor& ia = model.accessors.at(size_t(prim.indices));
        if (ia.bufferView < 0 || ia.sparse.isSparse) throw Error(what + ": indices must be dense");
        for (size_t i = 0; i < ia.count; ++i) indices.push_back(readIndex(model, ia, i, what));
      } else {
        for (size_t i = 0; i < pa.count; ++i) indices.push_back(uint32_t(i));
      }
      if (indices.size() % 3) throw Error(what + ": the index count is not a multiple of 3");
      for (size_t t = 0; t < indices.size(); t += 3) {
        RawTriangle r{};
        r.hasNormals = na != nullptr;
        for (int c = 0; c < 3; ++c) {
          uint32_t v = indices[t + size_t(c)];
          if (v >= pa.count)
            throw Error(what + ": index " + std::to_string(v) + " is out of range (" + std::to_string(pa.count) + " vertices)");
          glm::vec3 p = readVec3(model, pa, v, what);
          if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
            throw Error(what + ": vertex " + std::to_string(v) + " is not finite");
          r.p[c] = glm::vec3(world * glm::vec4(p, 1.0f));
          if (na) r.n[c] = normalMatrix * readVec3(model, *na, v, what);
        }
        out.push_back(r);
      }
    }
  }
  for (int child : node.children) gltfNode(model, child, world, depth + 1, name, out);
}

}  // namespace

Mesh loadGltf(const std::filesystem::path& file, MeshStats* stats) {
  const std::string name = file.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw Error(name + ": no such mesh file");
  tinygltf::TinyGLTF loader;
  tinygltf::Model model;
  std::string err, warn;
  bool binary = file.extension() == ".glb";
  bool ok = binary ? loader.LoadBinaryFromFile(&model, &err, &warn, name) : loader.LoadASCIIFromFile(&model, &err, &warn, name);
  if (!ok || !err.empty()) throw Error(name + ": cannot read glTF: " + (err.empty() ? "unknown error" : err));
  std::vector<RawTriangle> raw;
  // The default scene's node trees (world transforms applied); without scenes, every mesh as is.
  if (!model.scenes.empty()) {
    size_t scene = model.defaultScene >= 0 ? size_t(model.defaultScene) : 0;
    if (scene >= model.scenes.size()) throw Error(name + ": bad default scene");
    for (int n : model.scenes[scene].nodes) gltfNode(model, n, glm::mat4(1.0f), 0, name, raw);
  } else {
    for (size_t m = 0; m < model.meshes.size(); ++m) {
      tinygltf::Node node;
      node.mesh = int(m);
      model.nodes.push_back(node);
      gltfNode(model, int(model.nodes.size() - 1), glm::mat4(1.0f), 0, name, raw);
    }
  }
  return buildMesh(raw, name, stats);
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
