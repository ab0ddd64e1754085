#include "gpu/gltf_quad.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "cube_map.h"
#include "passes/probe_pass.h"
#include "vk/transfer.h"

namespace prism::test {

fs::path quadDir() {
  const fs::path dir = fs::temp_directory_path() / "prism_texture_test";
  fs::create_directories(dir);
  return dir;
}

fs::path writeHalvesTexture(const std::string& name, glm::vec3 left, glm::vec3 right, float leftAlpha, float rightAlpha) {
  ImageData img;
  img.width = img.height = 8;
  img.channels = 4;
  img.pixels.resize(8 * 8 * 4);
  for (uint32_t y = 0; y < 8; ++y)
    for (uint32_t x = 0; x < 8; ++x)
      for (uint32_t c = 0; c < 4; ++c)
        img.at(x, y, c) = c == 3 ? (x < 4 ? leftAlpha : rightAlpha) : (x < 4 ? left[int(c)] : right[int(c)]);
  const fs::path file = quadDir() / name;
  writeImage(file, img);
  return file;
}

float srgbToLinear(float v) { return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f); }
glm::vec3 srgbToLinear(glm::vec3 v) { return {srgbToLinear(v.r), srgbToLinear(v.g), srgbToLinear(v.b)}; }

namespace {
tinygltf::Value number(double v) { return tinygltf::Value(v); }
tinygltf::Value textureValue(int index) {
  tinygltf::Value::Object o;
  o["index"] = tinygltf::Value(index);
  return tinygltf::Value(o);
}
}  // namespace

fs::path writeQuad(const std::string& name, const QuadSpec& spec) {
  tinygltf::Model model;
  const float positions[] = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};
  const float u = spec.uScale, v = spec.vScale;
  const float uvs[] = {0, v, u, v, u, 0, 0, 0};
  const uint16_t indices[] = {0, 1, 2, 0, 2, 3};
  tinygltf::Buffer buffer;
  buffer.data.resize(sizeof positions + sizeof uvs + sizeof indices);
  std::memcpy(buffer.data.data(), positions, sizeof positions);
  std::memcpy(buffer.data.data() + sizeof positions, uvs, sizeof uvs);
  std::memcpy(buffer.data.data() + sizeof positions + sizeof uvs, indices, sizeof indices);
  model.buffers.push_back(buffer);
  auto view = [&](size_t offset, size_t length) {
    tinygltf::BufferView v;
    v.buffer = 0;
    v.byteOffset = offset;
    v.byteLength = length;
    model.bufferViews.push_back(v);
    return int(model.bufferViews.size() - 1);
  };
  auto accessor = [&](int v, int component, int type, size_t count) {
    tinygltf::Accessor a;
    a.bufferView = v;
    a.componentType = component;
    a.type = type;
    a.count = count;
    model.accessors.push_back(a);
    return int(model.accessors.size() - 1);
  };
  const int pos = accessor(view(0, sizeof positions), TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC3, 4);
  model.accessors.back().minValues = {-1, -1, 0};
  model.accessors.back().maxValues = {1, 1, 0};
  const int uv = accessor(view(sizeof positions, sizeof uvs), TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC2, 4);
  const int idx = accessor(view(sizeof positions + sizeof uvs, sizeof indices), TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT,
                           TINYGLTF_TYPE_SCALAR, 6);
  int colors = -1;
  if (spec.vertexColor) {
    auto& data = model.buffers[0].data;
    const size_t offset = data.size();
    data.resize(offset + 4 * 16);
    for (int k = 0; k < 4; ++k) std::memcpy(data.data() + offset + 16 * size_t(k), &*spec.vertexColor, 16);
    colors = accessor(view(offset, 4 * 16), TINYGLTF_COMPONENT_TYPE_FLOAT, TINYGLTF_TYPE_VEC4, 4);
  }

  tinygltf::Material m;
  m.pbrMetallicRoughness.baseColorFactor = {spec.baseColor.r, spec.baseColor.g, spec.baseColor.b, spec.baseColor.a};
  m.pbrMetallicRoughness.metallicFactor = spec.metallic;
  m.pbrMetallicRoughness.roughnessFactor = spec.roughness;
  m.emissiveFactor = {spec.emissive.r, spec.emissive.g, spec.emissive.b};
  if (!spec.alphaMode.empty()) {
    m.alphaMode = spec.alphaMode;
    m.alphaCutoff = spec.alphaCutoff;
  }
  m.doubleSided = spec.doubleSided;
  tinygltf::Sampler sampler;
  sampler.wrapS = spec.wrapS;
  sampler.wrapT = TINYGLTF_TEXTURE_WRAP_REPEAT;
  sampler.magFilter = spec.magFilter;
  sampler.minFilter = spec.minFilter;
  model.samplers.push_back(sampler);
  std::array<int, size_t(Slot::Count)> texture{};
  for (size_t k = 0; k < texture.size(); ++k) {
    texture[k] = -1;
    if (spec.textures[k].empty()) continue;
    tinygltf::Image img;
    img.uri = spec.textures[k].filename().string();
    model.images.push_back(img);
    tinygltf::Texture t;
    t.source = int(model.images.size() - 1);
    t.sampler = 0;
    model.textures.push_back(t);
    texture[k] = int(model.textures.size() - 1);
  }
  auto use = [&](const std::string& ext) {
    if (std::find(model.extensionsUsed.begin(), model.extensionsUsed.end(), ext) == model.extensionsUsed.end())
      model.extensionsUsed.push_back(ext);
  };
  m.pbrMetallicRoughness.baseColorTexture.index = texture[size_t(Slot::BaseColor)];
  m.emissiveTexture.index = texture[size_t(Slot::Emissive)];
  m.pbrMetallicRoughness.metallicRoughnessTexture.index = texture[size_t(Slot::MetallicRoughness)];
  m.normalTexture.index = texture[size_t(Slot::Normal)];
  m.normalTexture.scale = spec.normalScale;
  m.occlusionTexture.index = texture[size_t(Slot::Occlusion)];
  m.occlusionTexture.strength = spec.occlusionStrength;
  if (spec.offset != glm::vec2(0.0f) && m.pbrMetallicRoughness.baseColorTexture.index >= 0) {
    tinygltf::Value::Object transform;
    transform["offset"] = tinygltf::Value(tinygltf::Value::Array{number(spec.offset.x), number(spec.offset.y)});
    m.pbrMetallicRoughness.baseColorTexture.extensions["KHR_texture_transform"] = tinygltf::Value(transform);
    use("KHR_texture_transform");
  }
  if (spec.ior) {
    tinygltf::Value::Object o;
    o["ior"] = number(*spec.ior);
    m.extensions["KHR_materials_ior"] = tinygltf::Value(o);
    use("KHR_materials_ior");
  }
  if (spec.transmission || texture[size_t(Slot::Transmission)] >= 0) {
    tinygltf::Value::Object o;
    o["transmissionFactor"] = number(spec.transmission.value_or(1.0f));
    if (texture[size_t(Slot::Transmission)] >= 0) o["transmissionTexture"] = textureValue(texture[size_t(Slot::Transmission)]);
    m.extensions["KHR_materials_transmission"] = tinygltf::Value(o);
    use("KHR_materials_transmission");
  }
  if (spec.thickness) {
    tinygltf::Value::Object o;
    o["thicknessFactor"] = number(*spec.thickness);
    if (texture[size_t(Slot::Thickness)] >= 0) o["thicknessTexture"] = textureValue(texture[size_t(Slot::Thickness)]);
    o["attenuationColor"] = tinygltf::Value(tinygltf::Value::Array{number(spec.attenuationColor.r), number(spec.attenuationColor.g),
                                                                   number(spec.attenuationColor.b)});
    if (spec.attenuationDistance > 0.0f) o["attenuationDistance"] = number(spec.attenuationDistance);
    m.extensions["KHR_materials_volume"] = tinygltf::Value(o);
    use("KHR_materials_volume");
  }
  if (spec.specular) {
    tinygltf::Value::Object o;
    o["specularFactor"] = number(*spec.specular);
    o["specularColorFactor"] =
        tinygltf::Value(tinygltf::Value::Array{number(spec.specularColor.r), number(spec.specularColor.g), number(spec.specularColor.b)});
    m.extensions["KHR_materials_specular"] = tinygltf::Value(o);
    use("KHR_materials_specular");
  }
  model.materials.push_back(m);

  tinygltf::Primitive p;
  p.attributes["POSITION"] = pos;
  p.attributes["TEXCOORD_0"] = uv;
  if (colors >= 0) p.attributes["COLOR_0"] = colors;
  p.indices = idx;
  p.material = 0;
  p.mode = TINYGLTF_MODE_TRIANGLES;
  tinygltf::Mesh mesh;
  mesh.primitives.push_back(p);
  model.meshes.push_back(mesh);
  tinygltf::Node node;
  node.mesh = 0;
  model.nodes.push_back(node);
  tinygltf::Camera cam;  // straight on, the quad filling the middle of the image
  cam.type = "perspective";
  cam.perspective.yfov = 2.0 * std::atan(1.25 / 4.0);
  cam.perspective.znear = 0.1;
  if (spec.orthographicYmag) {
    cam.type = "orthographic";
    cam.orthographic.xmag = cam.orthographic.ymag = *spec.orthographicYmag;
    cam.orthographic.znear = 0.1;
    cam.orthographic.zfar = 100.0;
  }
  model.cameras.push_back(cam);
  tinygltf::Node camNode;
  camNode.camera = 0;
  camNode.translation = {0, 0, spec.behindCamera ? -4.0 : 4.0};
  if (spec.behindCamera) camNode.rotation = {0, 1, 0, 0};  // half a turn about +Y: looking along +Z
  model.nodes.push_back(camNode);
  tinygltf::Scene scene;
  scene.nodes = {0, 1};
  model.scenes.push_back(scene);
  model.defaultScene = 0;
  model.asset.version = "2.0";
  const fs::path file = quadDir() / name;
  tinygltf::TinyGLTF writer;
  EXPECT_TRUE(writer.WriteGltfSceneToFile(&model, file.string(), false, true, true, false));
  return file;
}

Scene loadQuad(const fs::path& file, glm::vec3 sky, const std::array<fs::path, 6>* faces) {
  Scene s = loadGltfScene(file, {fs::path(PRISM_TEST_DATA) / "tiny_latlong.exr", {}});
  s.environment.file.clear();
  s.environment.color = sky;
  if (faces) s.environment.faces = *faces;
  return s;
}

ImageData renderQuad(const Context& ctx, const Scene& scene, bool reference) {
  RenderSettings s;
  s.width = s.height = 64;
  s.reference = reference;
  s.referenceSamples = 16;
  Renderer r(ctx, scene, s);
  r.renderFrame(0.0, TimingClock::Fenced);
  return r.readHdr();
}

ImageData renderProbeFace(const Context& ctx, CommandRunner& runner, const Scene& scene, uint32_t face) {
  RenderSettings settings;
  settings.width = settings.height = 16;
  Renderer renderer(ctx, scene, settings);
  renderer.renderFrame(0.0, TimingClock::Fenced);
  return readbackImage(ctx, runner, renderer.probe().cube(), ProbePass::kReadyState, 0, face);
}

glm::vec3 meanOverPlane(const ImageData& image, uint32_t face, glm::vec3 origin, int axis, const std::function<bool(glm::vec3)>& inside,
                        int atLeast) {
  const uint32_t n = image.width;
  glm::vec3 sum(0.0f);
  int count = 0;
  for (uint32_t j = 0; j < n; ++j)
    for (uint32_t i = 0; i < n; ++i) {
      const glm::vec3 d = glm::normalize(gpu::cubeDirection(face, (glm::vec2(i, j) + 0.5f) / float(n)));
      if (!(-origin[axis] / d[axis] > 0.0f)) continue;  // the plane is behind this texel's ray
      const glm::vec3 p = origin + d * (-origin[axis] / d[axis]);
      if (!inside(p)) continue;
      sum += glm::vec3(image.at(i, j, 0), image.at(i, j, 1), image.at(i, j, 2));
      ++count;
    }
  EXPECT_GE(count, atLeast) << "texels of face " << face << " that see the region";
  return sum / float(std::max(count, 1));
}

glm::vec3 meanRgb(const ImageData& img, uint32_t x0, uint32_t x1, uint32_t y0, uint32_t y1) {
  glm::vec3 sum(0.0f);
  for (uint32_t y = y0; y < y1; ++y)
    for (uint32_t x = x0; x < x1; ++x) sum += glm::vec3(img.at(x, y, 0), img.at(x, y, 1), img.at(x, y, 2));
  return sum / float((x1 - x0) * (y1 - y0));
}

Halves halves(const ImageData& img) { return {meanRgb(img, 18, 28, 22, 42), meanRgb(img, 36, 46, 22, 42)}; }

}  // namespace prism::test
