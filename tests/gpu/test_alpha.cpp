// glTF's alphaMode (MASK, BLEND), doubleSided and COLOR_0 against computed expectations, in the
// shading pass, the reference renderer and the probe render: small files the tests write
// themselves (gltf_quad.h).
#include <cmath>

#include "gpu/gltf_quad.h"
#include "gpu/gpu_test.h"

using prism::test::GpuTest;
using namespace prism::test;

namespace {

const glm::vec3 kSky(0.2f, 0.4f, 0.6f);

// A red quad that glows (emissive), so that it is far from the sky whatever light it gets.
QuadSpec glowingQuad() {
  QuadSpec q;
  q.baseColor = glm::vec4(0.9f, 0.1f, 0.1f, 1.0f);
  q.emissive = glm::vec3(1.0f, 0.2f, 0.1f);
  return q;
}

// What a probe 2 in front of the quad (at (0, 0, 2)) sees of it, through its -Z face: the mean of
// the texels whose ray meets z = 0 at x in [x0, x1], |y| < 0.4.
glm::vec3 probeSees(const prism::Context& ctx, prism::CommandRunner& runner, const fs::path& file, float x0, float x1) {
  prism::Scene s = prism::loadGltfScene(file, {fs::path(PRISM_TEST_DATA) / "tiny_latlong.exr", glm::vec3(0, 0, 2)});
  s.environment.file.clear();
  s.environment.color = kSky;
  return meanOverPlane(renderProbeFace(ctx, runner, s, 5), 5, glm::vec3(0, 0, 2), 2,
                       [&](glm::vec3 p) { return p.x >= x0 && p.x <= x1 && std::abs(p.y) <= 0.4f; }, 21);
}

void expectNear(glm::vec3 got, glm::vec3 want, float relative, const char* what) {
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(got[c], want[c], relative * want[c] + 1e-4f) << what << ", channel " << c;
}

}  // namespace

TEST_F(GpuTest, MaskDiscardsBelowTheCutoff) {
  // alphaMode MASK, cutoff 0.5, the base colour texture's alpha 0.4 on the left half and 0.6 on
  // the right: the left half is not there (the sky shows, exactly), the right one is the quad as
  // if it were opaque (1 % + 1e-4), in the shading pass, the reference and the probe render.
  const fs::path texture = writeHalvesTexture("mask.png", glm::vec3(1.0f), glm::vec3(1.0f), 102 / 255.0f, 153 / 255.0f);
  QuadSpec q = glowingQuad();
  q.textures[size_t(Slot::BaseColor)] = texture;
  const fs::path opaqueFile = writeQuad("mask_opaque.gltf", q);
  q.alphaMode = "MASK";
  q.alphaCutoff = 0.5f;
  const fs::path maskedFile = writeQuad("mask.gltf", q);
  const prism::Scene opaque = loadQuad(opaqueFile, kSky), masked = loadQuad(maskedFile, kSky);
  for (bool reference : {false, true}) {
    SCOPED_TRACE(reference ? "reference renderer" : "shading pass");
    const Halves got = halves(renderQuad(*ctx, masked, reference)), full = halves(renderQuad(*ctx, opaque, reference));
    expectNear(got.left, kSky, 1e-3f, "left half: the sky");
    expectNear(got.right, full.right, 0.01f, "right half: the quad");
    EXPECT_GT(glm::length(full.left - kSky), 0.5f);  // the quad is far from the sky
  }
  // The probe sees the quad's left half (x < 0) as the sky, its right half as the opaque quad.
  expectNear(probeSees(*ctx, *runner, maskedFile, -0.8f, -0.2f), kSky, 1e-3f, "probe, left");
  expectNear(probeSees(*ctx, *runner, maskedFile, 0.2f, 0.8f), probeSees(*ctx, *runner, opaqueFile, 0.2f, 0.8f), 0.01f,
             "probe, right");
}

TEST_F(GpuTest, BlendIsOverWhatLiesBehind) {
  // alphaMode BLEND with baseColorFactor alpha 0.25: the quad covers a quarter of the sky behind
  // it: 0.25 x (the opaque quad) + 0.75 x (the sky), per channel within 1 % + 1e-4, in the shading
  // pass, the reference and the probe render. (The material's alpha is applied whatever the light.)
  QuadSpec q = glowingQuad();
  const fs::path opaqueFile = writeQuad("blend_opaque.gltf", q);
  q.baseColor.a = 0.25f;
  q.alphaMode = "BLEND";
  const fs::path blendFile = writeQuad("blend.gltf", q);
  const prism::Scene opaque = loadQuad(opaqueFile, kSky), blended = loadQuad(blendFile, kSky);
  for (bool reference : {false, true}) {
    SCOPED_TRACE(reference ? "reference renderer" : "shading pass");
    const Halves got = halves(renderQuad(*ctx, blended, reference)), full = halves(renderQuad(*ctx, opaque, reference));
    expectNear(got.left, 0.25f * full.left + 0.75f * kSky, 0.01f, "left half");
    expectNear(got.right, 0.25f * full.right + 0.75f * kSky, 0.01f, "right half");
  }
  expectNear(probeSees(*ctx, *runner, blendFile, -0.5f, 0.5f),
             0.25f * probeSees(*ctx, *runner, opaqueFile, -0.5f, 0.5f) + 0.75f * kSky, 0.01f, "probe");
}

TEST_F(GpuTest, DoubleSidedShowsTheBackFaceTurned) {
  // Seen from behind, a single-sided quad is culled (the sky shows); a double-sided one is shaded
  // with its normal turned to the viewer, so under a constant sky it shows what its front shows
  // from the front (1 % + 1e-4); the reference, whose rays see both sides, too.
  QuadSpec q = glowingQuad();
  q.emissive = glm::vec3(0.0f);  // lit only: a wrong normal would show
  const prism::Scene front = loadQuad(writeQuad("front.gltf", q), kSky);
  q.behindCamera = true;
  const prism::Scene singleBack = loadQuad(writeQuad("single_back.gltf", q), kSky);
  q.doubleSided = true;
  const prism::Scene doubleBack = loadQuad(writeQuad("double_back.gltf", q), kSky);
  const glm::vec3 centre = meanRgb(renderQuad(*ctx, singleBack, false), 26, 38, 26, 38);
  expectNear(centre, kSky, 1e-3f, "single-sided, from behind: culled");
  for (bool reference : {false, true}) {
    SCOPED_TRACE(reference ? "reference renderer" : "shading pass");
    const glm::vec3 want = meanRgb(renderQuad(*ctx, front, reference), 26, 38, 26, 38);
    expectNear(meanRgb(renderQuad(*ctx, doubleBack, reference), 26, 38, 26, 38), want, 0.01f, "double-sided, from behind");
    EXPECT_GT(glm::length(want - kSky), 0.1f);
  }
}

TEST_F(GpuTest, VertexColorsMultiplyTheBaseColor) {
  // COLOR_0 (0.5, 0.25, 1, 1) at every corner on a base colour factor (0.8, 0.6, 0.4): the same as
  // the quad of base colour (0.4, 0.15, 0.4) without vertex colours (1 % + 1e-4), in the shading
  // pass and the reference, under a white sky.
  QuadSpec q;
  q.baseColor = glm::vec4(0.8f, 0.6f, 0.4f, 1.0f);
  q.vertexColor = glm::vec4(0.5f, 0.25f, 1.0f, 1.0f);
  const prism::Scene colored = loadQuad(writeQuad("colored.gltf", q));
  ASSERT_TRUE(colored.objects[0].vertexColors);
  q.vertexColor.reset();
  q.baseColor = glm::vec4(0.4f, 0.15f, 0.4f, 1.0f);
  const prism::Scene plain = loadQuad(writeQuad("uncolored.gltf", q));
  for (bool reference : {false, true}) {
    SCOPED_TRACE(reference ? "reference renderer" : "shading pass");
    const Halves got = halves(renderQuad(*ctx, colored, reference)), want = halves(renderQuad(*ctx, plain, reference));
    expectNear(got.left, want.left, 0.01f, "left");
    expectNear(got.right, want.right, 0.01f, "right");
  }
}
