// glTF base colour textures, in the shading pass and the reference renderer, against computed
// expectations: a quad whose texture is two flat colours must show, on each half, what the same
// quad with that colour as its baseColorFactor shows; wrap modes place the texels as glTF says;
// images that cannot be decoded are clear errors. (The quads: gltf_quad.h.)
#include <cmath>
#include <cstdio>
#include <string>

#include "gpu/gltf_quad.h"
#include "gpu/gpu_test.h"
#include "io/image_compare.h"
#include "io/paths.h"
#include "passes/reference_pass.h"

using prism::test::GpuTest;
using namespace prism::test;

namespace {

// Two sRGB 8-bit colours, left and right halves of an 8 x 8 texture.
const glm::vec3 kLeft(200 / 255.0f, 40 / 255.0f, 30 / 255.0f), kRight(20 / 255.0f, 180 / 255.0f, 90 / 255.0f);

fs::path writeTexture(const std::string& name = "halves.png", glm::vec3 left = kLeft, glm::vec3 right = kRight) {
  return writeHalvesTexture(name, left, right);
}

// A quad of base colour `factor`, textured in `slot` by `image` unless empty.
QuadSpec quad(glm::vec3 factor, const fs::path& image = {}, Slot slot = Slot::BaseColor) {
  QuadSpec q;
  q.baseColor = glm::vec4(factor, 1.0f);
  q.textures[size_t(slot)] = image;
  return q;
}

prism::Scene load(const fs::path& file, glm::vec3 sky = glm::vec3(1.0f)) { return loadQuad(file, sky); }
prism::ImageData render(const prism::Context& ctx, const prism::Scene& scene, bool reference) {
  return renderQuad(ctx, scene, reference);
}
glm::vec3 mean(const prism::ImageData& img, uint32_t x0, uint32_t x1, uint32_t y0, uint32_t y1) { return meanRgb(img, x0, x1, y0, y1); }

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
  const prism::Scene textured = load(writeQuad("textured.gltf", quad(glm::vec3(1.0f), texture)));
  const glm::vec3 left = srgbToLinear(kLeft), right = srgbToLinear(kRight);
  const prism::Scene plainLeft = load(writeQuad("left.gltf", quad(left)));
  const prism::Scene plainRight = load(writeQuad("right.gltf", quad(right)));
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
    QuadSpec q = quad(glm::vec3(1.0f), texture);
    q.uScale = 2.0f;
    q.wrapS = wrap;
    const prism::ImageData img = render(*ctx, load(writeQuad("wrap" + std::to_string(wrap) + ".gltf", q)), false);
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

TEST_F(GpuTest, NearestMagnificationKeepsTexelsWhole) {
  // The 8 x 8 two-colour texture on the quad (a texel is 6.4 pixels): with the sampler's
  // magFilter NEAREST the column just left of the middle (pixel 30, u = 0.471, texel 3 of 8) shows
  // the left colour whole and the one just right (pixel 33, u = 0.529) the right one, as the
  // untextured quads of those colours do (1 % + 1e-4); with LINEAR (the default) pixel 30 is a
  // blend a quarter of the way to the right colour. Shading pass and reference.
  const fs::path texture = writeTexture();
  QuadSpec nearest = quad(glm::vec3(1.0f), texture), linear = nearest;
  nearest.magFilter = TINYGLTF_TEXTURE_FILTER_NEAREST;
  const prism::Scene sharp = load(writeQuad("nearest.gltf", nearest)), smooth = load(writeQuad("linear.gltf", linear));
  const prism::Scene plainLeft = load(writeQuad("nearest_left.gltf", quad(srgbToLinear(kLeft))));
  const prism::Scene plainRight = load(writeQuad("nearest_right.gltf", quad(srgbToLinear(kRight))));
  for (bool reference : {false, true}) {
    SCOPED_TRACE(reference ? "reference renderer" : "shading pass");
    const prism::ImageData a = render(*ctx, sharp, reference), b = render(*ctx, smooth, reference);
    const glm::vec3 left = mean(render(*ctx, plainLeft, reference), 30, 31, 26, 38),
                    right = mean(render(*ctx, plainRight, reference), 33, 34, 26, 38);
    const glm::vec3 justLeft = mean(a, 30, 31, 26, 38), justRight = mean(a, 33, 34, 26, 38), blended = mean(b, 30, 31, 26, 38);
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(justLeft[c], left[c], 0.01f * left[c] + 1e-4f) << "channel " << c;
      EXPECT_NEAR(justRight[c], right[c], 0.01f * right[c] + 1e-4f) << "channel " << c;
    }
    EXPECT_GT(std::abs(blended.g - left.g), 0.1f * std::abs(right.g - left.g)) << "linear filtering blends there";
  }
}

TEST_F(GpuTest, NearestMinificationSamplesOneTexelUnmipped) {
  // The two-colour texture repeated 16 times each way across the quad (128 texels over 51 pixels:
  // about 2.5 texels a pixel; both ways, as the reference's ray cones are isotropic, their width
  // the geometric mean of the two axes' rates). minFilter NEAREST reads one texel of the full-size image per pixel, so every
  // pixel is one of the two colours whole (aliased, as asked); the default trilinear filter blends
  // mips, so pixels fall between them. Counted along the middle row, shading pass and reference:
  // with NEAREST no pixel is more than 2 % (of the colours' distance) from one of them; with
  // trilinear most are.
  const fs::path texture = writeTexture();
  QuadSpec nearest = quad(glm::vec3(1.0f), texture), trilinear = nearest;
  nearest.uScale = trilinear.uScale = nearest.vScale = trilinear.vScale = 16.0f;
  nearest.minFilter = TINYGLTF_TEXTURE_FILTER_NEAREST;
  const prism::Scene aliased = load(writeQuad("min_nearest.gltf", nearest)), filtered = load(writeQuad("min_trilinear.gltf", trilinear));
  const prism::Scene plainLeft = load(writeQuad("min_left.gltf", quad(srgbToLinear(kLeft))));
  const prism::Scene plainRight = load(writeQuad("min_right.gltf", quad(srgbToLinear(kRight))));
  for (bool reference : {false, true}) {
    SCOPED_TRACE(reference ? "reference renderer" : "shading pass");
    // The two colours as the quad shows them (lit: its Fresnel share added), at the same pixels.
    const prism::ImageData left = render(*ctx, plainLeft, reference), right = render(*ctx, plainRight, reference);
    auto inBetween = [&](const prism::ImageData& img) {
      int n = 0;
      for (uint32_t x = 10; x < 54; ++x) {
        const float l = left.at(x, 32, 1), r = right.at(x, 32, 1), f = (img.at(x, 32, 1) - l) / (r - l);
        n += f > 0.02f && f < 0.98f;
      }
      return n;
    };
    EXPECT_EQ(inBetween(render(*ctx, aliased, reference)), 0);
    EXPECT_GT(inBetween(render(*ctx, filtered, reference)), 22);
  }
}

TEST_F(GpuTest, UndecodableTextureIsAClearError) {
  const fs::path kDir = quadDir();
  {  // PNG's signature, then nothing a decoder can use
    std::FILE* f = std::fopen((kDir / "broken.png").c_str(), "wb");
    std::fputs("\x89PNG\r\n\x1a\n this is not the rest of a PNG file", f);
    std::fclose(f);
  }
  const prism::Scene s = load(writeQuad("broken.gltf", quad(glm::vec3(1.0f), kDir / "broken.png")));
  try {
    render(*ctx, s, false);
    FAIL() << "an undecodable texture rendered";
  } catch (const prism::Error& e) {
    EXPECT_NE(std::string(e.what()).find("broken.gltf: images[0] (broken.png)"), std::string::npos) << e.what();
  }
  // A texture whose file is missing: the glTF file cannot be read, and the message says which.
  fs::remove(kDir / "gone.png");
  try {
    load(writeQuad("gone.gltf", quad(glm::vec3(1.0f), kDir / "gone.png")));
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
  QuadSpec q = quad(glm::vec3(1.0f), texture);
  q.offset = glm::vec2(0.5f, 0.0f);
  const prism::Scene moved = load(writeQuad("offset.gltf", q));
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
  QuadSpec q = quad(glm::vec3(0.0f), texture, Slot::Emissive);
  q.emissive = glm::vec3(1.0f);
  const prism::Scene s = load(writeQuad("emissive.gltf", q), glm::vec3(0.0f));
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
  const fs::path texture = writeTexture("mr.png", glm::vec3(0.0f, 1.0f, 1.0f), glm::vec3(0.0f, 1.0f, 0.0f));
  const glm::vec3 base(0.8f, 0.3f, 0.2f);
  QuadSpec mapped = quad(base, texture, Slot::MetallicRoughness), metal = quad(base);
  mapped.metallic = metal.metallic = 1.0f;
  const prism::Scene textured = load(writeQuad("mr.gltf", mapped));
  const prism::Scene metallic = load(writeQuad("metal.gltf", metal));
  const prism::Scene plain = load(writeQuad("plain.gltf", quad(base)));
  for (bool reference : {false, true}) {
    SCOPED_TRACE(reference ? "reference renderer" : "shading pass");
    Halves got, want;
    expectHalvesMatch(*ctx, textured, metallic, plain, reference, got, want);
    EXPECT_GT(std::abs(want.left.b - want.right.b), 0.05f * want.right.b) << "metal and dielectric differ (else the test shows nothing)";
  }
}


TEST_F(GpuTest, ShadingPassAgreesWithTheReferenceOnTheTexturedSample) {
  // The Khronos Box Textured sample as shipped (assets/models), seen by its own camera at 96 x 96,
  // under a uniform sky (radiance 0.5) and a directional light: the shading pass (probe, split
  // sum, SH irradiance, the texture's LOD from pixel derivatives) against the reference renderer
  // (traced, gathered with 64 rays per lobe, the texture's LOD from ray cones), on the box's own
  // pixels. (A uniform sky: under an HDR with small bright sources 64 rays per lobe are not a
  // converged reference, issue 15.) The same box without its texture is measured too: the two
  // renderers share one material model (scene.glsl's surfaceModel), so without the texture they
  // agree (factor-only 0.011 before the model was shared: the reference's rough dielectric lost
  // energy at the rim; 0.0000 since). Measured 2026-12-17: textured 0.030 (0.044 before the shared
  // model, 0.038 before the sampler's own filter, NEAREST_MIPMAP_LINEAR, was honoured); what the
  // texture adds lies on the logo's edges (the diff
  // image is lines along them), where the two renderers choose the texture's LOD differently: the
  // raster from pixel derivatives, the reference from a ray cone (one isotropic width). Scaling the
  // cone by 0.5 or 2 made it worse (0.044, 0.074 against 0.038, trilinear), so the cone's width is
  // right and the rest is the filters' shapes. Bounds: the texture adds at most 0.045 and the whole
  // stays within 0.06 (the texture shifted by a quarter of its width in the reference: 0.271).
  const fs::path box = prism::assetDirectory() / "models" / "BoxTextured" / "BoxTextured.glb";
  prism::Scene textured = prism::loadGltfScene(box, {fs::path(PRISM_TEST_DATA) / "tiny_latlong.exr", {}});
  textured.environment.file.clear();
  textured.environment.color = glm::vec3(0.5f);
  prism::Light sun;
  sun.direction = glm::normalize(glm::vec3(-0.3f, -1.0f, -0.5f));
  sun.intensity = 2.0f;
  textured.lights = {sun};
  const prism::Scene plain = prism::factorOnly(textured);
  ASSERT_TRUE(prism::sceneHasTextures(textured));
  ASSERT_FALSE(prism::sceneHasTextures(plain));
  // The shading pass of `s` against the reference of `ref` (by default the same scene).
  auto error = [&](const prism::Scene& s, const prism::Scene* ref = nullptr) {
    prism::ImageData display[2], hdr[2];
    for (int reference = 0; reference < 2; ++reference) {
      prism::RenderSettings rs;
      rs.width = rs.height = 96;
      rs.reference = reference == 1;
      rs.referenceSamples = 64;
      prism::Renderer r(*ctx, reference == 1 && ref ? *ref : s, rs);
      r.renderFrame(0.0, prism::TimingClock::Fenced);
      hdr[reference] = r.readHdr();
      display[reference] = r.readDisplay();
    }
    const std::vector<uint8_t> mask = prism::ReferencePass::objectMask(hdr[1], 0);
    size_t covered = 0;
    for (uint8_t m : mask) covered += m;
    EXPECT_GT(covered, 96u * 96u / 10u) << "the box covers a tenth of the image at least";
    return prism::compareImages(display[0], display[1], 0.0, mask).rmse;
  };
  prism::Scene shifted = textured;  // the texture a quarter of its width off, in the reference only
  shifted.materials[0].baseColorTexture.transformS.z += 0.25f;
  const double withTexture = error(textured), without = error(plain), misplaced = error(textured, &shifted);
  std::printf("BoxTextured, shading pass against the reference, display RMSE on the box: textured %.4f, factor-only %.4f, "
              "texture a quarter off %.4f\n",
              withTexture, without, misplaced);
  EXPECT_LT(without, 0.005) << "one material model: the untextured box alike in both renderers";
  EXPECT_LT(withTexture, without + 0.045);
  EXPECT_LT(withTexture, 0.06);
  EXPECT_GT(misplaced, without + 0.1) << "the bounds would not see a misplaced texture";
}
