// glTF 2.0 (.gltf, .glb) through tinygltf: the default scene's triangle primitives in scene space,
// every index checked before it is used, and the cameras and lights its nodes place.
#include "scene/gltf_file.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

#include <glm/gtc/matrix_transform.hpp>
#include <glm/gtc/quaternion.hpp>

#include "base/error.h"
#include "base/strings.h"
#include "scene/mesh_build.h"

namespace prism {
namespace {

using detail::GltfFile;
using detail::kMaxCoordinate;
using detail::RawTriangle;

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

// A vertex attribute of POSITION's count, dense, read as floats: float components, or (where
// glTF allows them) normalized unsigned bytes or shorts, mapped to [0, 1].
struct Attribute {
  AccessorBytes bytes;
  int componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
  int components = 0;
  std::string name;  // "<primitive>: KEY", for messages

  // Element v; the components the attribute lacks keep `fill`'s. Non-finite floats are an error.
  glm::vec4 read(uint32_t v, glm::vec4 fill = glm::vec4(0.0f)) const {
    const unsigned char* p = bytes.data + size_t(v) * bytes.stride;
    for (int c = 0; c < components; ++c) {
      if (componentType == TINYGLTF_COMPONENT_TYPE_FLOAT) {
        std::memcpy(&fill[c], p + 4 * c, 4);
        if (!std::isfinite(fill[c])) throw Error(name + " of vertex " + std::to_string(v) + " is not finite");
      } else if (componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT) {
        uint16_t x;
        std::memcpy(&x, p + 2 * c, 2);
        fill[c] = float(x) / 65535.0f;
      } else {
        fill[c] = float(p[c]) / 255.0f;
      }
    }
    return fill;
  }
};

// The primitive's attribute `key`, if it has one: of one of `types` (TINYGLTF_TYPE_VEC2 ..), float
// or, with `normalizedIntegers`, normalized unsigned byte or short; else an error saying it must be
// `described`.
std::optional<Attribute> attribute(const tinygltf::Model& model, const tinygltf::Primitive& prim, const std::string& key,
                                   size_t count, std::initializer_list<int> types, bool normalizedIntegers,
                                   const std::string& what, const char* described) {
  auto it = prim.attributes.find(key);
  if (it == prim.attributes.end()) return std::nullopt;
  Attribute a;
  a.name = what + ": " + key;
  const tinygltf::Accessor& acc = element(model.accessors, it->second, a.name, "accessor", "accessors");
  const size_t component = acc.componentType == TINYGLTF_COMPONENT_TYPE_FLOAT            ? 4
                           : acc.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT ? 2
                           : acc.componentType == TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE  ? 1
                                                                                         : 0;
  const bool typed = std::find(types.begin(), types.end(), acc.type) != types.end();
  if (component == 0 || !typed || acc.count != count || acc.sparse.isSparse || acc.bufferView < 0 ||
      (component != 4 && !(normalizedIntegers && acc.normalized)))
    throw Error(a.name + " must be " + described);
  a.componentType = acc.componentType;
  a.components = acc.type == TINYGLTF_TYPE_VEC2 ? 2 : acc.type == TINYGLTF_TYPE_VEC3 ? 3 : 4;
  a.bytes = accessorBytes(model, acc, component * size_t(a.components), a.name);
  return a;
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
  GltfFile& file;
  const tinygltf::Model& model;
  const std::string& name;
  std::vector<bool> visited;  // glTF node hierarchies are disjoint trees: each node is reached once
};

// The node's KHR_lights_punctual light, or -1.
int nodeLight(const tinygltf::Node& node) {
  auto it = node.extensions.find("KHR_lights_punctual");
  if (it == node.extensions.end() || !it->second.IsObject() || !it->second.Has("light")) return -1;
  const tinygltf::Value& v = it->second.Get("light");
  return v.IsNumber() ? int(v.GetNumberAsInt()) : -2;
}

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
  const char* kFloat3 = "a dense float VEC3 accessor of POSITION's count";
  const char* kFloat4 = "a dense float VEC4 accessor of POSITION's count";
  const std::optional<Attribute> normals = attribute(model, prim, "NORMAL", pa.count, {TINYGLTF_TYPE_VEC3}, false, what, kFloat3);
  const std::optional<Attribute> tangents = attribute(model, prim, "TANGENT", pa.count, {TINYGLTF_TYPE_VEC4}, false, what, kFloat4);
  // A mirroring transform turns the winding (glTF: the triangles are then clockwise) and the
  // tangent frames' handedness.
  const bool mirrored = glm::determinant(glm::mat3(world)) < 0.0f;
  // TEXCOORD_0 and _1 (VEC2) and COLOR_0 (VEC3 or VEC4, linear; alpha 1 for VEC3): float, or
  // normalized unsigned byte or short (glTF's three kinds).
  const std::optional<Attribute> texCoords[2] = {
      attribute(model, prim, "TEXCOORD_0", pa.count, {TINYGLTF_TYPE_VEC2}, true, what,
                "a dense VEC2 accessor of POSITION's count (float, or normalized unsigned byte or short)"),
      attribute(model, prim, "TEXCOORD_1", pa.count, {TINYGLTF_TYPE_VEC2}, true, what,
                "a dense VEC2 accessor of POSITION's count (float, or normalized unsigned byte or short)")};
  const std::optional<Attribute> colors =
      attribute(model, prim, "COLOR_0", pa.count, {TINYGLTF_TYPE_VEC3, TINYGLTF_TYPE_VEC4}, true, what,
                "a dense VEC3 or VEC4 accessor of POSITION's count (float, or normalized unsigned byte or short)");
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
    r.hasTangents = tangents.has_value();
    for (int c = 0; c < 3; ++c) {
      uint32_t v = indices[t + size_t(mirrored && c ? 3 - c : c)];
      if (v >= positions.count)
        throw Error(what + ": index " + std::to_string(v) + " is out of range (" + std::to_string(pa.count) + " vertices)");
      glm::vec3 p = readVec3(positions, v);
      if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.z))
        throw Error(what + ": vertex " + std::to_string(v) + " is not finite");
      r.p[c] = glm::vec3(world * glm::vec4(p, 1.0f));
      if (!(glm::all(glm::lessThanEqual(glm::abs(r.p[c]), glm::vec3(kMaxCoordinate)))))
        throw Error(what + ": vertex " + std::to_string(v) + " is out of range (at most 1e15 in magnitude, after the node transforms)");
      if (normals) r.n[c] = normalMatrix * glm::vec3(normals->read(v));
      if (tangents) {
        const glm::vec4 q = tangents->read(v);
        r.t[c] = glm::vec4(glm::mat3(world) * glm::vec3(q), (q.w < 0.0f) != mirrored ? -1.0f : 1.0f);
      }
      if (colors) r.color[c] = glm::clamp(colors->read(v, glm::vec4(1.0f)), 0.0f, 1.0f);
      if (texCoords[0]) r.uv[c] = glm::vec4(glm::vec2(texCoords[0]->read(v)), r.uv[c].z, r.uv[c].w);
      if (texCoords[1]) r.uv[c] = glm::vec4(r.uv[c].x, r.uv[c].y, glm::vec2(texCoords[1]->read(v)));
    }
    w.file.triangles.push_back(r);
    w.file.triangleMaterial.push_back(prim.material);
    w.file.triangleColored.push_back(colors.has_value());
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
      const std::string what = w.name + ": meshes[" + std::to_string(node.mesh) + "].primitives[" + std::to_string(p) + "]";
      if (prim.material >= 0) element(model.materials, prim.material, what, "material", "materials");
      gltfPrimitive(w, world, normalMatrix, prim, what);
      uint32_t sets = 0;
      for (uint32_t set = 0; set < 2; ++set) sets |= prim.attributes.count("TEXCOORD_" + std::to_string(set)) ? 1u << set : 0u;
      w.file.primitives.push_back({prim.material, sets, prim.attributes.count("COLOR_0") > 0, what});
    }
  }
  const std::string here = w.name + ": nodes[" + std::to_string(index) + "]";
  if (node.camera >= 0) {
    element(model.cameras, node.camera, here, "camera", "cameras");
    w.file.cameras.push_back({node.camera, index, world});
  }
  if (const int light = nodeLight(node); light != -1) {
    element(model.lights, light, here + ": KHR_lights_punctual", "light", "lights");
    w.file.lights.push_back({light, index, world});
  }
  for (int child : node.children) gltfNode(w, child, world, depth + 1);
}

// Images are not decoded here: their bytes are kept as they are (a scene's textures are decoded
// when it is uploaded; for a mesh object an undecodable or huge image is no reason to refuse the
// geometry).
bool keepImageBytes(tinygltf::Image* image, const int, std::string*, std::string*, int, int, const unsigned char* bytes,
                    int size, void*) {
  image->image.assign(bytes, bytes + std::max(size, 0));
  image->width = image->height = image->component = 0;
  return true;
}

// tinygltf's file access for a glTF's external buffers and images, but for regular files only and
// within a size a buffer can have: its own ReadWholeFile opens a directory (a URI that decodes to
// the glTF's own folder) and sizes it as 2^63 bytes (found by fuzz_mesh).
bool regularFileExists(const std::string& path, void*) {
  std::error_code ec;
  return std::filesystem::is_regular_file(path, ec);
}

bool readRegularFile(std::vector<unsigned char>* out, std::string* err, const std::string& path, void*) {
  std::error_code ec;
  const bool regular = std::filesystem::is_regular_file(path, ec);
  const uintmax_t size = regular ? std::filesystem::file_size(path, ec) : 0;
  constexpr uintmax_t kLargest = uintmax_t(1) << 31;  // (tinygltf counts a buffer's bytes in int)
  auto fail = [&](const std::string& why) {
    if (err) *err += "file '" + path + "' " + why + "\n";
    return false;
  };
  if (!regular || ec) return fail("is not a regular file");
  if (size == 0) return fail("is empty");  // (as tinygltf's own: its callers index the first byte)
  if (size > kLargest) return fail("is larger than 2 GiB");
  std::ifstream in(path, std::ios::binary);
  out->resize(size_t(size));
  if (!in || !in.read(reinterpret_cast<char*>(out->data()), std::streamsize(size))) return fail("cannot be read");
  return true;
}

// tinygltf's messages as one line.
std::string trimmed(std::string s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.pop_back();
  for (char& c : s)
    if (c == '\n') c = ' ';
  return s;
}

}  // namespace

namespace detail {

GltfFile readGltfFile(const std::filesystem::path& file) {
  GltfFile out;
  out.name = file.string();
  const std::string& name = out.name;
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw Error(name + ": no such glTF file");
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&keepImageBytes, nullptr);
  loader.SetFsCallbacks({&regularFileExists, &tinygltf::ExpandFilePath, &readRegularFile, &tinygltf::WriteWholeFile, nullptr});
  tinygltf::Model& model = out.model;
  std::string err, warn;
  const std::string ext = lowerExtension(file);
  bool ok = ext == ".glb" ? loader.LoadBinaryFromFile(&model, &err, &warn, name) : loader.LoadASCIIFromFile(&model, &err, &warn, name);
  if (!ok || !err.empty()) throw Error(name + ": cannot read glTF: " + (err.empty() ? "unknown error" : trimmed(err)));
  GltfWalk walk{out, model, name, std::vector<bool>(model.nodes.size() + model.meshes.size(), false)};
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
      walk.visited.push_back(false);
      gltfNode(walk, int(model.nodes.size() - 1), glm::mat4(1.0f), 0);
    }
  }
  return out;
}

}  // namespace detail

Mesh loadGltf(const std::filesystem::path& file, MeshStats* stats) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) throw Error(file.string() + ": no such mesh file");
  const GltfFile f = detail::readGltfFile(file);
  return detail::buildMesh(f.triangles, f.name, stats, {.flatNormals = true});
}

}  // namespace prism
