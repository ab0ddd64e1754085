// Boxes, planes and meshes in scene files (fields, transforms, animation, errors), OBJ loading
// (bad files, degenerate triangles, smooth normals) and the BVH against brute force.
#include <gtest/gtest.h>

#include <chrono>
#include <fstream>
#include <iostream>
#include <random>
#include <set>
#include <sstream>

#include <unistd.h>

#include "io/paths.h"
#include "scene/bvh.h"
#include "frame/renderer.h"
#include "scene/scene.h"
#include "vk/check.h"

namespace {

const std::filesystem::path kMeshes = std::filesystem::path(PRISM_TEST_DATA) / ".." / ".." / "assets" / "meshes";

// A scratch directory for small OBJ files, removed with the fixture.
class GeometryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // Unique per process and test: other build trees may run these tests at the same time.
    dir_ = std::filesystem::temp_directory_path() / ("prism_geometry_" + std::to_string(::getpid()) + "_" +
                                                     ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::filesystem::path write(const std::string& name, const std::string& text) const {
    std::ofstream(dir_ / name, std::ios::binary) << text;
    return dir_ / name;
  }
  prism::Scene parse(const std::string& objects) const {
    return prism::parseScene(
        R"({"environment": {"color": [0, 0, 0]}, "materials": {"m": {}}, "objects": [)" + objects + "]}", "test.json",
        dir_);
  }
  // Parsing must fail with a message naming the file and containing every fragment.
  void expectError(const std::string& objects, std::initializer_list<const char*> fragments) const {
    try {
      parse(objects);
      ADD_FAILURE() << "parsed without error: " << objects;
    } catch (const prism::Error& e) {
      std::string msg = e.what();
      EXPECT_EQ(msg.rfind("test.json: ", 0), 0u) << msg;
      for (const char* f : fragments) EXPECT_NE(msg.find(f), std::string::npos) << "'" << f << "' not in: " << msg;
    }
  }
  void expectObjError(const std::filesystem::path& file, std::initializer_list<const char*> fragments) const {
    try {
      prism::loadObj(file);
      ADD_FAILURE() << "loaded without error: " << file;
    } catch (const prism::Error& e) {
      std::string msg = e.what();
      EXPECT_EQ(msg.rfind(file.string() + ": ", 0), 0u) << msg;
      for (const char* f : fragments) EXPECT_NE(msg.find(f), std::string::npos) << "'" << f << "' not in: " << msg;
    }
  }

  std::filesystem::path dir_;
};

const char* kTriangleObj = "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n";

glm::vec3 apply(const glm::mat4& m, glm::vec3 p) { return glm::vec3(m * glm::vec4(p, 1.0f)); }

void expectNear(glm::vec3 a, glm::vec3 b, float tol = 1e-5f) {
  for (int i = 0; i < 3; ++i)
    EXPECT_NEAR(a[i], b[i], tol) << "component " << i << " of (" << a.x << ", " << a.y << ", " << a.z << ")";
}

}  // namespace

TEST_F(GeometryTest, EveryObjectTypeParses) {
  write("tri.obj", kTriangleObj);
  prism::Scene s = parse(R"(
    {"type": "box", "position": [1, 2, 3], "halfExtents": [0.5, 1, 2], "rotation": [0, 90, 0], "scale": 2, "material": "m"},
    {"type": "plane", "center": [0, -1, 0], "normal": [0, 0, 2], "size": [4, 6], "material": "m"},
    {"type": "mesh", "file": "tri.obj", "scale": [1, 2, 3], "material": "m", "hero": true},
    {"type": "sphere", "radius": 0.5, "scale": [2, 2, 2], "material": "m"},
    {"type": "mesh", "file": "./tri.obj", "material": "m"})");
  ASSERT_EQ(s.objects.size(), 5u);
  const auto& box = s.objects[0];
  EXPECT_EQ(box.type, prism::Object::Type::Box);
  EXPECT_EQ(box.center, glm::vec3(1, 2, 3));
  EXPECT_EQ(box.halfExtents, glm::vec3(0.5f, 1, 2));
  EXPECT_EQ(box.rotation, glm::vec3(0, 90, 0));
  EXPECT_EQ(box.scale, glm::vec3(2));
  const auto& plane = s.objects[1];
  EXPECT_EQ(plane.type, prism::Object::Type::Plane);
  EXPECT_EQ(plane.normal, glm::vec3(0, 0, 1));  // normalized
  EXPECT_EQ(plane.size, glm::vec2(4, 6));
  const auto& mesh = s.objects[2];
  EXPECT_EQ(mesh.type, prism::Object::Type::Mesh);
  EXPECT_EQ(mesh.file, dir_ / "tri.obj");  // relative to the scene, not the cwd
  EXPECT_EQ(mesh.scale, glm::vec3(1, 2, 3));
  EXPECT_EQ(mesh.geometry.triangleCount, 1u);
  EXPECT_EQ(s.objects[4].geometry.firstTriangle, mesh.geometry.firstTriangle) << "one file is loaded once";
  EXPECT_EQ(prism::probePosition(s, 0.0), glm::vec3(0));
  // Geometry: the box (12), the square (4: two-sided), the triangle, the UV sphere at each of its
  // tessellations (the finest its object's own) and its outline's octagon (6).
  EXPECT_EQ(box.geometry.triangleCount, 12u);
  EXPECT_EQ(plane.geometry.triangleCount, 4u);
  uint32_t total = 0;
  std::set<uint32_t> firsts;
  for (const auto& o : s.objects)
    if (firsts.insert(o.geometry.firstTriangle).second) total += o.geometry.triangleCount;
  ASSERT_EQ(s.geometry.sphereLods.size(), size_t(PRISM_SPHERE_LODS));
  for (size_t k = 1; k < s.geometry.sphereLods.size(); ++k) total += s.geometry.sphereLods[k].range.triangleCount;
  EXPECT_EQ(s.geometry.sphereSilhouette.triangleCount, 6u);
  total += s.geometry.sphereSilhouette.triangleCount;
  EXPECT_EQ(total, s.geometry.triangles.size());
  EXPECT_EQ(s.geometry.nodes.size(), 1u) << "the one-triangle mesh has a one-leaf BVH; analytic shapes none";
}

TEST_F(GeometryTest, NewFieldErrorsNameTheField) {
  expectError(R"({"type": "box", "halfExtents": [1, 0, 1], "material": "m"})",
              {"objects[0].halfExtents", "out of range"});
  expectError(R"({"type": "box", "halfExtents": 1, "material": "m"})",
              {"objects[0].halfExtents: must be an array of 3 numbers"});
  expectError(R"({"type": "plane", "size": [1, 2, 3], "material": "m"})",
              {"objects[0].size: must be an array of 2 numbers"});
  expectError(R"({"type": "plane", "size": [1, -2], "material": "m"})", {"objects[0].size", "out of range"});
  expectError(R"({"type": "plane", "normal": [0, 0, 0], "material": "m"})", {"objects[0].normal", "zero vector"});
  expectError(R"({"type": "box", "scale": "big", "material": "m"})",
              {"objects[0].scale: must be a number or an array of 3 numbers"});
  expectError(R"({"type": "box", "scale": 0, "material": "m"})", {"objects[0].scale", "out of range"});
  expectError(R"({"type": "box", "rotation": [0, 90], "material": "m"})",
              {"objects[0].rotation: must be an array of 3 numbers"});
  expectError(R"({"type": "sphere", "scale": [1, 2, 1], "material": "m"})", {"objects[0].scale", "must be uniform"});
  expectError(R"({"type": "box", "center": [0, 0, 0], "position": [0, 0, 0], "material": "m"})",
              {"objects[0]", "'center' or 'position', not both"});
  expectError(R"({"type": "box", "radius": 1, "material": "m"})", {"objects[0].radius: unknown field"});
  expectError(R"({"type": "sphere", "halfExtents": [1, 1, 1], "material": "m"})",
              {"objects[0].halfExtents: unknown field"});
  expectError(R"({"type": "plane", "file": "x.obj", "material": "m"})", {"objects[0].file: unknown field"});
  expectError(R"({"type": "mesh", "material": "m"})", {"objects[0].file: is required"});
  expectError(R"({"type": "mesh", "file": 3, "material": "m"})", {"objects[0].file: must be a string"});
  expectError(R"({"type": "mesh", "file": "missing.obj", "material": "m"})",
              {"objects[0].file", "missing.obj", "does not exist"});
  expectError(R"({"type": "cone", "material": "m"})",
              {"objects[0].type: unknown object type 'cone' (known: box, mesh, plane, sphere, torus)"});
}

TEST_F(GeometryTest, AnimationErrorsNameTheField) {
  auto box = [](const std::string& animation) {
    return R"({"type": "box", "material": "m", "animation": )" + animation + "}";
  };
  expectError(box(R"({"spin": {"period": 0}})"), {"objects[0].animation.spin.period: must not be zero"});
  expectError(box(R"({"spin": {"axis": [0, 0, 0]}})"), {"objects[0].animation.spin.axis", "zero vector"});
  expectError(box(R"({"spin": {"speed": 1}})"), {"objects[0].animation.spin.speed: unknown field"});
  expectError(box(R"({"keyframes": []})"), {"objects[0].animation.keyframes: must be a non-empty array"});
  expectError(box(R"({"keyframes": {"time": 0}})"), {"objects[0].animation.keyframes: must be a non-empty array"});
  expectError(box(R"({"keyframes": [3]})"), {"objects[0].animation.keyframes[0]: must be an object"});
  expectError(box(R"({"keyframes": [{"position": [0, 0, 0]}]})"),
              {"objects[0].animation.keyframes[0].time: is required"});
  expectError(box(R"({"keyframes": [{"time": 0}]})"), {"objects[0].animation.keyframes[0].position: is required"});
  expectError(box(R"({"keyframes": [{"time": "0", "position": [0, 0, 0]}]})"),
              {"objects[0].animation.keyframes[0].time: must be a number"});
  expectError(box(R"({"keyframes": [{"time": 0, "position": [0, 0, 0], "ease": 1}]})"),
              {"objects[0].animation.keyframes[0].ease: unknown field"});
  expectError(box(R"({"keyframes": [{"time": 0, "position": [0, 0, 0]}, {"time": 2, "position": [1, 0, 0]},
                                    {"time": 2, "position": [2, 0, 0]}]})"),
              {"objects[0].animation.keyframes[2].time: must be greater than the previous keyframe's time (2)"});
  expectError(R"({"type": "box", "center": [1, 0, 0], "material": "m",
                  "animation": {"keyframes": [{"time": 0, "position": [0, 0, 0]}]}})",
              {"objects[0].center: must not be given with animation.keyframes"});
}

TEST_F(GeometryTest, KeyframesInterpolateLinearlyAndClamp) {
  prism::Scene s = parse(R"({"type": "box", "material": "m", "animation": {"keyframes": [
      {"time": 1, "position": [0, 0, 0]}, {"time": 3, "position": [4, 2, 0]}, {"time": 4, "position": [4, 2, -8]}]}})");
  const prism::Object& o = s.objects[0];
  expectNear(prism::objectCenter(o, -5.0), glm::vec3(0, 0, 0));  // clamped before the first
  expectNear(prism::objectCenter(o, 1.0), glm::vec3(0, 0, 0));
  expectNear(prism::objectCenter(o, 1.5), glm::vec3(1, 0.5f, 0));
  expectNear(prism::objectCenter(o, 3.0), glm::vec3(4, 2, 0));
  expectNear(prism::objectCenter(o, 3.25), glm::vec3(4, 2, -2));
  expectNear(prism::objectCenter(o, 100.0), glm::vec3(4, 2, -8));  // clamped after the last
  expectNear(apply(prism::objectTransform(o, 1.5), glm::vec3(0)), glm::vec3(1, 0.5f, 0));
  // A single keyframe holds still.
  prism::Scene one =
      parse(R"({"type": "box", "material": "m", "animation": {"keyframes": [{"time": 2, "position": [1, 2, 3]}]}})");
  expectNear(prism::objectCenter(one.objects[0], 0.0), glm::vec3(1, 2, 3));
  expectNear(prism::objectCenter(one.objects[0], 9.0), glm::vec3(1, 2, 3));
}

TEST_F(GeometryTest, SpinTurnsAboutTheObjectsOwnCenter) {
  prism::Scene s = parse(R"({"type": "box", "center": [5, 1, 0], "halfExtents": [1, 0.5, 0.5], "material": "m",
                             "animation": {"spin": {"axis": [0, 2, 0], "period": 4}}})");
  const prism::Object& o = s.objects[0];
  for (double t : {0.0, 1.0, 2.5}) expectNear(apply(prism::objectTransform(o, t), glm::vec3(0)), glm::vec3(5, 1, 0));
  expectNear(apply(prism::objectTransform(o, 0.0), glm::vec3(1, 0, 0)), glm::vec3(6, 1, 0));
  expectNear(apply(prism::objectTransform(o, 1.0), glm::vec3(1, 0, 0)),
             glm::vec3(5, 1, -1));  // +X to -Z in a quarter turn
  expectNear(apply(prism::objectTransform(o, 2.0), glm::vec3(1, 0, 0)), glm::vec3(4, 1, 0));
  expectNear(apply(prism::objectTransform(o, 4.0), glm::vec3(1, 0, 0)), glm::vec3(6, 1, 0));
  // Negative periods turn the other way.
  prism::Scene back = parse(R"({"type": "box", "halfExtents": [1, 1, 1], "material": "m",
                                "animation": {"spin": {"period": -4}}})");
  expectNear(apply(prism::objectTransform(back.objects[0], 1.0), glm::vec3(1, 0, 0)), glm::vec3(0, 0, 1));
}

TEST_F(GeometryTest, TransformIsTranslateRotateScaleShape) {
  // Euler degrees about X, then Y, then Z: [90, 90, 0] takes +Y to +Z (about X), then to +X (about Y).
  prism::Scene s = parse(R"({"type": "box", "center": [1, 2, 3], "halfExtents": [1, 2, 3], "rotation": [90, 90, 0],
                             "scale": [2, 1, 1], "material": "m"},
                            {"type": "plane", "normal": [0, 0, 1], "size": [4, 2], "material": "m"},
                            {"type": "sphere", "center": [0, 1, 0], "radius": 0.5, "scale": 3, "material": "m"})");
  // The cube's corner axes: half extents (1, 2, 3) times scale (2, 1, 1) = (2, 2, 3), then rotated.
  const glm::mat4 box = prism::objectTransform(s.objects[0], 0.0);
  const glm::vec3 c(1, 2, 3);
  expectNear(apply(box, glm::vec3(1, 0, 0)) - c, glm::vec3(0, 0, -2));  // X: about X stays, about Y to -Z
  expectNear(apply(box, glm::vec3(0, 1, 0)) - c, glm::vec3(2, 0, 0));   // Y: about X to +Z, about Y to +X
  expectNear(apply(box, glm::vec3(0, 0, 1)) - c, glm::vec3(0, -3, 0));  // Z: about X to -Y, about Y stays
  // The plane's +Y turns to its normal; its size spans the other two axes.
  const glm::mat4 plane = prism::objectTransform(s.objects[1], 0.0);
  expectNear(glm::normalize(glm::vec3(plane * glm::vec4(0, 1, 0, 0))), glm::vec3(0, 0, 1));
  EXPECT_NEAR(glm::length(glm::vec3(plane * glm::vec4(1, 0, 0, 0))), 2.0f, 1e-6f);
  EXPECT_NEAR(glm::length(glm::vec3(plane * glm::vec4(0, 0, 1, 0))), 1.0f, 1e-6f);
  // The sphere: unit sphere -> radius 0.5 -> scale 3.
  const glm::mat4 sphere = prism::objectTransform(s.objects[2], 0.0);
  EXPECT_NEAR(glm::length(apply(sphere, glm::vec3(0, 0, 1)) - glm::vec3(0, 1, 0)), 1.5f, 1e-6f);
}

TEST_F(GeometryTest, BadObjFilesNameTheFileAndLine) {
  expectObjError(dir_ / "missing.obj", {"no such mesh file"});
  expectObjError(write("garbage.obj", std::string("\x7f"
                                                  "ELF\x01\x02\x03 binary\n\xff\xfe junk\nhello world\n",
                                                  34)),
                 {"no triangles"});
  expectObjError(write("empty.obj", ""), {"no triangles"});
  expectObjError(write("nan.obj", "v 0 0 0\nv nan 0 0\nv 0 1 0\nf 1 2 3\n"), {"line 2", "'nan' is not finite"});
  expectObjError(write("inf.obj", "v 0 0 0\nv 1 0 0\nv 0 1e999 0\nf 1 2 3\n"), {"line 3", "not finite"});
  expectObjError(write("word.obj", "v 0 0 0\nv 1 zero 0\nv 0 1 0\nf 1 2 3\n"), {"line 2", "'zero' is not a number"});
  expectObjError(write("short.obj", "v 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"), {"line 1", "needs 3 numbers"});
  expectObjError(write("badnormal.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 inf 1\nf 1//1 2//1 3//1\n"),
                 {"line 4", "not finite"});
  expectObjError(write("range.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n# a comment\nf 1 2 3\n\nf 1 2 7\n"),
                 {"line 7", "vertex index 7 is out of range (the file has 3 vertices)"});
  expectObjError(write("negative.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf -1 -2 -9\n"), {"line 4", "out of range"});
  expectObjError(write("nrange.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nf 1//1 2//1 3//2\n"),
                 {"line 5", "normal index 2 is out of range"});
  expectObjError(write("zero.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n"), {"line 4"});  // tinyobjloader's own message
  expectObjError(write("flat.obj", "v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\nf 1 1 2\n"),
                 {"no triangles", "all 2 are degenerate"});
}

TEST_F(GeometryTest, ObjErrorsInASceneNameTheSceneFieldAndFile) {
  write("bad.obj", "v 0 0 0\nv 1 0 0\nf 1 2 3\n");
  expectError(R"({"type": "mesh", "file": "bad.obj", "material": "m"})",
              {"objects[0].file: ", "bad.obj: line 3: vertex index 3 is out of range"});
}

TEST_F(GeometryTest, DegenerateTrianglesAreDroppedAndPolygonsFanned) {
  prism::MeshStats stats;
  prism::Mesh m = prism::loadObj(write("mixed.obj",
                                       "v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nv 2 0 0\n"
                                       "f 1 2 3 4\n"  // a quad: two triangles
                                       "f 1 2 5\n"    // collinear
                                       "f 3 3 4\n"),  // a repeated corner
                                 &stats);
  EXPECT_EQ(stats.degenerateDropped, 2u);
  EXPECT_EQ(m.triangleCount(), 2u);
  EXPECT_TRUE(stats.normalsComputed);
  for (const auto& v : m.vertices) expectNear(glm::vec3(v.normal), glm::vec3(0, 0, 1));
}

TEST_F(GeometryTest, FileNormalsAreKept) {
  prism::MeshStats stats;
  prism::Mesh m =
      prism::loadObj(write("n.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 2\nvn 1 0 0\nf 1//1 2//1 3//2\n"), &stats);
  EXPECT_FALSE(stats.normalsComputed);
  ASSERT_EQ(m.vertices.size(), 3u);
  expectNear(glm::vec3(m.vertices[0].normal), glm::vec3(0, 0, 1));  // normalized
  expectNear(glm::vec3(m.vertices[2].normal), glm::vec3(1, 0, 0));
}

TEST_F(GeometryTest, SmoothNormalsWeldUnweldedPositions) {
  // A UV sphere written with three fresh vertices per triangle (fully unwelded, like the teapot's
  // patches): welded again, the area-weighted normals are close to radial.
  prism::Mesh sphere = prism::makeUvSphere(24, 12);
  std::ostringstream obj;
  obj << std::fixed;
  obj.precision(6);  // the seam and pole copies print identically
  for (uint32_t i : sphere.indices)
    obj << "v " << sphere.vertices[i].position.x << " " << sphere.vertices[i].position.y << " "
        << sphere.vertices[i].position.z << "\n";
  for (uint32_t t = 0; t < sphere.triangleCount(); ++t)
    obj << "f " << 3 * t + 1 << " " << 3 * t + 2 << " " << 3 * t + 3 << "\n";
  prism::MeshStats stats;
  prism::Mesh m = prism::loadObj(write("sphere.obj", obj.str()), &stats);
  EXPECT_TRUE(stats.normalsComputed);
  EXPECT_EQ(m.triangleCount(), sphere.triangleCount());
  EXPECT_EQ(m.vertices.size(), size_t(24 * 11 + 2)) << "one vertex per distinct position";
  for (const auto& v : m.vertices) {
    EXPECT_NEAR(glm::length(glm::vec3(v.normal)), 1.0f, 1e-5f);
    EXPECT_GT(glm::dot(glm::vec3(v.normal), glm::normalize(glm::vec3(v.position))), 0.995f);
  }
}

TEST_F(GeometryTest, TeapotIsWeldedWithSmoothNormals) {
  prism::MeshStats stats;
  prism::Mesh m = prism::loadObj(kMeshes / "teapot.obj", &stats);
  EXPECT_TRUE(stats.normalsComputed);
  EXPECT_LT(m.vertices.size(), 3644u) << "seams welded";
  EXPECT_EQ(m.triangleCount() + stats.degenerateDropped, 6320u);
  // Smooth: each corner's normal leans the way of its face.
  size_t against = 0;
  for (size_t k = 0; k < m.indices.size(); k += 3) {
    glm::vec3 a(m.vertices[m.indices[k]].position), b(m.vertices[m.indices[k + 1]].position),
        c(m.vertices[m.indices[k + 2]].position);
    glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
    for (int i = 0; i < 3; ++i) against += glm::dot(glm::vec3(m.vertices[m.indices[k + i]].normal), n) < 0.0f;
  }
  EXPECT_LT(against, m.indices.size() / 100);
}

namespace {

struct Bounds {
  glm::vec3 lo{1e30f}, hi{-1e30f};
};
Bounds meshBounds(const prism::Mesh& m) {
  Bounds b;
  for (const auto& v : m.vertices)
    b.lo = glm::min(b.lo, glm::vec3(v.position)), b.hi = glm::max(b.hi, glm::vec3(v.position));
  return b;
}

// Every triangle is in exactly one leaf, inside the bounds of the leaf and of all its ancestors.
void checkStructure(const std::vector<prism::gpu::GpuBvhNode>& nodes, const prism::Mesh& mesh) {
  std::vector<int> seen(mesh.triangleCount(), 0);
  std::vector<std::pair<uint32_t, std::vector<uint32_t>>> stack{{0u, {}}};
  while (!stack.empty()) {
    auto [node, ancestors] = stack.back();
    stack.pop_back();
    ancestors.push_back(node);
    const auto& n = nodes[node];
    if (n.info.y == 0) {
      ASSERT_LT(n.info.x + 1, nodes.size());
      stack.push_back({n.info.x, ancestors});
      stack.push_back({n.info.x + 1, ancestors});
      continue;
    }
    for (uint32_t t = n.info.x; t < n.info.x + n.info.y; ++t) {
      ASSERT_LT(t, seen.size());
      ++seen[t];
      for (int k = 0; k < 3; ++k) {
        glm::vec3 p(mesh.vertices[mesh.indices[3 * t + k]].position);
        for (uint32_t a : ancestors)
          ASSERT_TRUE(glm::all(glm::lessThanEqual(glm::vec3(nodes[a].boundsMin), p)) &&
                      glm::all(glm::lessThanEqual(p, glm::vec3(nodes[a].boundsMax))))
              << "triangle " << t << " outside node " << a;
      }
    }
  }
  for (size_t t = 0; t < seen.size(); ++t) ASSERT_EQ(seen[t], 1) << "triangle " << t;
}

// Rays from outside towards points in the bounds, from inside in any direction, and from outside
// in any direction: the BVH's nearest hit is exactly brute force's.
void checkAgainstBruteForce(const std::vector<prism::gpu::GpuBvhNode>& nodes, const prism::Mesh& mesh, int rays) {
  Bounds b = meshBounds(mesh);
  glm::vec3 center = 0.5f * (b.lo + b.hi), half = 0.5f * (b.hi - b.lo);
  float radius = 2.0f * glm::length(half);
  std::mt19937 rng(1234);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  auto inBox = [&] { return center + half * glm::vec3(u(rng), u(rng), u(rng)); };
  auto direction = [&] {
    glm::vec3 d;
    do d = glm::vec3(u(rng), u(rng), u(rng));
    while (glm::dot(d, d) > 1.0f || glm::dot(d, d) < 1e-4f);
    return glm::normalize(d);
  };
  int hits = 0;
  for (int i = 0; i < rays; ++i) {
    glm::vec3 o, d;
    switch (i % 3) {
      case 0:
        o = center + radius * direction(), d = glm::normalize(inBox() - o);
        break;
      case 1:
        o = inBox(), d = direction();
        break;
      default:
        o = center + radius * direction(), d = direction();
        break;
    }
    if (i % 7 == 0) d *= 3.5f;  // scaled object-space rays: t in units of |d|
    auto fast = prism::traceBvh(nodes, mesh, o, d);
    auto slow = prism::traceTriangles(mesh, o, d);
    ASSERT_EQ(fast.has_value(), slow.has_value()) << "ray " << i;
    if (!slow) continue;
    ++hits;
    ASSERT_EQ(fast->t, slow->t) << "ray " << i;
    if (fast->triangle != slow->triangle) continue;  // a tie on a shared edge
    EXPECT_EQ(fast->u, slow->u);
  }
  EXPECT_GT(hits, rays / 4);  // a third aim at the mesh; of the rest, many miss
}

void checkMeshBvh(const std::filesystem::path& file, int rays) {
  prism::Mesh mesh = prism::loadObj(file);
  const uint32_t triangles = mesh.triangleCount();
  auto t0 = std::chrono::steady_clock::now();
  std::vector<prism::gpu::GpuBvhNode> nodes = prism::buildBvh(mesh);
  double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  prism::BvhStats st = prism::bvhStats(nodes);
  std::cout << file.filename().string() << ": " << triangles << " triangles, BVH " << st.nodes << " nodes, "
            << st.leaves << " leaves, depth " << st.depth << ", largest leaf " << st.maxLeafSize << ", built in " << ms
            << " ms\n";
  EXPECT_EQ(mesh.triangleCount(), triangles);
  EXPECT_LT(st.depth, uint32_t(PRISM_BVH_STACK));
  EXPECT_EQ(st.nodes, 2 * st.leaves - 1);
  EXPECT_LE(st.maxLeafSize, 8u);
  checkStructure(nodes, mesh);
  checkAgainstBruteForce(nodes, mesh, rays);
}

}  // namespace

TEST(Bvh, SpotMatchesBruteForce) { checkMeshBvh(kMeshes / "spot" / "spot_triangulated.obj", 3000); }
TEST(Bvh, TeapotMatchesBruteForce) { checkMeshBvh(kMeshes / "teapot.obj", 3000); }

TEST(Bvh, SingleTriangleAndDuplicates) {
  // One triangle: a single leaf. Many identical triangles (coincident centroids): split by count.
  prism::Mesh one;
  one.vertices = {{glm::vec4(0, 0, 0, 1), glm::vec4(0, 0, 1, 0)},
                  {glm::vec4(1, 0, 0, 1), glm::vec4(0, 0, 1, 0)},
                  {glm::vec4(0, 1, 0, 1), glm::vec4(0, 0, 1, 0)}};
  one.indices = {0, 1, 2};
  prism::Mesh many = one;
  for (int i = 0; i < 99; ++i) many.indices.insert(many.indices.end(), {0, 1, 2});
  auto single = prism::buildBvh(one);
  ASSERT_EQ(single.size(), 1u);
  EXPECT_EQ(single[0].info.y, 1u);
  auto dup = prism::buildBvh(many);
  EXPECT_LE(prism::bvhStats(dup).maxLeafSize, 8u);
  auto hit = prism::traceBvh(dup, many, glm::vec3(0.25f, 0.25f, 2.0f), glm::vec3(0, 0, -1));
  ASSERT_TRUE(hit);
  EXPECT_FLOAT_EQ(hit->t, 2.0f);
  EXPECT_FALSE(prism::traceBvh(dup, many, glm::vec3(0.75f, 0.75f, 2.0f), glm::vec3(0, 0, -1)));
}

TEST(Mesh, BoxAndQuadAreOutwardWoundWithTheirFaceNormals) {
  auto check = [](const prism::Mesh& m) {
    double volume = 0.0;  // divergence theorem: 8 for the closed cube only if every face faces out
    for (size_t k = 0; k < m.indices.size(); k += 3) {
      glm::vec3 a(m.vertices[m.indices[k]].position), b(m.vertices[m.indices[k + 1]].position),
          c(m.vertices[m.indices[k + 2]].position);
      glm::vec3 n = glm::normalize(glm::cross(b - a, c - a));
      for (int i = 0; i < 3; ++i) expectNear(glm::vec3(m.vertices[m.indices[k + i]].normal), n);
      volume += glm::dot(a, glm::cross(b, c)) / 6.0;
    }
    return volume;
  };
  prism::Mesh box = prism::makeBox();
  EXPECT_EQ(box.vertices.size(), 24u);
  EXPECT_EQ(box.triangleCount(), 12u);
  EXPECT_NEAR(check(box), 8.0, 1e-9);
  for (const auto& v : box.vertices) EXPECT_EQ(glm::abs(glm::vec3(v.position)), glm::vec3(1));  // corners only
  prism::Mesh quad = prism::makeQuad();
  EXPECT_EQ(quad.triangleCount(), 4u);
  check(quad);
  int up = 0;
  for (const auto& v : quad.vertices) up += v.normal.y > 0.0f;
  EXPECT_EQ(up, 4) << "one side up, one down";
}

TEST(SceneGeometryGltf, LoadsTheDefaultSceneWithNodeTransforms) {
  // tests/data/cube.gltf: the cube [-1, 1]^3 under a child node (translate (0, 2, 0), scale 0.5)
  // of a node rotated 90 degrees about +Y: world bounds [-0.5, 0.5] x [1.5, 2.5] x [-0.5, 0.5].
  prism::MeshStats stats;
  prism::Mesh m = prism::loadGltf(std::filesystem::path(PRISM_TEST_DATA) / "cube.gltf", &stats);
  EXPECT_EQ(m.triangleCount(), 12u);
  EXPECT_TRUE(stats.normalsComputed);
  glm::vec3 lo(1e9f), hi(-1e9f);
  for (const auto& v : m.vertices) {
    lo = glm::min(lo, glm::vec3(v.position));
    hi = glm::max(hi, glm::vec3(v.position));
    EXPECT_NEAR(glm::length(glm::vec3(v.normal)), 1.0f, 1e-5f);
  }
  EXPECT_NEAR(lo.x, -0.5f, 1e-5f);
  EXPECT_NEAR(hi.x, 0.5f, 1e-5f);
  EXPECT_NEAR(lo.y, 1.5f, 1e-5f);
  EXPECT_NEAR(hi.y, 2.5f, 1e-5f);
  EXPECT_NEAR(lo.z, -0.5f, 1e-5f);
  EXPECT_NEAR(hi.z, 0.5f, 1e-5f);
}

TEST(SceneGeometryGltf, BadFilesAreClearErrors) {
  auto message = [](const std::filesystem::path& p) {
    try {
      prism::loadGltf(p);
    } catch (const prism::Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::filesystem::path data = PRISM_TEST_DATA;
  std::string m = message(data / "bad_index.gltf");
  EXPECT_NE(m.find("bad_index.gltf: meshes[0].primitives[0]: index 99 is out of range (8 vertices)"), std::string::npos) << m;
  m = message(data / "missing.gltf");
  EXPECT_NE(m.find("missing.gltf: no such mesh file"), std::string::npos) << m;
  m = message(data / "tiny_latlong.exr");  // not JSON at all
  EXPECT_NE(m.find("tiny_latlong.exr: cannot read glTF"), std::string::npos) << m;
}

TEST(SceneGeometryGltf, SceneMeshObjectsTakeGltf) {
  prism::Scene s = prism::parseScene(R"({"environment": {"color": [0, 0, 0]}, "materials": {"m": {}},
      "objects": [{"type": "mesh", "file": "cube.gltf", "material": "m"}]})",
                                     "test.json", PRISM_TEST_DATA);
  ASSERT_EQ(s.objects.size(), 1u);
  EXPECT_EQ(s.geometry.triangles.size() >= 12, true);
}

TEST_F(GeometryTest, TorusIsATracedMeshAtItsRadii) {
  prism::Scene s = parse(R"({"type": "torus", "majorRadius": 2, "minorRadius": 0.5, "material": "m"})");
  ASSERT_EQ(s.objects.size(), 1u);
  const prism::Object& o = s.objects[0];
  EXPECT_EQ(o.type, prism::Object::Type::Torus);
  EXPECT_GT(o.geometry.triangleCount, 1000u);
  // Every vertex lies on the tube: distance 0.5 from the ring of radius 2 (after the object's scale).
  glm::mat4 m = prism::objectTransform(o, 0.0);
  for (uint32_t i = 0; i < 200; ++i) {
    glm::vec3 p(m * s.geometry.vertices[o.geometry.firstVertex + i].position);
    float ring = std::sqrt(p.x * p.x + p.z * p.z);
    EXPECT_NEAR(std::hypot(ring - 2.0f, p.y), 0.5f, 1e-4f);
  }
  auto b = prism::objectBounds(s, o, 0.0);
  EXPECT_NEAR(b[1].x, 2.5f, 1e-3f);
  EXPECT_NEAR(b[1].y, 0.5f, 1e-3f);
  expectError(R"({"type": "torus", "majorRadius": 1, "minorRadius": 1, "material": "m"})",
              {"objects[0].minorRadius", "smaller than majorRadius"});
}

TEST_F(GeometryTest, AutoProbeSizeFollowsWhatTheCameraResolves) {
  // A mirror sphere of radius 1 five units away, fovY 40: at 180 pixels high its projected radius
  // is about 50 pixels, at 720 about 200; a 1-pixel step of reflection is 2 / r radians, a cube
  // texel pi / (2 n): n = 64 and 256 (the next power of two).
  auto scene = [&](const char* material) {
    return prism::parseScene(std::string(R"({"camera": {"position": [0, 0, 5], "target": [0, 0, 0], "fovY": 40},
        "environment": {"color": [1, 1, 1]}, "materials": {"mirror": {"metallic": 1, "roughness": 0},
        "rough": {"metallic": 1, "roughness": 0.6}},
        "objects": [{"type": "sphere", "radius": 1, "material": ")") + material + R"("}], "probe": {"size": "auto"}})",
                             "test.json", ".");
  };
  prism::Scene mirror = scene("mirror");
  EXPECT_TRUE(mirror.probe.autoSize);
  EXPECT_EQ(prism::autoProbeSize(mirror, 320, 180), 64u);
  EXPECT_EQ(prism::autoProbeSize(mirror, 1280, 720), 256u);
  // A rough lobe (a = 0.36, about 0.18 rad wide) needs no more than a small cube.
  EXPECT_EQ(prism::autoProbeSize(scene("rough"), 1280, 720), 16u);
  EXPECT_THROW(prism::parseScene(R"({"environment": {"color": [0, 0, 0]}, "probe": {"size": "big"}})", "test.json", "."),
               prism::Error);
}

TEST(SceneGeometryGltf, AMeshObjectWithoutAMaterialKeepsTheFilesOwn) {
  // A JSON scene places the shipped BoxTextured.glb (one textured material) with no `material`:
  // its object keeps the file's material (base colour texture and all, appended after the scene's
  // own materials) and its image, placed by the object's transform, and carries the hero flag.
  // With a `material` the file is one mesh of that material; an OBJ needs one.
  const std::filesystem::path box = prism::assetDirectory() / "models" / "BoxTextured" / "BoxTextured.glb";
  prism::Scene s = prism::parseScene(R"({"environment": {"color": [0, 0, 0]}, "materials": {"m": {}},
      "objects": [{"type": "mesh", "file": ")" + box.string() + R"(", "center": [3, 0, 0], "scale": 2, "hero": true},
                  {"type": "mesh", "file": ")" + box.string() + R"(", "material": "m"}]})",
                                     "test.json", PRISM_TEST_DATA);
  ASSERT_EQ(s.objects.size(), 2u);
  ASSERT_EQ(s.materials.size(), 2u);
  const prism::Object& own = s.objects[0];
  EXPECT_EQ(own.material, 1u);
  EXPECT_TRUE(own.hero);
  EXPECT_GE(s.materials[1].baseColorTexture.image, 0);
  EXPECT_EQ(s.images.size(), 1u);
  EXPECT_EQ(s.objects[1].material, 0u);
  EXPECT_TRUE(prism::sceneHasTextures(s));
  // The box is [-0.5, 0.5]^3 in the file: at (3, 0, 0) scaled 2 it spans [2, 4] in x.
  const auto b = prism::objectBounds(s, own, 0.0);
  EXPECT_NEAR(b[0].x, 2.0f, 1e-4f);
  EXPECT_NEAR(b[1].x, 4.0f, 1e-4f);
  try {
    const std::filesystem::path cow = prism::assetDirectory() / "meshes" / "spot" / "spot_triangulated.obj";
    prism::parseScene(R"({"environment": {"color": [0, 0, 0]}, "objects": [{"type": "mesh", "file": ")" + cow.string() + R"("}]})",
                      "test.json", PRISM_TEST_DATA);
    FAIL() << "an OBJ mesh without a material parsed";
  } catch (const prism::Error& e) {
    EXPECT_NE(std::string(e.what()).find("objects[0].material: is required"), std::string::npos) << e.what();
  }
}

TEST(ObjectBvh, FindsWhatALoopOverTheObjectsFinds) {
  // Spheres of random sizes, some of them twice (the same sphere under two indices: ties, which the
  // lowest index wins, as trace.glsl's loop did), and flat squares (a plane's box has no height).
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  struct Shape {
    glm::vec3 centre;
    float radius;
    bool square;  // the square |x - cx|, |z - cz| <= radius in y = cy
  };
  std::vector<Shape> shapes;
  for (int i = 0; i < 300; ++i) {
    Shape s{glm::vec3(8.0f * u(rng), 8.0f * u(rng), 8.0f * u(rng)), 0.1f + 0.6f * (u(rng) + 1.0f), i % 7 == 3};
    shapes.push_back(s);
    if (i % 11 == 0) shapes.push_back(s);
  }
  std::vector<std::array<glm::vec3, 2>> boxes;
  for (const Shape& s : shapes) {
    const glm::vec3 e = s.square ? glm::vec3(s.radius, 0.0f, s.radius) : glm::vec3(s.radius);
    boxes.push_back({s.centre - e, s.centre + e});
  }
  const prism::ObjectBvh bvh = prism::buildObjectBvh(boxes);
  ASSERT_EQ(bvh.nodes.size(), 2 * shapes.size() - 1);  // leaves of one object
  EXPECT_EQ(bvh.nodes[0].info.z, bvh.nodes.size());   // the root's subtree is all of it
  std::vector<uint32_t> seen = bvh.objects;
  std::sort(seen.begin(), seen.end());
  for (uint32_t i = 0; i < seen.size(); ++i) ASSERT_EQ(seen[i], i);
  for (uint32_t k = 0; k < bvh.nodes.size(); ++k) {  // depth-first: a leaf's skip is the next node, a subtree nests
    const auto& n = bvh.nodes[k];
    if (n.info.y != 0) ASSERT_EQ(n.info.z, k + 1) << k;
    else ASSERT_TRUE(n.info.z > k + 2 && bvh.nodes[k + 1].info.z < n.info.z) << k;
  }

  auto hitShape = [&](uint32_t i, glm::vec3 o, glm::vec3 d, float tMax) {
    const Shape& s = shapes[i];
    float t = 3.0e38f;
    if (s.square) {
      if (d.y != 0.0f) {
        const float q = (s.centre.y - o.y) / d.y;
        const glm::vec3 p = o + q * d;
        if (std::abs(p.x - s.centre.x) <= s.radius && std::abs(p.z - s.centre.z) <= s.radius) t = q;
      }
    } else {
      const glm::vec3 oc = o - s.centre;
      const float b = glm::dot(oc, d), disc = b * b - (glm::dot(oc, oc) - s.radius * s.radius);
      if (disc >= 0.0f) t = -b - std::sqrt(disc) > 1e-4f ? -b - std::sqrt(disc) : -b + std::sqrt(disc);
    }
    return t > 1e-4f && t < tMax ? t : 3.0e38f;
  };
  int hits = 0, ties = 0;
  for (int r = 0; r < 4000; ++r) {
    const glm::vec3 o(12.0f * u(rng), 12.0f * u(rng), 12.0f * u(rng));
    // Half the rays aim at a shape's centre (many hits, the duplicates' ties among them).
    glm::vec3 d = r % 2 ? glm::vec3(u(rng), u(rng), u(rng)) : shapes[uint32_t(r / 2) % shapes.size()].centre - o;
    d = glm::normalize(d);
    float best = 3.0e38f;
    std::optional<uint32_t> loop;
    for (uint32_t i = 0; i < shapes.size(); ++i) {
      const float t = hitShape(i, o, d, best);
      if (t < best) best = t, loop = i;
    }
    const auto found = prism::traceObjectBvh(bvh, o, d, [&](uint32_t i, float tMax) { return hitShape(i, o, d, tMax); });
    ASSERT_EQ(found.has_value(), loop.has_value()) << "ray " << r;
    if (!loop) continue;
    ++hits;
    EXPECT_EQ(*found, *loop) << "ray " << r;
    if (*loop + 1 < shapes.size() && shapes[*loop + 1].centre == shapes[*loop].centre) ++ties;
  }
  EXPECT_GT(hits, 2000);
  EXPECT_GT(ties, 20);  // the lowest-index rule was exercised
}
