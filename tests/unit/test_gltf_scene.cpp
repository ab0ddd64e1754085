// glTF files as scenes (loadGltfScene): files the tests write themselves with tinygltf, each
// exercising one thing with a computed expectation (materials and their extensions, the node
// hierarchy, cameras, lights, the probe and the hero), and the errors a user meets.
#include <gtest/gtest.h>
#include <tiny_gltf.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/gtc/quaternion.hpp>

#include "base/error.h"
#include "scene/gltf_file.h"
#include "scene/scene.h"

namespace fs = std::filesystem;

namespace {

const fs::path kEnv = fs::path(PRISM_TEST_DATA) / "tiny_latlong.exr";

// A model with one buffer holding the unit square's four corners (z = 0, in [-1, 1]^2) and its two
// triangles; meshes made by addQuad reuse them.
struct Builder {
  tinygltf::Model model;
  Builder() {
    const float positions[] = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};
    const uint16_t indices[] = {0, 1, 2, 0, 2, 3};
    tinygltf::Buffer buffer;
    buffer.data.resize(sizeof positions + sizeof indices);
    std::memcpy(buffer.data.data(), positions, sizeof positions);
    std::memcpy(buffer.data.data() + sizeof positions, indices, sizeof indices);
    model.buffers.push_back(buffer);
    tinygltf::BufferView pv, iv;
    pv.buffer = iv.buffer = 0;
    pv.byteLength = sizeof positions;
    iv.byteOffset = sizeof positions;
    iv.byteLength = sizeof indices;
    model.bufferViews = {pv, iv};
    tinygltf::Accessor pa, ia;
    pa.bufferView = 0;
    pa.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    pa.type = TINYGLTF_TYPE_VEC3;
    pa.count = 4;
    pa.minValues = {-1, -1, 0};
    pa.maxValues = {1, 1, 0};
    ia.bufferView = 1;
    ia.componentType = TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT;
    ia.type = TINYGLTF_TYPE_SCALAR;
    ia.count = 6;
    model.accessors = {pa, ia};
    model.scenes.push_back({});
    model.defaultScene = 0;
    model.asset.version = "2.0";
  }
  int addQuad(int material) {
    tinygltf::Primitive p;
    p.attributes["POSITION"] = 0;
    p.indices = 1;
    p.material = material;
    p.mode = TINYGLTF_MODE_TRIANGLES;
    tinygltf::Mesh m;
    m.primitives.push_back(p);
    model.meshes.push_back(m);
    return int(model.meshes.size() - 1);
  }
  int addNode(tinygltf::Node n, int parent = -1) {
    model.nodes.push_back(n);
    const int index = int(model.nodes.size() - 1);
    if (parent < 0) model.scenes[0].nodes.push_back(index);
    else model.nodes[size_t(parent)].children.push_back(index);
    return index;
  }
  fs::path write(const std::string& name) {
    const fs::path dir = fs::temp_directory_path() / "prism_gltf_scene_test";
    fs::create_directories(dir);
    const fs::path file = dir / name;
    tinygltf::TinyGLTF writer;
    EXPECT_TRUE(writer.WriteGltfSceneToFile(&model, file.string(), true, true, true, false)) << file;
    return file;
  }
};

tinygltf::Value object(std::initializer_list<std::pair<const char*, tinygltf::Value>> fields) {
  tinygltf::Value::Object o;
  for (const auto& [k, v] : fields) o[k] = v;
  return tinygltf::Value(o);
}
tinygltf::Value array3(double a, double b, double c) {
  return tinygltf::Value(tinygltf::Value::Array{tinygltf::Value(a), tinygltf::Value(b), tinygltf::Value(c)});
}

std::string loadError(const fs::path& file) {
  try {
    prism::loadGltfScene(file, {kEnv, {}});
  } catch (const prism::Error& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(GltfScene, MaterialsAndTheirExtensionsMapOntoPrismMaterials) {
  Builder b;
  tinygltf::Material glass;
  glass.name = "glass";
  glass.pbrMetallicRoughness.baseColorFactor = {0.9, 0.8, 0.7, 1.0};
  glass.pbrMetallicRoughness.metallicFactor = 0.0;
  glass.pbrMetallicRoughness.roughnessFactor = 0.25;
  glass.emissiveFactor = {0.5, 0.25, 0.0};
  glass.extensions["KHR_materials_emissive_strength"] = object({{"emissiveStrength", tinygltf::Value(4.0)}});
  glass.extensions["KHR_materials_ior"] = object({{"ior", tinygltf::Value(1.7)}});
  glass.extensions["KHR_materials_transmission"] = object({{"transmissionFactor", tinygltf::Value(0.5)}});
  glass.extensions["KHR_materials_volume"] = object({{"thicknessFactor", tinygltf::Value(0.1)},
                                                     {"attenuationColor", array3(0.5, 0.6, 0.7)},
                                                     {"attenuationDistance", tinygltf::Value(2.0)}});
  glass.extensions["KHR_materials_dispersion"] = object({{"dispersion", tinygltf::Value(0.4)}});
  tinygltf::Material plain;  // glTF's defaults: metallic 1, roughness 1, white
  plain.pbrMetallicRoughness.metallicFactor = 1.0;
  plain.pbrMetallicRoughness.roughnessFactor = 1.0;
  b.model.materials = {glass, plain};
  b.model.extensionsUsed = {"KHR_materials_emissive_strength", "KHR_materials_ior", "KHR_materials_transmission",
                            "KHR_materials_volume", "KHR_materials_dispersion"};
  tinygltf::Node n0, n1, n2;
  n0.mesh = b.addQuad(0);
  n1.mesh = b.addQuad(1);
  n1.translation = {3, 0, 0};
  n2.mesh = b.addQuad(-1);  // no material: glTF's default material
  n2.translation = {-3, 0, 0};
  b.addNode(n0);
  b.addNode(n1);
  b.addNode(n2);
  const prism::Scene s = prism::loadGltfScene(b.write("materials.gltf"), {kEnv, {}});
  ASSERT_EQ(s.objects.size(), 3u) << "one mesh object per material";
  ASSERT_EQ(s.materials.size(), 3u) << "the file's two and the default";
  const prism::Material& g = s.materials[0];
  EXPECT_EQ(g.name, "glass");
  EXPECT_EQ(g.baseColor, glm::vec3(0.9f, 0.8f, 0.7f));
  EXPECT_FLOAT_EQ(g.metallic, 0.0f);
  EXPECT_FLOAT_EQ(g.roughness, 0.25f);
  EXPECT_EQ(g.emissive, glm::vec3(2.0f, 1.0f, 0.0f)) << "emissiveFactor x emissiveStrength";
  EXPECT_FLOAT_EQ(g.ior, 1.7f);
  EXPECT_FLOAT_EQ(g.transmission, 0.5f);
  EXPECT_FLOAT_EQ(g.thickness, 0.1f);
  EXPECT_EQ(g.attenuationColor, glm::vec3(0.5f, 0.6f, 0.7f));
  EXPECT_FLOAT_EQ(g.attenuationDistance, 2.0f);
  EXPECT_FLOAT_EQ(g.dispersion, 0.4f);
  const prism::Material& d = s.materials[2];
  EXPECT_EQ(d.baseColor, glm::vec3(1.0f));
  EXPECT_FLOAT_EQ(d.metallic, 1.0f);
  EXPECT_FLOAT_EQ(d.roughness, 1.0f);
  EXPECT_FLOAT_EQ(d.ior, 1.5f);
  EXPECT_TRUE(std::isinf(d.attenuationDistance));
  // Each object keeps its own material and its own quad, placed by its node.
  for (const prism::Object& o : s.objects) {
    const auto bounds = prism::objectBounds(s, o, 0.0);
    const float x = 0.5f * (bounds[0].x + bounds[1].x);
    const uint32_t expected = x > 1.0f ? 1u : x < -1.0f ? 2u : 0u;
    EXPECT_EQ(o.material, expected) << "the quad at x = " << x;
    EXPECT_EQ(o.type, prism::Object::Type::Mesh);
  }
  EXPECT_EQ(s.environment.file, kEnv);
}

TEST(GltfScene, HierarchyCameraLightsProbeAndHero) {
  Builder b;
  tinygltf::Material m;
  b.model.materials = {m};
  // A parent translated by (0, 2, 0) and scaled by 2 around a child quad translated by (1, 0, 0):
  // the quad's world bounds are [0, 4] x [0, 4] x [0, 0].
  tinygltf::Node parent, child;
  parent.translation = {0, 2, 0};
  parent.scale = {2, 2, 2};
  child.mesh = b.addQuad(0);
  child.translation = {1, 0, 0};
  const int p = b.addNode(parent);
  b.addNode(child, p);
  // A perspective camera at (0, 1, 10) turned 90 degrees about +Y: it looks along -X.
  tinygltf::Camera cam;
  cam.type = "perspective";
  cam.perspective.yfov = 0.5;
  cam.perspective.znear = 0.1;
  b.model.cameras = {cam};
  tinygltf::Node camNode;
  camNode.camera = 0;
  camNode.translation = {0, 1, 10};
  const glm::quat turn = glm::angleAxis(float(M_PI / 2), glm::vec3(0, 1, 0));
  camNode.rotation = {turn.x, turn.y, turn.z, turn.w};
  b.addNode(camNode);
  // A directional light pointing straight down (its -Z turned to -Y) and a point light at (5, 6, 7).
  tinygltf::Light sun, bulb;
  sun.type = "directional";
  sun.color = {1.0, 0.9, 0.8};
  sun.intensity = 3.0;
  bulb.type = "point";
  bulb.intensity = 20.0;
  tinygltf::Light lamp;  // a spot under the same downward node: it points down (its node's -Z)
  lamp.type = "spot";
  lamp.spot.innerConeAngle = 0.2;
  lamp.spot.outerConeAngle = 0.6;
  b.model.lights = {sun, bulb, lamp};
  tinygltf::Node sunNode, bulbNode, lampNode;
  const glm::quat down = glm::angleAxis(float(-M_PI / 2), glm::vec3(1, 0, 0));
  sunNode.rotation = {down.x, down.y, down.z, down.w};
  sunNode.extensions["KHR_lights_punctual"] = object({{"light", tinygltf::Value(0)}});
  bulbNode.translation = {5, 6, 7};
  bulbNode.extensions["KHR_lights_punctual"] = object({{"light", tinygltf::Value(1)}});
  lampNode.rotation = sunNode.rotation;
  lampNode.translation = {1, 2, 3};
  lampNode.extensions["KHR_lights_punctual"] = object({{"light", tinygltf::Value(2)}});
  b.addNode(sunNode);
  b.addNode(bulbNode);
  b.addNode(lampNode);
  b.model.extensionsUsed = {"KHR_lights_punctual"};
  const fs::path file = b.write("hierarchy.gltf");
  const prism::Scene s = prism::loadGltfScene(file, {kEnv, {}});

  ASSERT_EQ(s.objects.size(), 1u);
  const auto bounds = prism::objectBounds(s, s.objects[0], 0.0);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(bounds[0][c], glm::vec3(0, 0, 0)[c], 1e-5f) << c;
    EXPECT_NEAR(bounds[1][c], glm::vec3(4, 4, 0)[c], 1e-5f) << c;
  }
  EXPECT_NEAR(s.camera.fovY, 0.5 * 180.0 / M_PI, 1e-4);
  EXPECT_LT(glm::length(s.camera.position - glm::vec3(0, 1, 10)), 1e-5f);
  EXPECT_LT(glm::length(glm::normalize(s.camera.target - s.camera.position) - glm::vec3(-1, 0, 0)), 1e-5f);
  ASSERT_EQ(s.lights.size(), 3u);
  EXPECT_EQ(s.lights[2].type, prism::Light::Type::Spot);
  EXPECT_LT(glm::length(s.lights[2].position - glm::vec3(1, 2, 3)), 1e-5f);
  EXPECT_LT(glm::length(s.lights[2].direction - glm::vec3(0, -1, 0)), 1e-5f);
  EXPECT_FLOAT_EQ(s.lights[2].innerConeAngle, 0.2f);
  EXPECT_FLOAT_EQ(s.lights[2].outerConeAngle, 0.6f);
  EXPECT_EQ(s.lights[0].type, prism::Light::Type::Directional);
  EXPECT_LT(glm::length(s.lights[0].direction - glm::vec3(0, -1, 0)), 1e-5f);
  EXPECT_EQ(s.lights[0].color, glm::vec3(1.0f, 0.9f, 0.8f));
  EXPECT_FLOAT_EQ(s.lights[0].intensity, 3.0f);
  EXPECT_EQ(s.lights[1].type, prism::Light::Type::Point);
  EXPECT_LT(glm::length(s.lights[1].position - glm::vec3(5, 6, 7)), 1e-5f);
  // The probe at the bounds' centre, inside the quad's (flat) bounds: the quad owns it.
  ASSERT_TRUE(s.probe.position.has_value());
  EXPECT_LT(glm::length(*s.probe.position - glm::vec3(2, 2, 0)), 1e-5f);
  EXPECT_TRUE(s.objects[0].hero);
  // --probe moves it, and a probe outside every object makes no hero.
  const prism::Scene moved = prism::loadGltfScene(file, {kEnv, glm::vec3(10, 0, 0)});
  EXPECT_EQ(*moved.probe.position, glm::vec3(10, 0, 0));
  EXPECT_FALSE(moved.objects[0].hero);
}

TEST(GltfScene, WithoutACameraOneFramesTheBounds) {
  Builder b;
  tinygltf::Node n;
  n.mesh = b.addQuad(-1);
  n.translation = {10, 0, 0};
  b.addNode(n);
  const prism::Scene s = prism::loadGltfScene(b.write("nocamera.gltf"), {kEnv, {}});
  EXPECT_LT(glm::length(s.camera.target - glm::vec3(10, 0, 0)), 1e-5f);
  // The bounds' sphere (radius sqrt 2) fits in the vertical field of view.
  const float distance = glm::length(s.camera.position - s.camera.target);
  EXPECT_GE(std::asin(std::sqrt(2.0f) / distance), 0.0f);
  EXPECT_LE(std::asin(std::sqrt(2.0f) / distance), 0.5f * glm::radians(s.camera.fovY));
  EXPECT_GT(s.camera.position.z, s.camera.target.z) << "from the front (+Z)";
}

TEST(GltfScene, ErrorsNameTheFileAndTheObject) {
  {
    Builder b;
    tinygltf::Node n;
    n.mesh = b.addQuad(-1);
    b.addNode(n);
    b.model.extensionsUsed = {"KHR_materials_pbrSpecularGlossiness"};
    b.model.extensionsRequired = {"KHR_materials_pbrSpecularGlossiness"};
    const std::string m = loadError(b.write("required.gltf"));
    EXPECT_NE(m.find("required.gltf: requires the glTF extension KHR_materials_pbrSpecularGlossiness"), std::string::npos) << m;
  }
  {
    Builder b;  // an optional extension prism ignores: a warning, and the scene loads
    tinygltf::Node n;
    n.mesh = b.addQuad(-1);
    b.addNode(n);
    b.model.extensionsUsed = {"KHR_materials_sheen"};
    EXPECT_EQ(loadError(b.write("optional.gltf")), "");
  }
  {
    Builder b;
    tinygltf::Material m;
    m.pbrMetallicRoughness.roughnessFactor = 1.5;
    b.model.materials = {m};
    tinygltf::Node n;
    n.mesh = b.addQuad(0);
    b.addNode(n);
    const std::string e = loadError(b.write("rough.gltf"));
    EXPECT_NE(e.find("rough.gltf: materials[0].pbrMetallicRoughness.roughnessFactor: 1.5"), std::string::npos) << e;
  }
  {
    Builder b;
    tinygltf::Node n;
    n.mesh = b.addQuad(7);  // no such material
    b.addNode(n);
    const std::string e = loadError(b.write("nomaterial.gltf"));
    EXPECT_NE(e.find("nomaterial.gltf: meshes[0].primitives[0]: material 7 does not exist"), std::string::npos) << e;
  }
  {
    Builder b;
    tinygltf::Node n;
    n.mesh = b.addQuad(-1);
    n.extensions["KHR_lights_punctual"] = object({{"light", tinygltf::Value(3)}});
    b.addNode(n);
    const std::string e = loadError(b.write("nolight.gltf"));
    EXPECT_NE(e.find("nolight.gltf: nodes[0]: KHR_lights_punctual: light 3 does not exist"), std::string::npos) << e;
  }
  {
    Builder b;  // a node that is its own child
    tinygltf::Node n;
    n.mesh = b.addQuad(-1);
    const int i = b.addNode(n);
    b.model.nodes[size_t(i)].children.push_back(i);
    const std::string e = loadError(b.write("cycle.gltf"));
    EXPECT_NE(e.find("cycle.gltf: node 0 is reached twice"), std::string::npos) << e;
  }
  EXPECT_NE(loadError(fs::path(PRISM_TEST_DATA) / "no_such.glb").find("no_such.glb: no such glTF file"), std::string::npos);
  // A JSON scene takes no --env.
  try {
    prism::loadAnyScene(fs::path(PRISM_TEST_DATA) / ".." / ".." / "assets" / "scenes" / "dynamic.json", {kEnv, {}});
    ADD_FAILURE() << "a JSON scene with an environment override loaded";
  } catch (const prism::Error& e) {
    EXPECT_NE(std::string(e.what()).find("--env and --probe are for glTF scenes"), std::string::npos) << e.what();
  }
}

TEST(GltfScene, TextureTransformIsTheExtensionsMatrix) {
  // offset (0.25, 0.5), rotation pi/2, scale (2, 3): T * R * S of the extension's GLSL, whose
  // rotation has the rows (cos, -sin) and (sin, cos): s' = -3 t + 0.25, t' = 2 s + 0.5.
  Builder b;
  const fs::path dir = fs::temp_directory_path() / "prism_gltf_scene_test";
  fs::create_directories(dir);
  std::FILE* f = std::fopen((dir / "one.png").c_str(), "wb");
  std::fputs("\x89PNG\r\n\x1a\n", f);  // the signature is all loading looks at (decoding comes at upload)
  std::fclose(f);
  tinygltf::Image image;
  image.uri = "one.png";
  b.model.images = {image};
  tinygltf::Texture texture;
  texture.source = 0;
  b.model.textures = {texture};
  tinygltf::Material m;
  m.pbrMetallicRoughness.baseColorTexture.index = 0;
  m.pbrMetallicRoughness.baseColorTexture.extensions["KHR_texture_transform"] =
      object({{"offset", tinygltf::Value(tinygltf::Value::Array{tinygltf::Value(0.25), tinygltf::Value(0.5)})},
              {"rotation", tinygltf::Value(M_PI / 2)},
              {"scale", tinygltf::Value(tinygltf::Value::Array{tinygltf::Value(2.0), tinygltf::Value(3.0)})}});
  b.model.materials = {m};
  b.model.extensionsUsed = {"KHR_texture_transform"};
  b.model.extensionsRequired = {"KHR_texture_transform"};  // supported: not refused
  b.model.accessors.push_back(b.model.accessors[0]);  // TEXCOORD_0 (the positions' first two floats will do)
  b.model.accessors.back().type = TINYGLTF_TYPE_VEC2;
  b.model.accessors.back().minValues.clear();
  b.model.accessors.back().maxValues.clear();
  b.model.bufferViews[0].byteStride = 12;
  tinygltf::Node n;
  n.mesh = b.addQuad(0);
  b.model.meshes[0].primitives[0].attributes["TEXCOORD_0"] = 2;
  b.addNode(n);
  const prism::Scene s = prism::loadGltfScene(b.write("transform.gltf"), {kEnv, {}});
  const prism::TextureRef& t = s.materials[0].baseColorTexture;
  ASSERT_EQ(t.image, 0);
  auto apply = [&](glm::vec2 uv) { return glm::vec2(glm::dot(t.transformS, glm::vec3(uv, 1)), glm::dot(t.transformT, glm::vec3(uv, 1))); };
  for (glm::vec2 uv : {glm::vec2(0, 0), glm::vec2(1, 0), glm::vec2(0, 1), glm::vec2(0.3f, 0.7f)}) {
    const glm::vec2 got = apply(uv), want(-3.0f * uv.y + 0.25f, 2.0f * uv.x + 0.5f);
    EXPECT_NEAR(got.x, want.x, 1e-5f) << uv.x << ", " << uv.y;
    EXPECT_NEAR(got.y, want.y, 1e-5f) << uv.x << ", " << uv.y;
  }
  ASSERT_EQ(s.images.size(), 1u);
  EXPECT_EQ(s.images[0].extension, ".png");
}


TEST(GltfScene, FileTangentsAreKeptAndAMirroringNodeTurnsThemAndTheWinding) {
  // The quad with NORMAL +Z and TANGENT (+X, w +1) per vertex, placed twice: as it is, and under a
  // node that mirrors x (scale (-1, 1, 1)). The loader must keep the tangent as it is in the first,
  // and in the mirrored one turn it to -X (a vector under the transform) with w -1 (the frame's
  // handedness flips), and reverse the triangles' winding so that they stay counter-clockwise seen
  // from the side the normal points to.
  Builder b;
  const float normals[] = {0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0, 1};
  const float tangents[] = {1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1, 1, 0, 0, 1};
  auto& data = b.model.buffers[0].data;
  const size_t nOffset = data.size();
  data.resize(nOffset + sizeof normals + sizeof tangents);
  std::memcpy(data.data() + nOffset, normals, sizeof normals);
  std::memcpy(data.data() + nOffset + sizeof normals, tangents, sizeof tangents);
  auto add = [&](size_t offset, size_t length, int type) {
    tinygltf::BufferView v;
    v.buffer = 0;
    v.byteOffset = offset;
    v.byteLength = length;
    b.model.bufferViews.push_back(v);
    tinygltf::Accessor a;
    a.bufferView = int(b.model.bufferViews.size() - 1);
    a.componentType = TINYGLTF_COMPONENT_TYPE_FLOAT;
    a.type = type;
    a.count = 4;
    b.model.accessors.push_back(a);
    return int(b.model.accessors.size() - 1);
  };
  const int na = add(nOffset, sizeof normals, TINYGLTF_TYPE_VEC3), ta = add(nOffset + sizeof normals, sizeof tangents, TINYGLTF_TYPE_VEC4);
  const int mesh = b.addQuad(-1);
  b.model.meshes[size_t(mesh)].primitives[0].attributes["NORMAL"] = na;
  b.model.meshes[size_t(mesh)].primitives[0].attributes["TANGENT"] = ta;
  tinygltf::Node plain, mirrored;
  plain.mesh = mirrored.mesh = mesh;
  b.addNode(plain);
  mirrored.scale = {-1, 1, 1};
  b.addNode(mirrored);
  const prism::detail::GltfFile f = prism::detail::readGltfFile(b.write("tangents.gltf"));
  ASSERT_EQ(f.triangles.size(), 4u);
  for (size_t t = 0; t < 4; ++t) {
    const prism::detail::RawTriangle& r = f.triangles[t];
    const bool flipped = t >= 2;
    ASSERT_TRUE(r.hasTangents && r.hasNormals);
    const glm::vec3 face = glm::cross(r.p[1] - r.p[0], r.p[2] - r.p[0]);
    EXPECT_GT(glm::dot(face, r.n[0]), 0.0f) << "triangle " << t << ": counter-clockwise seen along its normal";
    for (int c = 0; c < 3; ++c) {
      EXPECT_EQ(glm::vec3(r.t[c]), flipped ? glm::vec3(-1, 0, 0) : glm::vec3(1, 0, 0)) << "triangle " << t;
      EXPECT_EQ(r.t[c].w, flipped ? -1.0f : 1.0f) << "triangle " << t;
    }
  }
}

TEST(GltfScene, SpecularExtensionIsRead) {
  // KHR_materials_specular's factors land on the material (and out of range is an error naming it).
  Builder b;
  tinygltf::Material m;
  m.extensions["KHR_materials_specular"] =
      object({{"specularFactor", tinygltf::Value(0.25)}, {"specularColorFactor", array3(1.0, 0.5, 2.0)}});
  b.model.materials = {m};
  b.model.extensionsUsed = {"KHR_materials_specular"};
  tinygltf::Node n;
  n.mesh = b.addQuad(0);
  b.addNode(n);
  const prism::Scene s = prism::loadGltfScene(b.write("specular.gltf"), {kEnv, {}});
  EXPECT_FLOAT_EQ(s.materials[0].specular, 0.25f);
  EXPECT_EQ(s.materials[0].specularColor, glm::vec3(1.0f, 0.5f, 2.0f));  // the colour may exceed 1 (F0 is clamped)
  b.model.materials[0].extensions["KHR_materials_specular"] = object({{"specularFactor", tinygltf::Value(1.5)}});
  const std::string e = loadError(b.write("specular_bad.gltf"));
  EXPECT_NE(e.find("materials[0].KHR_materials_specular.specularFactor"), std::string::npos) << e;
}
