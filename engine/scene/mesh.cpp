#include "scene/mesh.h"

#include <tiny_gltf.h>
#include <tiny_obj_loader.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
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

// Mesh coordinates (after any glTF node transform) must be within this of the origin: beyond it the
// BVH's box areas and surface-area costs overflow float (and a ray tracer has no business there).
constexpr float kMaxCoordinate = 1e15f;

// The lines of an OBJ that tinyobjloader does not number for us: vertex, normal and face records
// in file order (1-based line numbers), with every vertex and normal checked to be 3 finite numbers
// (tinyobjloader reads "nan" or "abc" as 0) that fit a float, and every face to have at most 255
// corners (tinyobjloader counts them in an unsigned char: a larger face would wrap and shift every
// face after it).
struct ObjLines {
  std::vector<size_t> vertex, normal, face;
};

ObjLines scanObj(const std::string& text, const std::string& name) {
  ObjLines lines;
  std::istringstream in(text);
  std::string line;
  for (size_t number = 1; std::getline(in, line); ++number) {
    auto fail = [&](const std::string& what) { return Error(name + ": line " + std::to_string(number) + ": " + what); };
    std::istringstream words(line);
    std::string tag;
    if (!(words >> tag)) continue;
    if (tag == "f") {
      lines.face.push_back(number);
      size_t corners = 0;
      for (std::string word; words >> word && word[0] != '#';) ++corners;
      if (corners > 255) throw fail("a face with " + std::to_string(corners) + " corners (at most 255 are supported)");
    }
    if (tag != "v" && tag != "vn") continue;
    (tag == "v" ? lines.vertex : lines.normal).push_back(number);
    for (int i = 0; i < 3; ++i) {
      std::string word;
      char* end = nullptr;
      if (!(words >> word)) throw fail("'" + tag + "' needs 3 numbers");
      double x = std::strtod(word.c_str(), &end);
      if (*end != '\0') throw fail("'" + word + "' is not a number");
      if (!std::isfinite(x)) throw fail("'" + word + "' is not finite");
      if (!(std::abs(x) <= kMaxCoordinate)) throw fail("'" + word + "' is out of range (at most 1e15 in magnitude)");
    }
  }
  return lines;
}

struct ObjData {
  tinyobj::attrib_t attrib;
  std::vector<tinyobj::shape_t> shapes;
  ObjLines lines;
  std::string text;  // the file, for quoting a face's own index in a message
};

// Corner `k` (0-based) of the face on 1-based line `line`, as written ("-5", "7/1/2").
std::string objCorner(const std::string& text, size_t line, size_t k) {
  std::istringstream in(text);
  std::string s;
  for (size_t n = 1; std::getline(in, s); ++n)
    if (n == line) {
      std::istringstream words(s);
      std::string word;
      words >> word;  // "f"
      for (size_t i = 0; i <= k; ++i)
        if (!(words >> word)) return "";
      return word;
    }
  return "";
}

ObjData readObj(const std::filesystem::path& file, const std::string& name) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw Error(name + ": no such mesh file");
  std::ifstream in(file, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  if (!in) throw Error(name + ": cannot read mesh file");
  ObjData d;
  d.text = ss.str();
  d.lines = scanObj(d.text, name);
  std::vector<tinyobj::material_t> materials;
  std::string warn, err;
  std::istringstream text(d.text);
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
    for (size_t count : shape.mesh.num_face_vertices) {
      const size_t line = face < d.lines.face.size() ? d.lines.face[face] : 0;
      if (first + count > shape.mesh.indices.size())
        throw Error(name + ": line " + std::to_string(line) + ": face corners do not match the file");
      // The index as the file writes it (tinyobjloader has already turned a relative -5 into an
      // absolute one, which would read as nonsense in the message).
      auto outOfRange = [&](const char* what, size_t k, int index, int size, const char* plural) {
        std::string written = std::to_string(index + 1);
        const std::string corner = objCorner(d.text, line, k);  // v, v/t, v//n or v/t/n
        const size_t slash1 = corner.find('/');
        const size_t slash2 = slash1 == std::string::npos ? slash1 : corner.find('/', slash1 + 1);
        if (what[0] == 'v' && !corner.empty()) written = corner.substr(0, slash1);
        if (what[0] == 'n' && slash2 != std::string::npos) written = corner.substr(slash2 + 1);
        return Error(name + ": line " + std::to_string(line) + ": " + what + " index " + written +
                     " is out of range (the file has " + std::to_string(size) + " " + plural + ")");
      };
      std::vector<Corner> poly;
      for (size_t k = 0; k < count; ++k) {
        const tinyobj::index_t& ix = shape.mesh.indices[first + k];
        if (ix.vertex_index < 0 || ix.vertex_index >= positions)
          throw outOfRange("vertex", k, ix.vertex_index, positions, "vertices");
        if (ix.normal_index < -1 || ix.normal_index >= normals)  // -1: no normal given
          throw outOfRange("normal", k, ix.normal_index, normals, "normals");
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

// Element `index` of `list`, or an error naming what refers to it (tinygltf does not check the
// indices one object uses to name another).
template <class T>
const T& element(const std::vector<T>& list, int index, const std::string& what, const char* kind, const char* kinds) {
  if (index < 0 || size_t(index) >= list.size())
    throw Error(what + ": " + kind + " " + std::to_string(index) + " does not exist (the file has " +
                std::to_string(list.size()) + " " + kinds + ")");
  return list[size_t(index)];
}

// A dense accessor's bytes, checked once against its buffer view and buffer, so that reading
// element i < count is in bounds (and a huge count is an error before anything is allocated).
struct AccessorBytes {
  const unsigned char* data = nullptr;
  size_t stride = 0, count = 0;
};

AccessorBytes accessorBytes(const tinygltf::Model& model, const tinygltf::Accessor& acc, size_t elementSize,
                            const std::string& what) {
  const tinygltf::BufferView& view = element(model.bufferViews, acc.bufferView, what, "bufferView", "bufferViews");
  const tinygltf::Buffer& buffer = element(model.buffers, view.buffer, what, "buffer", "buffers");
  if (view.byteOffset > buffer.data.size() || view.byteLength > buffer.data.size() - view.byteOffset)
    throw Error(what + ": bufferView " + std::to_string(acc.bufferView) + " reads past its buffer");
  const size_t stride = view.byteStride ? view.byteStride : elementSize;
  if (stride < elementSize) throw Error(what + ": byteStride " + std::to_string(stride) + " is smaller than an element");
  AccessorBytes r{buffer.data.data() + view.byteOffset, stride, acc.count};
  if (acc.count == 0) return r;
  // byteOffset + (count - 1) * stride + elementSize <= byteLength, without overflow.
  if (acc.byteOffset > view.byteLength || view.byteLength - acc.byteOffset < elementSize ||
      (acc.count - 1) > (view.byteLength - acc.byteOffset - elementSize) / stride)
    throw Error(what + " reads past its buffer (" + std::to_string(acc.count) + " elements)");
  r.data += acc.byteOffset;
  return r;
}

glm::vec3 readVec3(const AccessorBytes& a, size_t i) {
  float v[3];
  std::memcpy(v, a.data + i * a.stride, 12);
  return {v[0], v[1], v[2]};
}

size_t indexSize(const tinygltf::Accessor& acc) {
  return acc.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE    ? 1
         : acc.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? 2
         : acc.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT   ? 4
                                                                        : 0;
}

uint32_t readIndex(const AccessorBytes& a, size_t size, size_t i) {
  uint32_t v = 0;
  std::memcpy(&v, a.data + i * a.stride, size);  // little-endian, as glTF
  return v;
}

bool finite(const glm::mat4& m) {
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r)
      if (!std::isfinite(m[c][r])) return false;
  return true;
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

struct GltfWalk {
  const tinygltf::Model& model;
  const std::string& name;
  std::vector<RawTriangle>& out;
  std::vector<bool> visited;  // glTF node hierarchies are disjoint trees: each node is reached once
};

void gltfPrimitive(GltfWalk& w, const glm::mat4& world, const glm::mat3& normalMatrix, const tinygltf::Primitive& prim,
                   const std::string& what) {
  const tinygltf::Model& model = w.model;
  auto pos = prim.attributes.find("POSITION");
  if (pos == prim.attributes.end()) throw Error(what + ": no POSITION");
  const tinygltf::Accessor& pa = element(model.accessors, pos->second, what + ": POSITION", "accessor", "accessors");
  if (pa.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT || pa.type != TINYGLTF_TYPE_VEC3 || pa.sparse.isSparse ||
      pa.bufferView < 0)
    throw Error(what + ": POSITION must be a dense float VEC3 accessor");
  const AccessorBytes positions = accessorBytes(model, pa, 12, what + ": POSITION");
  std::optional<AccessorBytes> normals;
  if (auto nit = prim.attributes.find("NORMAL"); nit != prim.attributes.end()) {
    const tinygltf::Accessor& na = element(model.accessors, nit->second, what + ": NORMAL", "accessor", "accessors");
    if (na.componentType != TINYGLTF_COMPONENT_TYPE_FLOAT || na.type != TINYGLTF_TYPE_VEC3 || na.count != pa.count ||
        na.sparse.isSparse || na.bufferView < 0)
      throw Error(what + ": NORMAL must be a dense float VEC3 accessor of POSITION's count");
    normals = accessorBytes(model, na, 12, what + ": NORMAL");
  }
  std::vector<uint32_t> indices;
  if (prim.indices >= 0) {
    const tinygltf::Accessor& ia = element(model.accessors, prim.indices, what + ": indices", "accessor", "accessors");
    const size_t size = indexSize(ia);
    if (size == 0 || ia.type != TINYGLTF_TYPE_SCALAR) throw Error(what + ": indices must be unsigned integer scalars");
    if (ia.bufferView < 0 || ia.sparse.isSparse) throw Error(what + ": indices must be dense");
    const AccessorBytes bytes = accessorBytes(model, ia, size, what + ": indices");
    indices.resize(bytes.count);
    for (size_t i = 0; i < bytes.count; ++i) indices[i] = readIndex(bytes, size, i);
  } else {
    indices.resize(positions.count);
    for (size_t i = 0; i < positions.count; ++i) indices[i] = uint32_t(i);
  }
  if (indices.size() % 3) throw Error(what + ": the index count is not a multiple of 3");
  for (size_t t = 0; t < indices.size(); t += 3) {
    RawTriangle r{};
    r.hasNormals = normals.has_value();
    for (int c = 0; c < 3; ++c) {
      uint32_t v = indices[t + size_t(c)];
      if (v >= positions.count)
        throw Error(what + ": index " + std::to_string(v) + " is out of range (" + std::to_string(pa.count) + " vertices)");
      glm::vec3 p = readVec3(positions, v);
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        throw Error(what + ": vertex " + std::to_string(v) + " is not finite");
      r.p[c] = glm::vec3(world * glm::vec4(p, 1.0f));
      if (!(glm::all(glm::lessThanEqual(glm::abs(r.p[c]), glm::vec3(kMaxCoordinate)))))
        throw Error(what + ": vertex " + std::to_string(v) + " is out of range (at most 1e15 in magnitude, after the node transforms)");
      if (normals) r.n[c] = normalMatrix * readVec3(*normals, v);
    }
    w.out.push_back(r);
  }
}

void gltfNode(GltfWalk& w, int index, const glm::mat4& parent, int depth) {
  const tinygltf::Model& model = w.model;
  if (index < 0 || size_t(index) >= model.nodes.size())
    throw Error(w.name + ": node " + std::to_string(index) + " does not exist (the file has " +
                std::to_string(model.nodes.size()) + " nodes)");
  if (w.visited[size_t(index)])
    throw Error(w.name + ": node " + std::to_string(index) +
                " is reached twice (a node has at most one parent, and the hierarchy has no cycles)");
  if (depth > 64) throw Error(w.name + ": node " + std::to_string(index) + " is nested more than 64 deep");
  w.visited[size_t(index)] = true;
  const tinygltf::Node& node = model.nodes[size_t(index)];
  glm::mat4 world = parent * nodeMatrix(node);
  if (!finite(world)) throw Error(w.name + ": node " + std::to_string(index) + ": the transform is not finite");
  glm::mat3 normalMatrix = glm::transpose(glm::inverse(glm::mat3(world)));
  if (node.mesh >= 0) {
    const tinygltf::Mesh& mesh = element(model.meshes, node.mesh, w.name + ": node " + std::to_string(index), "mesh", "meshes");
    for (size_t p = 0; p < mesh.primitives.size(); ++p) {
      const tinygltf::Primitive& prim = mesh.primitives[p];
      if (prim.mode != TINYGLTF_MODE_TRIANGLES && prim.mode != -1) continue;  // points and lines have no surface
      gltfPrimitive(w, world, normalMatrix, prim,
                    w.name + ": meshes[" + std::to_string(node.mesh) + "].primitives[" + std::to_string(p) + "]");
    }
  }
  for (int child : node.children) gltfNode(w, child, world, depth + 1);
}

// Textures are never used: images are not decoded (an undecodable or huge one is no reason to
// refuse the geometry).
bool skipImage(tinygltf::Image*, const int, std::string*, std::string*, int, int, const unsigned char*, int, void*) {
  return true;
}

std::string trimmed(std::string s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  for (char& c : s)
    if (c == '\n') c = ' ';
  return s;
}

}  // namespace

Mesh loadGltf(const std::filesystem::path& file, MeshStats* stats) {
  const std::string name = file.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw Error(name + ": no such mesh file");
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&skipImage, nullptr);
  tinygltf::Model model;
  std::string err, warn;
  std::string ext = file.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return char(std::tolower(c)); });
  bool ok = ext == ".glb" ? loader.LoadBinaryFromFile(&model, &err, &warn, name) : loader.LoadASCIIFromFile(&model, &err, &warn, name);
  if (!ok || !err.empty()) throw Error(name + ": cannot read glTF: " + (err.empty() ? "unknown error" : trimmed(err)));
  std::vector<RawTriangle> raw;
  GltfWalk walk{model, name, raw, std::vector<bool>(model.nodes.size() + model.meshes.size(), false)};
  // The default scene's node trees (world transforms applied); without scenes, every mesh as is.
  if (!model.scenes.empty()) {
    size_t scene = model.defaultScene >= 0 ? size_t(model.defaultScene) : 0;
    if (scene >= model.scenes.size()) throw Error(name + ": bad default scene");
    for (int n : model.scenes[scene].nodes) gltfNode(walk, n, glm::mat4(1.0f), 0);
  } else {
    for (size_t m = 0; m < model.meshes.size(); ++m) {
      tinygltf::Node node;
      node.mesh = int(m);
      model.nodes.push_back(node);
      gltfNode(walk, int(model.nodes.size() - 1), glm::mat4(1.0f), 0);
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
