// glTF base colour textures, in the shading pass and the reference renderer, against computed
// expectations: a quad whose texture is two flat colours must show, on each half, what the same
// quad with that colour as its baseColorFactor shows; wrap modes place the texels as glTF says;
// images that cannot be decoded are clear errors.
#include <tiny_gltf.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <string>

#include "frame/renderer.h"
#include "gpu/gpu_test.h"
#include "io/image_io.h"
#include "scene/scene.h"

using prism::test::GpuTest;
namespace fs = std::filesystem;

namespace {

const fs::path kDir = fs::temp_directory_path() / "prism_texture_test";

// Two sRGB 8-bit colours, left and right halves of an 8 x 8 texture.
constexpr float kLeft[3] = {200 / 255.0f, 40 / 255.0f, 30 / 255.0f}, kRight[3] = {20 / 255.0f, 180 / 255.0f, 90 / 255.0f};

fs::path writeTexture(const std::string& name = "halves.png", const float* left = kLeft, const float* right = kRight) {
  prism::ImageData img;
  img.width = img.height = 8;
  img.channels = 4;
  img.pixels.resize(8 * 8 * 4);
  for (uint32_t y = 0; y < 8; ++y)
    for (uint32_t x = 0; x < 8; ++x)
      for (uint32_t c = 0; c < 4; ++c) img.at(x, y, c) = c == 3 ? 1.0f : (x < 4 ? left[c] : right[c]);
  fs::create_directories(kDir);
  const fs::path file = kDir / name;
  prism::writeImage(file, img);  // PNG: 8-bit values as given (the file is sRGB-encoded by meaning)
  return file;
}

float srgbToLinear(float v) { return v <= 0.04045f ? v / 12.92f : std::pow((v + 0.055f) / 1.055f, 2.4f); }

// A quad [-1, 1]^2 in z = 0 facing +Z with texture coordinates u = (x + 1) / 2 * uScale and
// v = (1 - y) / 2 (glTF: v down), its material's base colour `factor`, textured by `image` unless
// empty, with sampler wrap mode `wrapS`.
enum class Slot { BaseColor, Emissive, MetallicRoughness };

struct Factors {
  float metallic = 0.0f, roughness = 1.0f;
  glm::vec3 emissive{0.0f};
};

fs::path writeQuad(const std::string& name, glm::vec3 factor, const fs::path& image, float uScale = 1.0f,
                   int wrapS = TINYGLTF_TEXTURE_WRAP_REPEAT, glm::vec2 offset = glm::vec2(0.0f), Slot slot = Slot::BaseColor,
                   Factors factors = {}) {
  tinygltf::Model model;
  const float positions[] = {-1, -1, 0, 1, -1, 0, 1, 1, 0, -1, 1, 0};
  const float uvs[] = {0, 1, uScale, 1, uScale, 0, 0, 0};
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
  tinygltf::Material m;
  m.pbrMetallicRoughness.baseColorFactor = {factor.r, factor.g, factor.b, 1.0};
  m.pbrMetallicRoughness.metallicFactor = factors.metallic;
  m.pbrMetallicRoughness.roughnessFactor = factors.roughness;
  m.emissiveFactor = {factors.emissive.r, factors.emissive.g, factors.emissive.b};
  tinygltf::TextureInfo& info = slot == Slot::BaseColor ? m.pbrMetallicRoughness.baseColorTexture
                                : slot == Slot::Emissive ? m.emissiveTexture
                                                         : m.pbrMetallicRoughness.metallicRoughnessTexture;
  if (!image.empty()) {
    tinygltf::Image img;
    img.uri = image.filename().string();
    model.images.push_back(img);
    tinygltf::Sampler s;
    s.wrapS = wrapS;
    s.wrapT = TINYGLTF_TEXTURE_WRAP_REPEAT;
    model.samplers.push_back(s);
    tinygltf::Texture t;
    t.source = 0;
    t.sampler = 0;
    model.textures.push_back(t);
    info.index = 0;
    if (offset != glm::vec2(0.0f)) {
      tinygltf::Value::Object transform;
      transform["offset"] = tinygltf::Value(tinygltf::Value::Array{tinygltf::Value(double(offset.x)), tinygltf::Value(double(offset.y))});
      info.extensions["KHR_texture_transform"] = tinygltf::Value(transform);
      model.extensionsUsed.push_back("KHR_texture_transform");
    }
  }
  model.materials.push_back(m);
  tinygltf::Primitive p;
  p.attributes["POSITION"] = pos;
  p.attributes["TEXCOORD_0"] = uv;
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
  model.cameras.push_back(cam);
  tinygltf::Node camNode;
  camNode.camera = 0;
  camNode.translation = {0, 0, 4};
  model.nodes.push_back(camNode);
  tinygltf::Scene scene;
  scene.nodes = {0, 1};
  model.scenes.push_back(scene);
  model.defaultScene = 0;
  model.asset.version = "2.0";
  fs::create_directories(kDir);
  const fs::path file = kDir / name;
  tinygltf::TinyGLTF writer;
  EXPECT_TRUE(writer.WriteGltfSceneToFile(&model, file.string(), false, true, true, false));
  return file;
}

// The scene lit by a constant sky (white by default, so the expectation does not depend on where a
// texel is).
prism::Scene load(const fs::path& file, glm::vec3 sky = glm::vec3(1.0f)) {
  prism::Scene s = prism::loadGltfScene(file, {fs::path(PRISM_TEST_DATA) / "tiny_latlong.exr", {}});
  s.environment.file.clear();
  s.environment.color = sky;
  return s;
}

prism::ImageData render(const prism::Context& ctx, const prism::Scene& scene, bool reference) {
  prism::RenderSettings s;
  s.width = s.height = 64;
  s.reference = reference;
  s.referenceSamples = 16;  // (the same sample pattern in every render compared: noise cancels)
  prism::Renderer r(ctx, scene, s);
  r.renderFrame(0.0, prism::TimingClock::Fenced);
  return r.readHdr();
}

// The mean rgb over a box of pixels.
glm::vec3 mean(const prism::ImageData& img, uint32_t x0, uint32_t x1, uint32_t y0, uint32_t y1) {
  glm::vec3 sum(0.0f);
  for (uint32_t y = y0; y < y1; ++y)
    for (uint32_t x = x0; x < x1; ++x) sum += glm::vec3(img.at(x, y, 0), img.at(x, y, 1), img.at(x, y, 2));
  return sum / float((x1 - x0) * (y1 - y0));
}

// The quad's left and right halves (away from the middle and the rims): mean rgb of each.
struct Halves {
  glm::vec3 left, right;
};
Halves halves(const prism::ImageData& img) { return {mean(img, 18, 28, 22, 42), mean(img, 36, 46, 22, 42)}; }

// `textured` renders, on its left half, as `leftScene` does there and on its right as `rightScene`
// (1 % + 1e-4 per channel), in the shading pass and in the reference; returns the halves of both.
void expectHalvesMatch(const prism::Context& ctx, const prism::Scene& textured, const prism::Scene& leftScene,
                       const prism::Scene& rightScene, bool reference, Halves& got, Halves& want) {
  got = halves(render(ctx, textured, reference));
  want = {halves(render(ctx, leftScene, reference)).left, halves(render(ctx, rightScene, reference)).right};
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(got.left[c], want.left[c], 0.01f * want.left[c] + 1e-4f) << "left half, channel " << c;
    EXPECT_NEAR(got.right[c], want.right[c], 0.01f * want.right[c] + 1e-4f) << "right half, channel " << c;
  }
}

}  // namespace

TEST_F(GpuTest, TexturedQuadShowsItsTexelsAsItsFactorWould) {
  // The quad spans pixels 6.4..57.6 of 64 both ways (half its height over tan of half the field of
  // view, 1 / 1.25, at 4 units); its left half shows the texture's left
  // colour, its right half the right one. Each half is compared with the same quad untextured,
  // its baseColorFactor the linear value of that colour, in the shading pass and in the reference.
  // Tolerance 1 % relative: 8-bit sRGB decoding by the device against the exact decode here.
  const fs::path texture = writeTexture();
  const prism::Scene textured = load(writeQuad("textured.gltf", glm::vec3(1.0f), texture));
  const glm::vec3 left(srgbToLinear(kLeft[0]), srgbToLinear(kLeft[1]), srgbToLinear(kLeft[2]));
  const glm::vec3 right(srgbToLinear(kRight[0]), srgbToLinear(kRight[1]), srgbToLinear(kRight[2]));
  const prism::Scene plainLeft = load(writeQuad("left.gltf", left, {}));
  const prism::Scene plainRight = load(writeQuad("right.gltf", right, {}));
  ASSERT_TRUE(prism::sceneHasTextures(textured));
  ASSERT_FALSE(prism::sceneHasTextures(plainLeft));
  for (bool reference : {false, true}) {
    SCOPED_TRACE(reference ? "reference renderer" : "shading pass");
    Halves got, want;
    expectHalvesMatch(*ctx, textured, plainLeft, plainRight, reference, got, want);
    // And the halves do differ: the texture is really read.
    EXPECT_GT(got.left.r, 2.0f * got.right.r);
    EXPECT_GT(got.right.g, 2.0f * got.left.g);
  }
}

TEST_F(GpuTest, TextureWrapModesPlaceTexelsAsGltfSays) {
  // u runs 0..2 across the quad. Repeat: the texture twice, so the quad's second quarter shows the
  // right colour; clamp to edge: u > 1 keeps the edge texel (right colour) over the whole right half,
  // and the second quarter (u 0.5..1) is right-coloured too; mirrored repeat: the third quarter
  // (u 1..1.5) mirrors back to the right colour, the last (u 1.5..2) to the left.
  const fs::path texture = writeTexture();
  auto quarters = [&](int wrap) {
    const prism::ImageData img = render(*ctx, load(writeQuad("wrap" + std::to_string(wrap) + ".gltf", glm::vec3(1.0f), texture, 2.0f, wrap)), false);
    // The quad spans 6.4..57.6: quarters of 12.8 pixels, sampled in their middle 4.
    std::array<float, 4> redness{};
    for (int q = 0; q < 4; ++q) {
      const uint32_t x0 = uint32_t(6.4 + q * 12.8 + 4.4);
      const glm::vec3 c = mean(img, x0, x0 + 4, 26, 38);
      redness[size_t(q)] = c.r / std::max(c.g, 1e-6f);
    }
    return redness;
  };
  const auto repeat = quarters(TINYGLTF_TEXTURE_WRAP_REPEAT), clamp = quarters(TINYGLTF_TEXTURE_WRAP_CLAMP_TO_EDGE),
             mirror = quarters(TINYGLTF_TEXTURE_WRAP_MIRRORED_REPEAT);
  auto isLeft = [](float redness) { return redness > 2.0f; };
  EXPECT_TRUE(isLeft(repeat[0]) && !isLeft(repeat[1]) && isLeft(repeat[2]) && !isLeft(repeat[3]));
  EXPECT_TRUE(isLeft(clamp[0]) && !isLeft(clamp[1]) && !isLeft(clamp[2]) && !isLeft(clamp[3]));
  EXPECT_TRUE(isLeft(mirror[0]) && !isLeft(mirror[1]) && !isLeft(mirror[2]) && isLeft(mirror[3]));
}

TEST_F(GpuTest, UndecodableTextureIsAClearError) {
  fs::create_directories(kDir);
  {  // PNG's signature, then nothing a decoder can use
    std::FILE* f = std::fopen((kDir / "broken.png").c_str(), "wb");
    std::fputs("\x89PNG\r\n\x1a\n this is not the rest of a PNG file", f);
    std::fclose(f);
  }
  const prism::Scene s = load(writeQuad("broken.gltf", glm::vec3(1.0f), kDir / "broken.png"));
  try {
    render(*ctx, s, false);
    FAIL() << "an undecodable texture rendered";
  } catch (const prism::Error& e) {
    EXPECT_NE(std::string(e.what()).find("broken.gltf: images[0] (broken.png)"), std::string::npos) << e.what();
  }
  // A texture whose file is missing: the glTF file cannot be read, and the message says which.
  fs::remove(kDir / "gone.png");
  try {
    load(writeQuad("gone.gltf", glm::vec3(1.0f), kDir / "gone.png"));
    FAIL() << "a missing texture loaded";
  } catch (const prism::Error& e) {
    EXPECT_NE(std::string(e.what()).find("gone.gltf"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("gone.png"), std::string::npos) << e.what();
  }
}

TEST_F(GpuTest, TextureTransformOffsetMovesTheTexels) {
  // KHR_texture_transform's offset (0.5, 0) with repeat moves the texture half a width: the quad's
  // left half shows the texture's right colour and the other way round, in the shading pass and in
  // the reference renderer.
  const fs::path texture = writeTexture();
  const prism::Scene moved = load(writeQuad("offset.gltf", glm::vec3(1.0f), texture, 1.0f, TINYGLTF_TEXTURE_WRAP_REPEAT,
                                            glm::vec2(0.5f, 0.0f)));
  for (bool reference : {false, true}) {
    SCOPED_TRACE(reference ? "reference renderer" : "shading pass");
    const auto [left, right] = halves(render(*ctx, moved, reference));
    EXPECT_GT(left.g, 2.0f * left.r) << "the left half shows the right colour";
    EXPECT_GT(right.r, 2.0f * right.g) << "the right half shows the left colour";
  }
}

TEST_F(GpuTest, EmissiveTextureGivesItsTexelsUnderNoLight) {
  // A black quad (base colour 0) under a black sky, emissive factor 1 and the two-colour texture as
  // its emissiveTexture: what leaves it is the texture's colour in linear light, in the shading pass
  // and the reference. Tolerance 3 %: the device's 8-bit sRGB decode (lavapipe's is an approximation:
  // measured 1.9 % low at 30/255; the other five values here, 20 to 200/255, within 1 % + 1e-4).
  const fs::path texture = writeTexture();
  Factors f;
  f.emissive = glm::vec3(1.0f);
  const prism::Scene s = load(writeQuad("emissive.gltf", glm::vec3(0.0f), texture, 1.0f, TINYGLTF_TEXTURE_WRAP_REPEAT,
                                        glm::vec2(0.0f), Slot::Emissive, f),
                              glm::vec3(0.0f));
  for (bool reference : {false, true}) {
    SCOPED_TRACE(reference ? "reference renderer" : "shading pass");
    const auto [left, right] = halves(render(*ctx, s, reference));
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(left[c], srgbToLinear(kLeft[c]), 0.03f * srgbToLinear(kLeft[c])) << "channel " << c;
      EXPECT_NEAR(right[c], srgbToLinear(kRight[c]), 0.03f * srgbToLinear(kRight[c])) << "channel " << c;
    }
  }
}

TEST_F(GpuTest, MetallicRoughnessTextureScalesItsFactors) {
  // A linear data texture, B = metallic and G = roughness: left half (G 1, B 1), right half (G 1,
  // B 0), on a quad with metallic and roughness factors 1 and a reddish base colour, under a white
  // sky. Each half must match the untextured quad with metallic 1 (left) or 0 (right), roughness 1:
  // data, so no sRGB decoding (255 is 1 exactly).
  const float metal[3] = {0.0f, 1.0f, 1.0f}, dielectric[3] = {0.0f, 1.0f, 0.0f};
  const fs::path texture = writeTexture("mr.png", metal, dielectric);
  const glm::vec3 base(0.8f, 0.3f, 0.2f);
  Factors ones;
  ones.metallic = 1.0f;
  const prism::Scene mapped = load(writeQuad("mr.gltf", base, texture, 1.0f, TINYGLTF_TEXTURE_WRAP_REPEAT, glm::vec2(0.0f),
                                             Slot::MetallicRoughness, ones));
  const prism::Scene metallic = load(writeQuad("metal.gltf", base, {}, 1.0f, TINYGLTF_TEXTURE_WRAP_REPEAT, glm::vec2(0.0f),
                                               Slot::BaseColor, ones));
  const prism::Scene plain = load(writeQuad("plain.gltf", base, {}));
  for (bool reference : {false, true}) {
    SCOPED_TRACE(reference ? "reference renderer" : "shading pass");
    Halves got, want;
    expectHalvesMatch(*ctx, mapped, metallic, plain, reference, got, want);
    EXPECT_GT(std::abs(want.left.b - want.right.b), 0.05f * want.right.b) << "metal and dielectric differ (else the test shows nothing)";
  }
}

