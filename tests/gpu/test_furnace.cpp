// The white furnace (issue 15, part 5): a sphere in a uniform environment of radiance 1. A white
// material that neither absorbs nor emits must return exactly the light it receives, at every
// pixel, rims included; every renderer of the material model (the shading pass, the probe render,
// the reference) must return what the others return, for every material the scene format can
// express. Coloured metals keep their colour: the compensated albedo follows Kulla & Conty's
// multiple-scattering series.
#include <cmath>
#include <cstdio>

#include "frame/renderer.h"
#include "ggx.h"
#include "gpu/gpu_test.h"
#include "passes/reference_pass.h"
#include "scene/scene.h"
#include "vk/transfer.h"

using prism::test::GpuTest;

namespace {

constexpr uint32_t kSize = 64;
// The reference's rays per lobe, its default: its lobes' energy comes from the material model (the
// ratio estimator of reference.comp's gather), so in the furnace every pixel is within 0.1 % at
// 128 rays (with the plain estimate a rough metal's rim pixel was up to 9 % off at 128, 2.7 % at 1024).
constexpr uint32_t kReferenceRays = 128;

// A sphere of radius 1 at the origin (the hero: its own probe sees only the furnace), seen from
// (0, 0, 3.5) with 40 degrees of view: it fills the middle of the image. The sphere's material is
// the one under test (set before each frame); "features", on no object, has every feature the tracers'
// pipelines specialize on (transmission, KHR_materials_specular), so that one renderer serves
// every material of a test (the scene's materials are rewritten each frame, as prism-view edits them).
prism::Scene furnace() {
  prism::Scene s = prism::parseScene(R"({"camera": {"position": [0, 0, 3.5], "target": [0, 0, 0], "fovY": 40},
      "environment": {"color": [1, 1, 1]},
      "materials": {"m": {}, "features": {"roughness": 0.5, "transmission": 1, "dispersion": 1}},
      "objects": [{"type": "sphere", "radius": 1, "material": "m", "hero": true}],
      "probe": {"size": 32}})",
                                     "furnace", ".");
  for (prism::Material& m : s.materials)
    if (m.name == "features") m.specular = 0.5f;  // KHR_materials_specular (glTF only)
  return s;
}

struct Stats {
  glm::dvec3 mean{0.0};
  glm::dvec3 rimMean{0.0};  // over the pixels whose n.v is below 0.3
  double worst = 0.0;       // the largest |c - want| over the pixels and channels
  size_t pixels = 0, rimPixels = 0;
};

// The sphere's pixels of an HDR image (mask: the reference's object id), n.v at each from the
// camera's ray (the analytic sphere); `want(n.v)`: the expected value there, for `worst`.
template <typename Want>
Stats sphereStats(const prism::ImageData& hdr, const std::vector<uint8_t>& mask, Want want) {
  Stats s;
  const double tanHalf = std::tan(glm::radians(20.0));
  for (uint32_t y = 0; y < kSize; ++y)
    for (uint32_t x = 0; x < kSize; ++x) {
      if (!mask[y * kSize + x]) continue;
      const glm::dvec3 d = glm::normalize(glm::dvec3((2.0 * (x + 0.5) / kSize - 1.0) * tanHalf,
                                                     (1.0 - 2.0 * (y + 0.5) / kSize) * tanHalf, -1.0));
      const glm::dvec3 o(0.0, 0.0, 3.5);
      const double b = glm::dot(o, d), disc = b * b - (glm::dot(o, o) - 1.0);
      if (disc < 0.0) continue;
      const double NdotV = glm::dot(glm::normalize(o + (-b - std::sqrt(disc)) * d), -d);
      const float* p = &hdr.pixels[(size_t(y) * kSize + x) * 4];
      const glm::dvec3 c(p[0], p[1], p[2]), w = want(NdotV);
      s.mean += c;
      ++s.pixels;
      for (int k = 0; k < 3; ++k) s.worst = std::max(s.worst, std::abs(c[k] - w[k]));
      if (NdotV < 0.3) {
        s.rimMean += c;
        ++s.rimPixels;
      }
    }
  s.mean /= double(std::max<size_t>(s.pixels, 1));
  s.rimMean /= double(std::max<size_t>(s.rimPixels, 1));
  return s;
}
Stats sphereStats(const prism::ImageData& hdr, const std::vector<uint8_t>& mask) {
  return sphereStats(hdr, mask, [](double) { return glm::dvec3(1.0); });
}

struct Furnace {
  prism::ImageData hdr[2];  // the shading pass's, the reference's
  std::vector<uint8_t> mask;
  glm::dvec3 probe{0.0};    // the probe render's mean over the texels that hit the material
  glm::dvec3 probeReference{0.0};  // the reference's over the same directions
  double probeWorst = 0.0;  // the largest |c - 1| of those
  Stats shading() const { return sphereStats(hdr[0], mask); }
  Stats reference() const { return sphereStats(hdr[1], mask); }
};

// The four renderers of a furnace test, made once: the shading pass and the reference of the
// furnace; and for the probe render, the same sphere not the hero, 3 in front of the probe (face
// -Z), which sees it, with the reference from the probe's place through that face (90 degrees,
// the probe's texels): the same directions (the sphere is centred on the face, so the face's
// orientation does not change the mean).
struct Rig {
  const prism::Context& ctx;
  prism::CommandRunner& runner;
  prism::Scene hero = furnace(), probe = probeScene();
  prism::Renderer shading{ctx, hero, settings(kSize, false)}, reference{ctx, hero, settings(kSize, true)};
  prism::Renderer probeShading{ctx, probe, settings(32, false)}, probeReference{ctx, probe, settings(32, true)};

  Rig(const prism::Context& c, prism::CommandRunner& r) : ctx(c), runner(r) {}
  static prism::Scene probeScene() {
    prism::Scene s = furnace();
    s.objects[0].hero = false;
    s.objects[0].center = glm::vec3(0.0f, 0.0f, -3.0f);
    s.probe.position = glm::vec3(0.0f);
    s.camera.position = glm::vec3(0.0f);
    s.camera.target = glm::vec3(0.0f, 0.0f, -1.0f);
    s.camera.fovY = 90.0f;
    return s;
  }
  static prism::RenderSettings settings(uint32_t size, bool reference) {
    prism::RenderSettings rs;
    rs.width = rs.height = size;
    rs.reference = reference;
    rs.referenceSamples = kReferenceRays;
    rs.everything = true;  // every level and pass, whatever the material
    return rs;
  }
};

// `probeReference`: also render the reference through the probe's face (for the probe render's
// comparison where the answer is not 1).
Furnace runFurnace(Rig& rig, const prism::Material& m, bool probeReference = false) {
  Furnace f;
  for (prism::Scene* s : {&rig.hero, &rig.probe}) {
    prism::Material& sphere = s->materials.at(s->objects[0].material);
    const std::string name = sphere.name;
    sphere = m;
    sphere.name = name;
  }
  rig.shading.renderFrame(0.0, prism::TimingClock::Fenced);
  f.hdr[0] = rig.shading.readHdr();
  rig.reference.renderFrame(0.0, prism::TimingClock::Fenced);
  f.hdr[1] = rig.reference.readHdr();
  f.mask = prism::ReferencePass::objectMask(f.hdr[1], 0);
  rig.probeShading.renderFrame(0.0, prism::TimingClock::Fenced);
  const prism::ImageData face =
      prism::readbackImage(rig.ctx, rig.runner, rig.probeShading.probe().cube(), prism::ProbePass::kReadyState, 0, 5);
  prism::ImageData seen;
  if (probeReference) {
    rig.probeReference.renderFrame(0.0, prism::TimingClock::Fenced);
    seen = rig.probeReference.readHdr();
  }
  size_t hits = 0, seenHits = 0;
  for (size_t k = 0; k < face.pixels.size() / 4; ++k) {
    if (face.pixels[k * 4 + 3] < 10.0f) {
      for (int c = 0; c < 3; ++c) {
        f.probe[c] += face.pixels[k * 4 + c];
        f.probeWorst = std::max(f.probeWorst, std::abs(double(face.pixels[k * 4 + c]) - 1.0));
      }
      ++hits;
    }
    if (probeReference && seen.pixels[k * 4 + 3] > 0.5f) {
      for (int c = 0; c < 3; ++c) f.probeReference[c] += seen.pixels[k * 4 + c];
      ++seenHits;
    }
  }
  f.probe /= double(std::max<size_t>(hits, 1));
  f.probeReference /= double(std::max<size_t>(seenHits, 1));
  if (probeReference) EXPECT_EQ(hits, seenHits) << "the probe and the reference see the sphere in as many texels";
  EXPECT_GT(hits, 50u) << "the probe sees the sphere";
  const Stats st = f.shading();
  EXPECT_GT(st.pixels, kSize * kSize / 4) << "the sphere fills the image's middle";
  EXPECT_GT(st.rimPixels, 100u);
  return f;
}

prism::Material material(float metallic, float roughness, float ior = 1.5f, float transmission = 0.0f,
                         glm::vec3 base = glm::vec3(1.0f)) {
  prism::Material m;
  m.baseColor = base;
  m.metallic = metallic;
  m.roughness = roughness;
  m.ior = ior;
  m.transmission = transmission;
  return m;
}

std::string describe(const prism::Material& m) {
  char s[160];
  std::snprintf(s, sizeof s, "base (%.2f %.2f %.2f) metallic %.2f roughness %.2f ior %.2f transmission %.2f", m.baseColor.r,
                m.baseColor.g, m.baseColor.b, m.metallic, m.roughness, m.ior, m.transmission);
  return s;
}

// Every white material that neither absorbs nor emits: within 1 % of the furnace's 1 at every
// pixel and channel, rims included, in all three renderers.
void expectWhiteFurnace(Rig& rig, const prism::Material& m) {
  SCOPED_TRACE(describe(m));
  const Furnace f = runFurnace(rig, m);
  const Stats a = f.shading(), b = f.reference();
  std::printf("%-80s shading %.4f (rim %.4f, worst %.4f)  reference %.4f (rim %.4f, worst %.4f)  probe %.4f (worst %.4f)\n",
              describe(m).c_str(), a.mean.g, a.rimMean.g, a.worst, b.mean.g, b.rimMean.g, b.worst, f.probe.g, f.probeWorst);
  EXPECT_LT(a.worst, 0.01) << "shading pass";
  EXPECT_LT(b.worst, 0.01) << "reference";
  EXPECT_LT(f.probeWorst, 0.01) << "probe render";
}

}  // namespace

TEST_F(GpuTest, WhiteMetalsPassTheFurnaceAtEveryRoughness) {
  Rig rig(*ctx, *runner);
  // Single scattering alone returned 0.99, 0.88, 0.66, 0.42 of the light at roughness 0.25 .. 1
  // (measured before the compensation, the shading pass and the reference alike).
  for (float r : {0.0f, 0.25f, 0.5f, 0.75f, 1.0f}) expectWhiteFurnace(rig, material(1, r));
}

TEST_F(GpuTest, WhiteDielectricsAndGlassPassTheFurnace) {
  Rig rig(*ctx, *runner);
  // The reference returned 0.86 - 0.96 (0.66 at the rim) on rough white dielectrics, whose base
  // took 1 - F where the lobe had lost more: now both take what the lobe leaves. Glass lost 4-6 %
  // at its rim pixels where the interior walk ended (now the rest leaves unbent).
  for (float r : {0.5f, 1.0f})
    for (float ior : {1.5f, 2.42f}) {
      expectWhiteFurnace(rig, material(0, r, ior));
      expectWhiteFurnace(rig, material(0, r, ior, 1));
    }
  expectWhiteFurnace(rig, material(0, 1.0f, 1.0f));
  expectWhiteFurnace(rig, material(0, 0.0f, 1.5f, 1));
  expectWhiteFurnace(rig, material(0.5f, 0.6f, 1.5f, 0.5f));  // each half conserves energy
}

namespace {

// Shading pass, reference and probe render of one coloured material, per channel: the means over
// the sphere and over its rim within `tolerance` of each other (relative), and every pixel of the
// shading pass within `pixelTolerance` of the reference's. `probe`: the probe render is compared
// too (its transmission is a thin slab: not for materials that absorb inside).
void expectRenderersAgree(Rig& rig, const prism::Material& m,
                          bool probe = true, double tolerance = 0.01, double pixelTolerance = 0.02) {
  SCOPED_TRACE(describe(m));
  const Furnace f = runFurnace(rig, m, probe);
  const Stats a = f.shading(), b = f.reference();
  double worstPixel = 0.0;
  for (size_t k = 0; k < f.mask.size(); ++k)
    if (f.mask[k])
      for (int c = 0; c < 3; ++c)
        worstPixel = std::max(worstPixel, double(std::abs(f.hdr[0].pixels[k * 4 + c] - f.hdr[1].pixels[k * 4 + c])));
  std::printf("%-80s shading (%.4f %.4f %.4f) rim (%.4f %.4f %.4f)\n%-80s reference (%.4f %.4f %.4f) rim (%.4f %.4f %.4f)\n"
              "%-80s probe (%.4f %.4f %.4f) against (%.4f %.4f %.4f); largest pixel difference %.4f\n",
              describe(m).c_str(), a.mean.r, a.mean.g, a.mean.b, a.rimMean.r, a.rimMean.g, a.rimMean.b, "", b.mean.r, b.mean.g,
              b.mean.b, b.rimMean.r, b.rimMean.g, b.rimMean.b, "", f.probe.r, f.probe.g, f.probe.b, f.probeReference.r, f.probeReference.g,
              f.probeReference.b, worstPixel);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(a.mean[c], b.mean[c], tolerance * b.mean[c]) << "channel " << c;
    EXPECT_NEAR(a.rimMean[c], b.rimMean[c], tolerance * b.rimMean[c]) << "channel " << c << ", rim";
    if (probe) EXPECT_NEAR(f.probe[c], f.probeReference[c], tolerance * f.probeReference[c]) << "channel " << c << ", probe render";
  }
  EXPECT_LT(worstPixel, pixelTolerance);
}

}  // namespace

TEST_F(GpuTest, RenderersAgreeInTheFurnaceOnColouredMetalsAndDielectrics) {
  Rig rig(*ctx, *runner);
  const glm::vec3 gold(1.0f, 0.71f, 0.29f), red(0.8f, 0.2f, 0.1f), tint(0.9f, 0.6f, 0.3f);
  expectRenderersAgree(rig, material(1, 0.3f, 1.5f, 0, gold));
  expectRenderersAgree(rig, material(0, 0.5f, 1.5f, 0, red));
  expectRenderersAgree(rig, material(0, 1.0f, 2.42f, 0, red));
  expectRenderersAgree(rig, material(0.5f, 0.5f, 1.5f, 0.5f, tint));
  prism::Material specular = material(0, 0.5f, 1.5f, 0, red);  // KHR_materials_specular
  specular.specular = 0.5f;
  specular.specularColor = glm::vec3(1.0f, 0.5f, 0.2f);
  expectRenderersAgree(rig, specular);
  prism::Material emissive = material(0, 0.7f, 1.5f, 0, red);
  emissive.emissive = glm::vec3(0.3f, 0.1f, 0.0f);
  expectRenderersAgree(rig, emissive);
}

TEST_F(GpuTest, RenderersAgreeInTheFurnaceOnTransmission) {
  Rig rig(*ctx, *runner);
  // Rough absorbing glass: the reference's rough refraction was a thin slab that ignored the volume
  // (1.0 against the shading pass's 0.34 in red); both now walk the interior (interior.glsl). The
  // probe render keeps a thin slab (no absorption), so it is compared on clear materials only.
  expectRenderersAgree(rig, material(0, 0.4f, 1.5f, 1, glm::vec3(0.9f, 0.6f, 0.3f)));
  prism::Material dispersive = material(0, 0.0f, 1.6f, 1, glm::vec3(1.0f));
  dispersive.dispersion = 2.0f;
  expectRenderersAgree(rig, dispersive);
  prism::Material absorbing = material(0, 0.0f, 1.5f, 1, glm::vec3(1.0f));
  absorbing.attenuationColor = glm::vec3(0.5f, 0.8f, 0.9f);
  absorbing.attenuationDistance = 1.0f;
  expectRenderersAgree(rig, absorbing, false);
  absorbing.roughness = 0.5f;
  expectRenderersAgree(rig, absorbing, false);
}

namespace {

// The single-scattering GGX lobe's (A, B) at (n.v, roughness) in double precision: 4096
// importance samples of the half vector (the table's method, four times its samples, at the exact
// n.v: no interpolation).
glm::dvec2 lobeAB(double NdotV, double roughness) {
  const double a = roughness * roughness, a2 = a * a;
  const glm::dvec3 V(std::sqrt(std::max(0.0, 1.0 - NdotV * NdotV)), 0.0, NdotV);
  const uint32_t n = 4096;
  glm::dvec2 sum(0.0);
  for (uint32_t i = 0; i < n; ++i) {
    const glm::vec2 xi = prism::gpu::hammersley(i, n);
    const double phi = 2.0 * M_PI * xi.x, q = (1.0 - xi.y) + a2 * xi.y;
    const double c = std::sqrt((1.0 - xi.y) / q), sn = std::sqrt(a2 * xi.y / q);
    const glm::dvec3 H(sn * std::cos(phi), sn * std::sin(phi), c);
    const double VdotH = glm::dot(V, H);
    const glm::dvec3 L = 2.0 * VdotH * H - V;
    if (L.z <= 0.0 || VdotH <= 0.0) continue;
    const double gv = L.z * std::sqrt(NdotV * NdotV * (1.0 - a2) + a2), gl = NdotV * std::sqrt(L.z * L.z * (1.0 - a2) + a2);
    const double g = 0.5 / (gv + gl) * L.z * 4.0 * VdotH / c, fc = std::pow(1.0 - VdotH, 5.0);
    sum += glm::dvec2((1.0 - fc) * g, fc * g);
  }
  return sum / double(n);
}

}  // namespace

TEST_F(GpuTest, CompensatedMetalsKeepTheColourOfKullaContysSeries) {
  // A gold metal at roughness 0.8 in the furnace, the shading pass against Kulla & Conty's albedo
  // computed here: E_ss(mu) with the metal's Schlick F plus (1 - E(mu)) F_avg^2 E_avg /
  // (1 - F_avg (1 - E_avg)), F_avg = F0 + (1 - F0) / 21, E_avg = 2 Int E mu dmu (64 midpoints).
  // Within 1 % per channel on the mean, 2 % at every pixel (the table is bilinear in n.v).
  // Single scattering alone is 39, 29 and 14 % below it (red, green, blue: measured).
  const glm::dvec3 f0(1.0, 0.71, 0.29);
  const double roughness = 0.8;
  prism::Scene scene = furnace();
  scene.materials.at(scene.objects[0].material) = material(1, float(roughness), 1.5f, 0, glm::vec3(f0));
  prism::RenderSettings rs;
  rs.width = rs.height = kSize;
  prism::Renderer r(*ctx, scene, rs);
  r.renderFrame(0.0, prism::TimingClock::Fenced);
  const prism::ImageData hdr = r.readHdr();
  rs.reference = true;
  prism::Renderer traced(*ctx, scene, rs);
  traced.renderFrame(0.0, prism::TimingClock::Fenced);
  const std::vector<uint8_t> mask = prism::ReferencePass::objectMask(traced.readHdr(), 0);
  double Eavg = 0.0;
  for (int k = 0; k < 64; ++k) {
    const double mu = (k + 0.5) / 64.0;
    const glm::dvec2 ab = lobeAB(mu, roughness);
    Eavg += 2.0 * (ab.x + ab.y) * mu / 64.0;
  }
  const glm::dvec3 Favg = f0 + (1.0 - f0) / 21.0;
  const glm::dvec3 Fms = Favg * Favg * Eavg / (1.0 - Favg * (1.0 - Eavg));
  glm::dvec3 singleMean(0.0), wantMean(0.0);
  size_t count = 0;
  const Stats got = sphereStats(hdr, mask, [&](double NdotV) {
    const glm::dvec2 ab = lobeAB(NdotV, roughness);
    const glm::dvec3 single = f0 * ab.x + ab.y, want = single + (1.0 - ab.x - ab.y) * Fms;
    singleMean += single;
    wantMean += want;
    ++count;
    return want;
  });
  singleMean /= double(count);
  wantMean /= double(count);
  std::printf("gold, roughness 0.8, furnace: shading pass (%.4f %.4f %.4f), Kulla-Conty (%.4f %.4f %.4f), single scattering "
              "(%.4f %.4f %.4f); worst pixel %.4f\n",
              got.mean.r, got.mean.g, got.mean.b, wantMean.r, wantMean.g, wantMean.b, singleMean.r, singleMean.g, singleMean.b,
              got.worst);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(got.mean[c], wantMean[c], 0.01 * wantMean[c]) << "channel " << c;
    EXPECT_GT(wantMean[c] - singleMean[c], 0.1 * singleMean[c]) << "channel " << c << ": the test would not see single scattering";
  }
  EXPECT_LT(got.worst, 0.02);
}
