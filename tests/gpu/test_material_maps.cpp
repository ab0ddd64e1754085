// glTF's normal, occlusion, transmission and thickness textures against computed expectations, in
// the shading pass, the reference renderer and (the normal texture) the probe render: small files
// the tests write themselves (gltf_quad.h), each exercising one feature.
#include <cmath>
#include <numbers>

#include <glm/gtc/matrix_transform.hpp>

#include "cube_map.h"
#include "gpu/gltf_quad.h"
#include "gpu/gpu_test.h"

using prism::test::GpuTest;
using namespace prism::test;

namespace {

// A sky whose radiance encodes its direction: L(d) = (d + 1) / 2 (linear, in six EXR faces of 64).
// A mirror's reflection direction is then read back from the colour: R = 2 L - 1.
std::array<fs::path, 6> directionSky() {
  constexpr uint32_t n = 64;
  std::array<fs::path, 6> files;
  for (uint32_t face = 0; face < 6; ++face) {
    prism::ImageData img;
    img.width = img.height = n;
    img.channels = 3;
    img.pixels.resize(size_t(n) * n * 3);
    for (uint32_t j = 0; j < n; ++j)
      for (uint32_t i = 0; i < n; ++i) {
        const glm::vec3 d = glm::normalize(prism::gpu::cubeDirection(face, (glm::vec2(i, j) + 0.5f) / float(n)));
        for (uint32_t c = 0; c < 3; ++c) img.at(i, j, c) = 0.5f * (d[int(c)] + 1.0f);
      }
    files[face] = quadDir() / ("direction_sky_" + std::to_string(face) + ".exr");
    prism::writeImage(files[face], img);
  }
  return files;
}

float degrees(float radians) { return radians * 180.0f / std::numbers::pi_v<float>; }
float angleBetween(glm::vec3 a, glm::vec3 b) {
  return degrees(std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)));
}

// The direction a mirror reflected, decoded from what it shows of directionSky.
glm::vec3 decodedDirection(glm::vec3 rgb) { return glm::normalize(2.0f * rgb - 1.0f); }

}  // namespace

TEST_F(GpuTest, NormalTextureTiltsAMirrorsReflectionByItsAngle) {
  // A mirror quad facing +Z (tangent +X, bitangent +Y) whose normal texture holds one texel value,
  // (150, 128, 253) / 255: decoded (2 c - 1), the tangent-space normal tilted 10.2 degrees towards
  // +X. Seen straight on (V = +Z at the image centre) it must reflect R = reflect(-V, n), 20.4
  // degrees off +Z, where the same quad without the texture reflects +Z itself. The sky encodes
  // direction in colour, so R is read off the pixels: within 0.75 degrees, in the shading pass (the
  // probe, 128 texels a face, and the split-sum table at roughness 0), the reference renderer (the
  // sky traced directly) and the probe render (a probe in front of the mirror, looking at it).
  const glm::vec3 texel = glm::vec3(150, 128, 253) / 255.0f;
  const fs::path normalMap = writeHalvesTexture("tilt_normal.png", texel, texel);
  const glm::vec3 n = glm::normalize(2.0f * texel - 1.0f);  // tangent frame = world (X, Y, Z) here
  const glm::vec3 V(0.0f, 0.0f, 1.0f), expected = glm::reflect(-V, n);
  ASSERT_NEAR(angleBetween(expected, V), 20.4f, 0.1f);
  const auto sky = directionSky();
  QuadSpec mirror;
  mirror.metallic = 1.0f;
  mirror.roughness = 0.0f;
  const prism::Scene flat = loadQuad(writeQuad("flat_mirror.gltf", mirror), glm::vec3(0.0f), &sky);
  mirror.textures[size_t(Slot::Normal)] = normalMap;
  const fs::path tiltedFile = writeQuad("tilted_mirror.gltf", mirror);
  const prism::Scene tilted = loadQuad(tiltedFile, glm::vec3(0.0f), &sky);
  ASSERT_TRUE(prism::sceneHasTextures(tilted));
  for (bool reference : {false, true}) {
    SCOPED_TRACE(reference ? "reference renderer" : "shading pass");
    const glm::vec3 got = decodedDirection(meanRgb(renderQuad(*ctx, tilted, reference), 30, 34, 30, 34));
    const glm::vec3 plain = decodedDirection(meanRgb(renderQuad(*ctx, flat, reference), 30, 34, 30, 34));
    EXPECT_LT(angleBetween(got, expected), 0.75f) << "reflected (" << got.x << ", " << got.y << ", " << got.z << ")";
    EXPECT_LT(angleBetween(plain, V), 0.75f) << "without the texture, (" << plain.x << ", " << plain.y << ", " << plain.z << ")";
  }
  // The probe render: a probe 2 in front of the mirror sees it along -Z, at the -Z face's centre.
  prism::Scene probeScene = prism::loadGltfScene(tiltedFile, {fs::path(PRISM_TEST_DATA) / "tiny_latlong.exr", glm::vec3(0, 0, 2)});
  probeScene.environment.file.clear();
  probeScene.environment.faces = sky;
  ASSERT_FALSE(probeScene.objects[0].hero);  // the probe is outside the quad's bounds: the quad is in its view
  const prism::ImageData face = renderProbeFace(*ctx, *runner, probeScene, 5);
  const uint32_t size = face.width;
  const glm::vec3 got = decodedDirection(meanRgb(face, size / 2 - 1, size / 2 + 1, size / 2 - 1, size / 2 + 1));
  EXPECT_LT(angleBetween(got, expected), 0.75f) << "probe render: (" << got.x << ", " << got.y << ", " << got.z << ")";
}

TEST_F(GpuTest, OcclusionTextureScalesIndirectLightByItsStrength) {
  // A rough white dielectric under a white sky and no lights: all it shows is indirect light. Its
  // occlusion texture is 0 on the left half and 1 on the right, at strength 0.5: the left half
  // keeps 1 + 0.5 (0 - 1) = half of what the same quad without the texture shows, the right half
  // all of it (1 % + 1e-4), in the shading pass and the reference.
  const fs::path ao = writeHalvesTexture("occlusion.png", glm::vec3(0.0f), glm::vec3(1.0f));
  QuadSpec q;
  q.baseColor = glm::vec4(0.8f, 0.7f, 0.6f, 1.0f);
  const prism::Scene plain = loadQuad(writeQuad("unoccluded.gltf", q));
  q.textures[size_t(Slot::Occlusion)] = ao;
  q.occlusionStrength = 0.5f;
  const prism::Scene occluded = loadQuad(writeQuad("occluded.gltf", q));
  for (bool reference : {false, true}) {
    SCOPED_TRACE(reference ? "reference renderer" : "shading pass");
    const Halves got = halves(renderQuad(*ctx, occluded, reference)), want = halves(renderQuad(*ctx, plain, reference));
    for (int c = 0; c < 3; ++c) {
      EXPECT_NEAR(got.left[c], 0.5f * want.left[c], 0.005f * want.left[c] + 1e-4f) << "channel " << c;
      EXPECT_NEAR(got.right[c], want.right[c], 0.01f * want.right[c] + 1e-4f) << "channel " << c;
    }
    EXPECT_GT(want.left.r, 0.1f);  // there is light to occlude
  }
}

TEST_F(GpuTest, TransmissionTextureMixesAsTheSpecSays) {
  // KHR_materials_transmission: the surface is transmission x (the BTDF) plus (1 - transmission) x
  // (the diffuse BRDF), so the shaded colour is linear in it. Transmission factor 1 and a texture
  // whose R is 128/255 on the left and 1 on the right: the left half must be the mix, at 128/255,
  // of the same quad with transmission 0 and 1; the right half the quad with transmission 1 (1 % +
  // 1e-4), in the shading pass and the reference. The sky encodes direction, so what is seen
  // through the quad (-Z) and its diffuse light (from +Z) differ.
  const auto sky = directionSky();
  const float t = 128.0f / 255.0f;
  const fs::path map = writeHalvesTexture("transmission.png", glm::vec3(t), glm::vec3(1.0f));
  QuadSpec q;
  q.baseColor = glm::vec4(0.9f, 0.8f, 0.7f, 1.0f);
  q.roughness = 0.0f;
  q.transmission = 0.0f;
  const prism::Scene opaque = loadQuad(writeQuad("transmission0.gltf", q), glm::vec3(0.0f), &sky);
  q.transmission = 1.0f;
  const prism::Scene clear = loadQuad(writeQuad("transmission1.gltf", q), glm::vec3(0.0f), &sky);
  q.textures[size_t(Slot::Transmission)] = map;
  const prism::Scene mapped = loadQuad(writeQuad("transmission_map.gltf", q), glm::vec3(0.0f), &sky);
  for (bool reference : {false, true}) {
    SCOPED_TRACE(reference ? "reference renderer" : "shading pass");
    const Halves got = halves(renderQuad(*ctx, mapped, reference)), zero = halves(renderQuad(*ctx, opaque, reference)),
                 one = halves(renderQuad(*ctx, clear, reference));
    for (int c = 0; c < 3; ++c) {
      const float mix = (1.0f - t) * zero.left[c] + t * one.left[c];
      EXPECT_NEAR(got.left[c], mix, 0.01f * mix + 1e-4f) << "channel " << c;
      EXPECT_NEAR(got.right[c], one.right[c], 0.01f * one.right[c] + 1e-4f) << "channel " << c;
    }
    EXPECT_GT(glm::length(one.left - zero.left), 0.1f * glm::length(zero.left));  // the two lobes differ
  }
}

TEST_F(GpuTest, ThicknessTextureAttenuatesAsBeerLambertSays) {
  // KHR_materials_volume on an open quad (no exit to trace): a slab of the material's thickness,
  // thicknessFactor 1 times the texture's G, 128/255 on the left and 1 on the right; attenuation
  // colour (0.5, 0.25, 0.8) at distance 1; IOR 1 (no refraction, no Fresnel) under a white sky.
  // Beer-Lambert: what comes through is c^(d / cos) of the sky, d the thickness, cos that of the
  // pixel's ray to the slab's normal (the path through a slab with parallel faces), averaged over
  // the same pixels (1 %), in the shading pass and the reference.
  const float d = 128.0f / 255.0f;
  const fs::path map = writeHalvesTexture("thickness.png", glm::vec3(0.0f, d, 0.0f), glm::vec3(0.0f, 1.0f, 0.0f));
  QuadSpec q;
  q.roughness = 0.0f;
  q.ior = 1.0f;
  q.transmission = 1.0f;
  q.thickness = 1.0f;
  q.attenuationColor = glm::vec3(0.5f, 0.25f, 0.8f);
  q.attenuationDistance = 1.0f;
  q.textures[size_t(Slot::Thickness)] = map;
  const prism::Scene s = loadQuad(writeQuad("thickness.gltf", q));
  // The mean of c^(thickness / cos) over the pixels halves() averages (64 x 64, tan of half the
  // field of view 1.25 / 4).
  auto expected = [&](uint32_t x0, uint32_t x1, float thickness, int c) {
    double sum = 0.0;
    for (uint32_t y = 22; y < 42; ++y)
      for (uint32_t x = x0; x < x1; ++x) {
        const double tx = ((x + 0.5) / 32.0 - 1.0) * 1.25 / 4.0, ty = ((y + 0.5) / 32.0 - 1.0) * 1.25 / 4.0;
        sum += std::pow(double(q.attenuationColor[c]), thickness * std::sqrt(1.0 + tx * tx + ty * ty));
      }
    return float(sum / ((x1 - x0) * 20.0));
  };
  for (bool reference : {false, true}) {
    SCOPED_TRACE(reference ? "reference renderer" : "shading pass");
    const Halves got = halves(renderQuad(*ctx, s, reference));
    for (int c = 0; c < 3; ++c) {
      const float left = expected(18, 28, d, c), right = expected(36, 46, 1.0f, c);
      EXPECT_NEAR(got.left[c], left, 0.01f * left) << "channel " << c;
      EXPECT_NEAR(got.right[c], right, 0.01f * right) << "channel " << c;
    }
  }
}

TEST_F(GpuTest, OrthographicCameraSeesParallelRays) {
  // glTF's orthographic camera, ymag 2, 4 in front of a mirror quad [-1, 1]^2: the quad covers the
  // middle half of the 64 x 64 image exactly (pixels 16..47 both ways: the sky at 14 and 49), and
  // since every ray is parallel (V = +Z everywhere) the flat mirror shows the one direction +Z
  // across all of it (within 0.75 degrees), in the shading pass and the reference.
  const auto sky = directionSky();
  QuadSpec mirror;
  mirror.metallic = 1.0f;
  mirror.roughness = 0.0f;
  mirror.orthographicYmag = 2.0f;
  const prism::Scene s = loadQuad(writeQuad("ortho_mirror.gltf", mirror), glm::vec3(0.0f), &sky);
  ASSERT_TRUE(s.camera.orthographic);
  for (bool reference : {false, true}) {
    SCOPED_TRACE(reference ? "reference renderer" : "shading pass");
    const prism::ImageData img = renderQuad(*ctx, s, reference);
    for (uint32_t y : {17u, 32u, 46u})
      for (uint32_t x : {17u, 24u, 32u, 40u, 46u}) {
        const glm::vec3 d = decodedDirection(meanRgb(img, x, x + 1, y, y + 1));
        EXPECT_LT(angleBetween(d, glm::vec3(0, 0, 1)), 0.75f) << "pixel (" << x << ", " << y << ")";
      }
    // Outside the quad the sky straight ahead: the direction the camera looks along, -Z.
    for (uint32_t x : {14u, 49u}) {
      const glm::vec3 d = decodedDirection(meanRgb(img, x, x + 1, 32, 33));
      EXPECT_LT(angleBetween(d, glm::vec3(0, 0, -1)), 2.0f) << "pixel (" << x << ", 32)";
    }
  }
}

TEST_F(GpuTest, SpecularFactorZeroLeavesLambertAlone) {
  // KHR_materials_specular's factor 0 takes the dielectric's specular lobe away, and with it the
  // Fresnel share of the diffuse: a rough (0.5) dielectric of base colour (0.8, 0.6, 0.4) under a
  // white sky of radiance 1 then shows exactly its base colour (Lambert: E / pi = 1), within 1 %, in
  // the shading pass and the reference; without the extension it shows more than that (its lobe).
  QuadSpec q;
  q.baseColor = glm::vec4(0.8f, 0.6f, 0.4f, 1.0f);
  q.roughness = 0.5f;
  const prism::Scene plain = loadQuad(writeQuad("specular_default.gltf", q));
  q.specular = 0.0f;
  const prism::Scene none = loadQuad(writeQuad("specular_zero.gltf", q));
  for (bool reference : {false, true}) {
    SCOPED_TRACE(reference ? "reference renderer" : "shading pass");
    const glm::vec3 got = meanRgb(renderQuad(*ctx, none, reference), 26, 38, 26, 38);
    const glm::vec3 with = meanRgb(renderQuad(*ctx, plain, reference), 26, 38, 26, 38);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], q.baseColor[c], 0.01f * q.baseColor[c]) << "channel " << c;
    // Without it: F x 1 + (1 - F) x base, 0.04 + 0.96 x 0.4 on blue, 6 % above its base colour.
    EXPECT_GT(with.b, 1.03f * q.baseColor.b) << "the lobe is there without the extension";
  }
}

TEST_F(GpuTest, SpecularColorTintsTheReflectionAtItsF0) {
  // A black smooth dielectric (IOR 1.5, F0 0.04) with specularColorFactor (1, 0.5, 0.25), seen
  // straight on under a white sky: all it shows is its reflection, F0 x the colour = (0.04, 0.02,
  // 0.01) at normal incidence (the extension's min(F0 x colour, 1)), within 2 %, in the shading
  // pass and the reference.
  QuadSpec q;
  q.baseColor = glm::vec4(0.0f, 0.0f, 0.0f, 1.0f);
  q.roughness = 0.0f;
  q.ior = 1.5f;
  q.specular = 1.0f;
  q.specularColor = glm::vec3(1.0f, 0.5f, 0.25f);
  const prism::Scene s = loadQuad(writeQuad("specular_color.gltf", q));
  const glm::vec3 want = 0.04f * q.specularColor;
  for (bool reference : {false, true}) {
    SCOPED_TRACE(reference ? "reference renderer" : "shading pass");
    const glm::vec3 got = meanRgb(renderQuad(*ctx, s, reference), 30, 34, 30, 34);
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], 0.02f * want[c]) << "channel " << c;
  }
}
