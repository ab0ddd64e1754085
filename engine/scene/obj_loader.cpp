// Wavefront OBJ through tinyobjloader, with the checks it does not make itself.
#include <tiny_obj_loader.h>

#include <algorithm>
#include <array>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>

#include "base/error.h"
#include "scene/mesh_build.h"

namespace prism {
namespace {

using detail::kMaxCoordinate;
using detail::RawTriangle;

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
  return detail::buildMesh(raw, name, stats);
}

}  // namespace prism
