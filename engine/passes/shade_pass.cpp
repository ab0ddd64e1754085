#include "passes/shade_pass.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <optional>

#include "passes/scene_gpu.h"

#include "shared.h"
#include "vk/barriers.h"
#include "vk/check.h"
#include "vk/commands.h"

namespace prism {

const char* name(ShadingOptions::Fresnel v) { return v == ShadingOptions::Fresnel::Exact ? "exact" : "schlick"; }
const char* name(ShadingOptions::Mode v) {
  return v == ShadingOptions::Mode::Mix ? "mix" : v == ShadingOptions::Mode::Reflection ? "reflection" : "refraction";
}
const char* name(ShadingOptions::Correction v) {
  return v == ShadingOptions::Correction::None    ? "none"
         : v == ShadingOptions::Correction::Box   ? "box"
         : v == ShadingOptions::Correction::March ? "march"
                                                  : "trace";
}
const char* name(ShadingOptions::Lookup v) { return v == ShadingOptions::Lookup::Cube ? "cube" : "spheremap"; }
const char* name(ShadingOptions::ShadowTechnique v) {
  return v == ShadingOptions::ShadowTechnique::Auto ? "auto" : v == ShadingOptions::ShadowTechnique::Rays ? "rays" : "map";
}
// The objects' triangles are the scene's (SceneGpu uploads them): nothing to upload here.
ShadePass::ShadePass(const Context& ctx, uint32_t width, uint32_t height, Target target)
    : ctx_(ctx),
      target_(target),
      nearest_(createSampler(ctx, {VK_FILTER_NEAREST, VK_SAMPLER_MIPMAP_MODE_NEAREST})),
      sky_(createGraphicsProgram(ctx, loadShader(ctx, "sky.vert"), loadShader(ctx, "sky.frag"),
                                 // Drawn last at the far plane (reversed-Z: 0), only where no object wrote
                                 // depth: the depth test culls the pixels under objects before shading.
                                 {{formatOf(target)}, kDepthFormat, true, false,
                                  VK_COMPARE_OP_GREATER_OR_EQUAL, VK_CULL_MODE_NONE, false,
                                  {target == Target::Display ? 1u : 0u}},  // (sky.frag's kSkyDisplay)
                                 0)),
      skyCache_(ctx, formatOf(target), width, height),
      vertex_(loadShader(ctx, "shade.vert")),
      fragment_(loadShader(ctx, "shade.frag")),
      fragmentMap_(loadShader(ctx, "shade_map.frag")),
      fragmentUniform_(loadShader(ctx, "shade_uniform.frag")),
      fragmentMapUniform_(loadShader(ctx, "shade_map_uniform.frag")) {
  ImageDesc hd;
  hd.format = formatOf(target);
  hd.width = width;
  hd.height = height;
  hd.usage = VK_IMAGE_USAGE_COLOR_ATTACHMENT_BIT | VK_IMAGE_USAGE_STORAGE_BIT | VK_IMAGE_USAGE_TRANSFER_SRC_BIT |
             VK_IMAGE_USAGE_TRANSFER_DST_BIT;  // (the still camera's sky copied in: SkyCache)
  output_ = createImage(ctx, hd);
  ImageDesc dd;
  dd.format = kDepthFormat;
  dd.width = width;
  dd.height = height;
  dd.usage = VK_IMAGE_USAGE_DEPTH_STENCIL_ATTACHMENT_BIT;
  dd.aspect = VK_IMAGE_ASPECT_DEPTH_BIT;
  depth_ = createImage(ctx, dd);
}

bool outsideView(const glm::mat4& viewProj, const std::array<glm::vec3, 2>& bounds) {
  for (const glm::vec3& b : bounds)
    if (!std::isfinite(b.x) || !std::isfinite(b.y) || !std::isfinite(b.z)) return false;
  // Plane k: its distance from a clip-space point is a linear function of it (x + w, w - x, ...).
  const glm::dmat4 m(viewProj);
  uint32_t outside = 0x3fu;  // the planes every corner so far is outside of
  for (int k = 0; k < 8 && outside; ++k) {
    const glm::vec3 p((k & 1) ? bounds[1].x : bounds[0].x, (k & 2) ? bounds[1].y : bounds[0].y, (k & 4) ? bounds[1].z : bounds[0].z);
    const glm::dvec4 q(glm::dvec3(p), 1.0);
    const glm::dvec4 c = m * q;
    // The sizes of the terms each clip coordinate sums (a bound on what float rounding can move it
    // by): a corner outside a plane by less than 1e-5 of its terms counts as inside.
    glm::dvec4 size(0.0);
    for (int col = 0; col < 4; ++col) size += glm::abs(m[col] * q[col]);
    const std::array<double, 6> d{c.w + c.x, c.w - c.x, c.w + c.y, c.w - c.y, c.z, c.w - c.z};
    const std::array<double, 6> bound{size.w + size.x, size.w + size.x, size.w + size.y, size.w + size.y, size.z, size.w + size.z};
    for (int j = 0; j < 6; ++j)
      if (!(d[j] < -1e-5 * bound[j])) outside &= ~(1u << j);
  }
  return outside != 0;
}

namespace {
// The pixel rect (within w x h) holding the projections of `points` (and so of their convex
// hull), a pixel of margin; false where one lies behind the camera.
bool projectedRect(const glm::mat4& viewProj, std::span<const glm::vec3> points, uint32_t w, uint32_t h, VkRect2D& rect) {
  glm::vec2 lo(std::numeric_limits<float>::infinity()), hi(-std::numeric_limits<float>::infinity());
  for (const glm::vec3& p : points) {
    const glm::vec4 clip = viewProj * glm::vec4(p, 1.0f);
    if (!(clip.w > 1e-6f)) return false;
    lo = glm::min(lo, glm::vec2(clip) / clip.w);
    hi = glm::max(hi, glm::vec2(clip) / clip.w);
  }
  // NDC to pixels: x right, y down (the projection's y is flipped), both from -1.
  auto pixel = [](float ndc, uint32_t size, float offset) {
    return std::clamp(std::floor((ndc * 0.5f + 0.5f) * float(size)) + offset, 0.0f, float(size));
  };
  const float x0 = pixel(lo.x, w, -1.0f), x1 = pixel(hi.x, w, 2.0f), y0 = pixel(lo.y, h, -1.0f), y1 = pixel(hi.y, h, 2.0f);
  rect = {{int32_t(x0), int32_t(y0)}, {uint32_t(std::max(x1 - x0, 0.0f)), uint32_t(std::max(y1 - y0, 0.0f))}};
  return true;
}

// Where the lines c + w + s d (d unit, w across d, |w| <= r) first meet the sphere (C, R), as
// [s lo, s hi]: through a polygon of kSides sides circumscribing the disk of the w (the lines
// meeting a sphere make a disk across d, so the polygon's do where its corners' do, and the entry
// is convex in w: its largest at a corner, its least where the polygon comes nearest the
// sphere's axis). false where a corner's line misses the sphere (grazing). `corners` gets the
// polygon's offsets.
constexpr int kSides = 16;
bool sphereEntries(glm::dvec3 c, double r, glm::dvec3 d, glm::dvec3 C, double R, double& sLo, double& sHi,
                   std::array<glm::dvec3, kSides>& corners) {
  const glm::dvec3 e1 = glm::normalize(std::abs(d.x) < 0.9 ? glm::cross(d, glm::dvec3(1, 0, 0)) : glm::cross(d, glm::dvec3(0, 1, 0)));
  const glm::dvec3 e2 = glm::cross(d, e1);
  const double rho = r / std::cos(std::numbers::pi / kSides);
  // The entry of the line through c + w: s = (C - c - w) . d - sqrt(R^2 - |across|^2).
  auto entry = [&](glm::dvec3 w, bool& hits) {
    const glm::dvec3 q = c + w - C;
    const double b = glm::dot(q, d), across = glm::dot(q, q) - b * b;
    hits = across <= R * R;
    return -b - std::sqrt(std::max(R * R - across, 0.0));
  };
  sHi = -std::numeric_limits<double>::infinity();
  for (int k = 0; k < kSides; ++k) {
    const double a = 2.0 * std::numbers::pi * k / kSides;
    corners[k] = rho * (std::cos(a) * e1 + std::sin(a) * e2);
    bool hits;
    sHi = std::max(sHi, entry(corners[k], hits));
    if (!hits) return false;
  }
  // Nearest the sphere's axis: C's offset across d, kept within the circumscribed disk.
  glm::dvec3 toAxis = (C - c) - glm::dot(C - c, d) * d;
  const double n = glm::length(toAxis);
  if (n > rho) toAxis *= rho / n;
  bool hits;
  sLo = entry(toAxis, hits);
  return true;
}

// Corner k (0..7) of the cube of half-side r around c.
glm::vec3 cubeCorner(glm::dvec3 c, double r, int k) {
  return glm::vec3(c + r * glm::dvec3((k & 1) ? 1 : -1, (k & 2) ? 1 : -1, (k & 4) ? 1 : -1));
}

// The rect both rects hold (empty where they do not meet).
VkRect2D overlap(const VkRect2D& a, const VkRect2D& b) {
  const int32_t x0 = std::max(a.offset.x, b.offset.x), y0 = std::max(a.offset.y, b.offset.y);
  const int32_t x1 = std::min(a.offset.x + int32_t(a.extent.width), b.offset.x + int32_t(b.extent.width));
  const int32_t y1 = std::min(a.offset.y + int32_t(a.extent.height), b.offset.y + int32_t(b.extent.height));
  return VkRect2D{{x0, y0}, {uint32_t(std::max(x1 - x0, 0)), uint32_t(std::max(y1 - y0, 0))}};
}

// The smallest rect holding both.
VkRect2D unite(const VkRect2D& a, const VkRect2D& b) {
  const int32_t x0 = std::min(a.offset.x, b.offset.x), y0 = std::min(a.offset.y, b.offset.y);
  const int32_t x1 = std::max(a.offset.x + int32_t(a.extent.width), b.offset.x + int32_t(b.extent.width));
  const int32_t y1 = std::max(a.offset.y + int32_t(a.extent.height), b.offset.y + int32_t(b.extent.height));
  return VkRect2D{{x0, y0}, {uint32_t(x1 - x0), uint32_t(y1 - y0)}};
}

double area(const VkRect2D& r) { return double(r.extent.width) * double(r.extent.height); }

// Merges rects until at most `most` are left: the pair whose union adds the least area first
// (above 16 rects, all into one).
void mergeRects(std::vector<VkRect2D>& rects, size_t most) {
  if (rects.size() > 16) {
    for (size_t k = 1; k < rects.size(); ++k) rects[0] = unite(rects[0], rects[k]);
    rects.resize(1);
  }
  while (rects.size() > most) {
    size_t a = 0, b = 1;
    double best = std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < rects.size(); ++i)
      for (size_t j = i + 1; j < rects.size(); ++j) {
        const double added = area(unite(rects[i], rects[j])) - area(rects[i]) - area(rects[j]);
        if (added < best) best = added, a = i, b = j;
      }
    rects[a] = unite(rects[a], rects[b]);
    rects.erase(rects.begin() + std::ptrdiff_t(b));
  }
}
}  // namespace

DrawCasters drawCasters(const Scene& scene, uint32_t mask) {
  DrawCasters c;
  if (walksTopLevel(scene)) return c;
  uint32_t n = 0;
  for (uint32_t type = PRISM_OBJECT_SPHERE; type <= PRISM_OBJECT_PLANE; ++type) {  // (meshes: every one, nearestOfDrawCasters)
    for (uint32_t i = 0; i < uint32_t(scene.objects.size()); ++i)
      if (gpuShapeType(scene.objects[i].type) == type && (mask >> i & 1u)) c.list |= i << (4u * n++);
    c.ends |= n << (8u * type);
  }
  return c;
}

bool shadowRects(const Scene& scene, uint32_t receiver, const glm::mat4& viewProj, uint32_t w, uint32_t h,
                 std::span<const glm::vec4> balls, std::vector<VkRect2D>& rects, std::vector<uint32_t>* rectCasters) {
  rects.clear();
  // Each (light, caster)'s rect before merging, for rectCasters (every caster where they overflow).
  std::array<std::pair<VkRect2D, uint32_t>, 32> own_{};
  size_t owned = 0;
  bool ownFull = false;
  const bool sphere = scene.objects.at(receiver).type == Object::Type::Sphere;
  const glm::dvec3 C(balls[receiver]);
  const double R = balls[receiver].w;
  // The receiver's own rect (its ball's box projected; the whole image where it reaches behind
  // the camera): the rects are kept within it.
  std::array<glm::vec3, 8> box;
  for (int k = 0; k < 8; ++k) box[k] = cubeCorner(C, R, k);
  VkRect2D own;
  if (!projectedRect(viewProj, box, w, h, own)) own = {{0, 0}, {w, h}};
  for (const Light& l : scene.lights) {
    if (l.type != Light::Type::Directional) return false;
    const glm::dvec3 d = glm::normalize(glm::dvec3(l.direction));  // the way the light travels
    for (size_t j = 0; j < balls.size(); ++j) {
      if (j == receiver) continue;
      // A shadow ray from p passes within r of the caster's centre c only if p lies in the ball
      // swept from c along d: p = c + s d + w (w across d, |w| <= r, s >= -r), and p on the
      // receiver keeps the axis point c + s d within r of its bounds. On a sphere, p's ray to the
      // light leaves it at once (p is lit: N . L > 0, else no ray is traced), so the axis has not
      // yet entered the sphere shrunk by r: s only up to that entry.
      const double r = double(balls[j].w) * 1.001 + 1e-4;  // (shadowReceivers' margin, and more)
      const glm::dvec3 c(balls[j]);
      const glm::dvec3 oc = c - C;
      const double b = glm::dot(oc, d), cc = glm::dot(oc, oc);
      const double outer = b * b - (cc - (R + r) * (R + r));
      if (outer < 0.0) continue;  // the swept ball misses the receiver's
      const double sLo = std::max(-b - std::sqrt(outer), -r);
      double sHi = -b + std::sqrt(outer);
      const double inner = b * b - (cc - (R - r) * (R - r));
      if (sphere && R > r && inner > 0.0) sHi = -b - std::sqrt(inner);
      if (sLo > sHi) continue;
      // On a sphere, tighter: the lines' entries into it (sphereEntries), a prism's corners.
      std::array<glm::dvec3, kSides> corners;
      double eLo, eHi;
      std::array<glm::vec3, 2 * kSides> points;
      VkRect2D rect;
      if (sphere && sphereEntries(c, r, d, C, R, eLo, eHi, corners)) {
        eLo = std::max(eLo, -r);
        if (eLo > eHi) continue;
        size_t count = 0;
        for (const glm::dvec3& w : corners) {
          points[count++] = glm::vec3(c + w + eLo * d);
          points[count++] = glm::vec3(c + w + eHi * d);
        }
        if (!projectedRect(viewProj, std::span(points.data(), count), w, h, rect)) return false;
      } else {
        // The capsule's end balls' boxes, and the capsule's box clipped to the receiver ball's
        // (p lies on the receiver): both rects hold the region, so does their overlap.
        const glm::dvec3 a = c + sLo * d, e = c + sHi * d;
        for (int k = 0; k < 16; ++k) points[k] = cubeCorner((k & 8) ? e : a, r, k);
        VkRect2D ends, clipped;
        const bool endsSeen = projectedRect(viewProj, std::span(points.data(), 16), w, h, ends);
        const glm::dvec3 lo = glm::max(glm::min(a, e) - r, C - R), hi = glm::min(glm::max(a, e) + r, C + R);
        if (glm::any(glm::greaterThan(lo, hi))) continue;
        for (int k = 0; k < 8; ++k) points[k] = glm::vec3((k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z);
        const bool clippedSeen = projectedRect(viewProj, std::span(points.data(), 8), w, h, clipped);
        if (!endsSeen && !clippedSeen) return false;
        rect = !endsSeen ? clipped : !clippedSeen ? ends : overlap(ends, clipped);
      }
      rect = overlap(rect, own);
      if (rect.extent.width > 0 && rect.extent.height > 0) {
        rects.push_back(rect);
        if (owned < own_.size() && j < 32)
          own_[owned++] = {rect, uint32_t(j)};
        else
          ownFull = true;
      }
    }
  }
  mergeRects(rects, kMaxShadowRects);
  if (rectCasters) {
    rectCasters->assign(rects.size(), balls.size() <= 32 && !ownFull ? 0u : ~0u);
    for (size_t k = 0; k < rects.size(); ++k)
      for (size_t q = 0; q < owned; ++q) {
        const VkRect2D o = overlap(rects[k], own_[q].first);
        if (o.extent.width > 0 && o.extent.height > 0) (*rectCasters)[k] |= 1u << own_[q].second;
      }
  }
  // Rects that cover most of the receiver leave out too little to pay for a second draw.
  double covered = 0.0;
  for (const VkRect2D& r : rects) covered += area(r);
  return covered <= kShadowRectsMostOfOwn * area(own);
}

uint32_t ShadePass::variant(const Object& o, const Material& m, const ShadingOptions& options, bool inside, bool shadowed,
                            bool opaqueCasters) {
  uint32_t v = 0;
  bool refracts = m.transmission > 0.0f || options.mode == ShadingOptions::Mode::Refraction;
  if (refracts && options.mode != ShadingOptions::Mode::Reflection) v |= PRISM_VARIANT_TRANSMISSION;
  if ((v & PRISM_VARIANT_TRANSMISSION) && options.dispersion && m.dispersion > 0.0f) v |= PRISM_VARIANT_DISPERSION;
  if (o.type == Object::Type::Sphere) v |= PRISM_VARIANT_SPHERE;
  if (options.fresnel == ShadingOptions::Fresnel::Schlick) v |= PRISM_VARIANT_SCHLICK;
  if (options.lookup == ShadingOptions::Lookup::SphereMap) v |= PRISM_VARIANT_SPHERE_MAP;
  // Trace correction where the object's lobes can be narrow enough to show it (on lavapipe a
  // pipeline pays for the traced lookup's code at every pixel, taken or not): a rougher material
  // reads the probe along its own directions.
  ShadingOptions::Correction correction = options.correction;
  if (correction == ShadingOptions::Correction::Trace && m.roughness >= PRISM_TRACE_MAX_ROUGHNESS && m.metallicRoughnessTexture.image < 0)
    correction = ShadingOptions::Correction::None;
  v |= uint32_t(correction) << PRISM_VARIANT_CORRECTION_SHIFT;
  v |= uint32_t(options.mode) << PRISM_VARIANT_MODE_SHIFT;
  for (const TextureRef* t : m.textures())
    if (t->image >= 0) v |= PRISM_VARIANT_TEXTURED;
  if (o.vertexColors) v |= PRISM_VARIANT_TEXTURED;
  if (m.alphaMode == Material::AlphaMode::Mask) v |= PRISM_VARIANT_ALPHA_MASK;
  if (m.alphaMode == Material::AlphaMode::Blend) v |= PRISM_VARIANT_BLEND;
  if (m.doubleSided) v |= PRISM_VARIANT_DOUBLE_SIDED;
  const bool map = options.shadowTechnique == ShadingOptions::ShadowTechnique::Map;
  if (options.shadows && (shadowed || map)) v |= PRISM_VARIANT_SHADOWS;  // (the maps' lookup is cheap: not culled)
  if (options.shadows && map) v |= PRISM_VARIANT_SHADOW_MAP;
  // (Seen from inside, the object's own far side can shadow it: its casters are every object's. A
  // traced lookup shades what it meets anywhere in the scene, with shadow rays from there.)
  if ((v & PRISM_VARIANT_SHADOWS) && !map && opaqueCasters && !inside && correction != ShadingOptions::Correction::Trace)
    v |= PRISM_VARIANT_OPAQUE_CASTERS;
  if (m.hasSpecular()) v |= PRISM_VARIANT_SPECULAR;
  if (inside) v |= PRISM_VARIANT_INSIDE;
  return v;
}

namespace {
// A pipeline per (variant, the object's own shape): paths inside an object trace only its shape.
uint64_t variantKey(uint32_t variant, const Object& o) { return uint64_t(variant) << 8 | gpuShapeType(o.type); }
// Blended objects test depth against what is opaque but write none (they are drawn after it,
// far to near); double-sided ones are not culled; the one the camera is inside shows its inner
// faces (its outer ones cull).
VkCullModeFlags cullFor(uint32_t variant) {
  return (variant & PRISM_VARIANT_INSIDE)         ? VK_CULL_MODE_FRONT_BIT
         : (variant & PRISM_VARIANT_DOUBLE_SIDED) ? VK_CULL_MODE_NONE
                                                  : VK_CULL_MODE_BACK_BIT;
}
}  // namespace

namespace {
// Whether the shading pass traces shadow rays: shadows on, some light, not the maps.
bool tracesShadowRays(const Scene& scene, const ShadingOptions& options) {
  return options.shadows && !scene.lights.empty() && options.shadowTechnique != ShadingOptions::ShadowTechnique::Map;
}
}  // namespace

uint32_t ShadePass::objectVariant(const Scene& scene, const ShadingOptions& options, uint32_t object, int inside) const {
  const Object& o = scene.objects[object];
  return variantOf(o, scene.materials.at(o.material), options, int(object) == inside, receives_.at(object) != 0,
                   options.opaqueShadowHits && seeThrough_.at(object) == 0);
}

bool ShadePass::splits(const Scene& scene, const ShadingOptions& options, uint32_t object, int inside) const {
  const Object& o = scene.objects[object];
  // The convex shapes cannot shadow themselves; a blended object writes no depth to keep its two
  // draws apart.
  const bool convex = o.type == Object::Type::Sphere || o.type == Object::Type::Box || o.type == Object::Type::Plane;
  const bool blend = scene.materials.at(o.material).alphaMode == Material::AlphaMode::Blend;
  return options.splitShadowRays && tracesShadowRays(scene, options) && convex && !blend && int(object) != inside && receives_.at(object) != 0;
}
void ShadePass::findReceivers(const Scene& scene, const ShadingOptions& options, double time) {
  if (tracesShadowRays(scene, options) && options.cullShadowRays) {
    shadowReceivers(scene, time, receives_, balls_, &casters_, &seeThrough_);
    return;
  }
  receives_.assign(scene.objects.size(), 1);
  casters_.assign(scene.objects.size(), ~0u);  // (every object: as traceScene)
  seeThrough_.assign(scene.objects.size(), 1);
  balls_.resize(scene.objects.size());  // (splits' rects)
  for (size_t i = 0; i < scene.objects.size(); ++i) balls_[i] = objectBall(scene, scene.objects[i], time);
}

void ShadePass::prepare(const Scene& scene, const ShadingOptions& options, int inside, double time) {
  // Shadow rays meet every shape of the scene, and read what the blockers cover (the scene's
  // features, worked out only when a pipeline is to be made: prepare runs every frame).
  // Shadow maps need none of that: the maps are rendered apart (ShadowMapPass).
  const bool map = options.shadowTechnique == ShadingOptions::ShadowTechnique::Map;
  const bool lit = options.shadows && !scene.lights.empty();
  const bool shadows = lit && !map;
  findReceivers(scene, options, time);
  // The variants are made for the scene's counts of objects, lights and materials (their uniform
  // blocks' sizes, the light loop's bound): a scene of other counts (a renderer keeps its scene's)
  // makes them anew.
  const std::array<size_t, 3> counts{scene.objects.size(), scene.lights.size(), scene.materials.size()};
  if (counts != madeFor_) {
    variants_.clear();
    madeFor_ = counts;
  }
  std::optional<TraceFeatures> sceneFeatures;
  // The pipeline of variant v for object o (each once).
  auto make = [&](const Object& o, uint32_t v) {
    const uint64_t key = variantKey(v, o);
    if (variants_.count(key)) return;
    const bool shadowed = lit && (v & PRISM_VARIANT_SHADOWS) != 0;  // (lit: some light to cast them)
    const uint32_t shadowConstant = !shadowed ? PRISM_SHADOWS_OFF : map ? PRISM_SHADOWS_MAP : PRISM_SHADOWS_RAYS;
    if (!sceneFeatures) sceneFeatures = traceFeatures(scene, false, shadows);  // (the scene's: shared by its variants)
    const TraceFeatures& features = *sceneFeatures;
    const bool uniform = options.uniformObjects && sceneFitsUniformBlocks(ctx_, features);
    const bool blend = (v & PRISM_VARIANT_BLEND) != 0;
    // Trace correction meets every shape too, and shades what the probe cannot see (textures,
    // coverage and specular as the scene has them).
    const bool traced = ((v >> PRISM_VARIANT_CORRECTION_SHIFT) & 3u) == PRISM_CORRECTION_TRACE;
    const bool rays = (shadows && shadowed) || traced;
    const bool grids = rays && features.shadowGrids && options.shadowGrids;  // (constant 13)
    if (blend && target_ == Target::Display)
      throw Error("shading pass: a BLEND material (\"" + scene.materials.at(o.material).name + "\") needs the HDR target (it blends radiance): the tone map cannot be fused");
    GraphicsState state{{output_.desc.format},
                        kDepthFormat,
                        true,
                        !blend,
                        VK_COMPARE_OP_GREATER,
                        cullFor(v),
                        blend,
                        {v, (1u << gpuShapeType(o.type)) | (rays ? features.shapes : 0u),
                         ((v & PRISM_VARIANT_TEXTURED) || (rays && features.surfaceData && (traced || features.coverage))) ? 1u : 0u,
                         rays && features.coverage ? 1u : 0u, shadowConstant,
                         (v & PRISM_VARIANT_SPECULAR) || (rays && features.specular) ? 1u : 0u,
                         rays && features.transmission ? 1u : 0u,  // (what traced lookups meet: scene.glsl's shadeProbeHit)
                         features.topLevel ? 1u : 0u,
                         uniform ? features.objectCount : 1u, features.lightCount, std::max(features.materialCount, 1u),
                         0u /* (the probe's tiles: constant 11) */, features.lightKinds,
                         grids ? 1u : 0u,
                         (v & PRISM_VARIANT_OPAQUE_CASTERS) ? PRISM_SHADOW_HITS_OPAQUE
                         : options.opaqueShadowHits           ? PRISM_SHADOW_HITS_BY_MATERIALS
                                                              : PRISM_SHADOW_HITS_READ}};
    tracesShadowGrids_ = tracesShadowGrids_ || grids;
    const bool maps = (v & PRISM_VARIANT_SHADOW_MAP) != 0;
    const Shader& fragment = uniform ? (maps ? fragmentMapUniform_ : fragmentUniform_) : (maps ? fragmentMap_ : fragment_);
    variants_.emplace(key, createGraphicsProgram(ctx_, vertex_, fragment, state, sizeof(gpu::DrawPush)));
  };
  for (uint32_t i = 0; i < uint32_t(scene.objects.size()); ++i) {
    const Object& o = scene.objects[i];
    const Material& m = scene.materials.at(o.material);
    const uint32_t v = objectVariant(scene, options, i, inside);
    make(o, v);
    // A split object is drawn by the variant without shadow rays outside its shadow rects (splits).
    if (splits(scene, options, i, inside)) make(o, variantOf(o, m, options, false, false));
  }
}

void ShadePass::record(VkCommandBuffer cmd, const Scene& scene, double time, const SceneGpu& sceneGpu, const ProbeLighting& probe,
                       const ShadingOptions& options, int inside, std::span<const Bind> shadowMaps) {
  const std::span<const Bind> sceneBinds = sceneGpu.binds();
  binds_.assign(sceneBinds.begin(), sceneBinds.end());  // (keeps its capacity: no per-frame allocation)
  findReceivers(scene, options, time);  // (as prepare found them at this time)
  opaqueCasterDraws_ = 0;
  binds_.insert(binds_.end(), shadowMaps.begin(), shadowMaps.end());
  // Last frame the tone mapper (or a reader of the display image) read the target and the depth
  // was written: both are cleared now.
  ImageState targetBefore{readyState().stage, VK_ACCESS_2_NONE, VK_IMAGE_LAYOUT_UNDEFINED};
  ImageState depthBefore{state::depthAttachment.stage, state::depthAttachment.access, VK_IMAGE_LAYOUT_UNDEFINED};
  // The sky: drawn after the opaque objects where none is, or (a still camera) copied in first.
  const SkyCache::Step skyStep = skyCache_.plan(skyInputs(sceneGpu.uniforms(), sceneBinds, target_ == Target::Display), options.keepStillSky);
  auto drawSky = [&](VkCommandBuffer c) {
    bindProgram(ctx_, c, sky_, {}, sceneBinds);
    vkCmdDraw(c, 3, 1, 0, 0);
  };
  if (skyStep == SkyCache::Step::Fill) skyCache_.fill(cmd, depth_, depthBefore, drawSky);
  const bool skyCopied = skyStep != SkyCache::Step::Draw;
  if (skyCopied) {  // (copyTo leaves the target a colour attachment that holds the sky)
    skyCache_.copyTo(cmd, output_, targetBefore);
    pipelineBarrier(cmd, {}, {imageBarrier(depth_.image, depthBefore, state::depthAttachment, {}, VK_IMAGE_ASPECT_DEPTH_BIT)});
  } else {
    pipelineBarrier(cmd, {},
                    {imageBarrier(output_.image, targetBefore, state::colorAttachment),
                     imageBarrier(depth_.image, depthBefore, state::depthAttachment, {}, VK_IMAGE_ASPECT_DEPTH_BIT)});
  }

  const uint32_t w = output_.desc.width, h = output_.desc.height;
  const glm::mat4 viewProj = viewProjection(scene.camera, float(w) / float(h));
  // The objects and then the sky cover every pixel, or the objects draw over the sky copied in;
  // the depth cleared to the far plane (reversed-Z: 0).
  beginColorDepthRendering(cmd, output_.view, skyCopied ? VK_ATTACHMENT_LOAD_OP_LOAD : VK_ATTACHMENT_LOAD_OP_DONT_CARE, depth_.view, 0.0f,
                           w, h);
  const VkRect2D scissor{{0, 0}, {w, h}};  // (the shadow rects' draws set their own, then this again)

  // Each object draws its shape's triangle range (indexed, SceneGpu::indices): the same
  // triangles and the same objectTransform the probe's ray tracing uses, with its variant. Opaque
  // (and masked) objects first, then the sky, then blended ones from far to near (by their bounds'
  // centres: glTF's BLEND is "over" what lies behind, and the order is per object, not per pixel).
  std::vector<uint32_t>& opaque = opaque_;
  std::vector<uint32_t>& blended = blended_;
  std::vector<float>& distance = distance_;
  opaque.clear();
  blended.clear();
  distance.assign(scene.objects.size(), 0.0f);
  culled_.assign(scene.objects.size(), 0u);
  bounds_.resize(scene.objects.size());
  culledObjects_ = 0;
  silhouetteSpheres_ = 0;
  // Each object's distance from the camera, by its bounds' centre, and whether it is outside the
  // view. A sphere's bounds are widened to its circumscribed polygon (of its coarsest
  // tessellation): beside the view the polygon's margin is discarded (shade_main.glsl), but at the
  // near and far planes the polygon's depth decides what is clipped, and it lies nearer than the
  // sphere.
  for (uint32_t i = 0; i < uint32_t(scene.objects.size()); ++i) {
    const Object& o = scene.objects[i];
    auto b = objectBounds(scene, o, time);
    bounds_[i] = b;
    distance[i] = glm::length(0.5f * (b[0] + b[1]) - scene.camera.position);
    if (!options.cullOutsideView) continue;
    if (o.type == Object::Type::Sphere) {
      const uint32_t coarsest = scene.geometry.sphereLods.empty() ? PRISM_SPHERE_SEGMENTS : scene.geometry.sphereLods.back().segments;
      const glm::vec3 c = 0.5f * (b[0] + b[1]), half = 0.5f * (b[1] - b[0]) * float(1.001 / std::cos(PRISM_SPHERE_FACE_ANGLE(coarsest)));
      b = {c - half, c + half};
    }
    culled_[i] = outsideView(viewProj, b) ? 1u : 0u;
    culledObjects_ += culled_[i];
  }
  for (uint32_t i = 0; i < uint32_t(scene.objects.size()); ++i)
    if (!culled_[i]) (scene.materials.at(scene.objects[i].material).alphaMode == Material::AlphaMode::Blend ? blended : opaque).push_back(i);
  // The opaque ones by their pipeline, and near to far within one (ties by index): each variant
  // bound once (lavapipe pays each bind and push of the descriptors), and the early depth test
  // leaves more of the farther ones' pixels unshaded. What hides what is the depth test's, in any
  // order.
  std::vector<uint64_t>& key = drawKey_;
  key.assign(scene.objects.size(), 0u);
  for (uint32_t i : opaque) key[i] = variantKey(objectVariant(scene, options, i, inside), scene.objects[i]);
  std::sort(opaque.begin(), opaque.end(), [&](uint32_t a, uint32_t b) {  // (a total order: no allocation, as stable_sort's)
    return key[a] != key[b] ? key[a] < key[b] : distance[a] != distance[b] ? distance[a] < distance[b] : a < b;
  });
  std::sort(blended.begin(), blended.end(),  // (ties by index: the same order every frame)
            [&](uint32_t a, uint32_t b) { return distance[a] != distance[b] ? distance[a] > distance[b] : a < b; });
  vkCmdBindIndexBuffer(cmd, sceneGpu.indices(), 0, VK_INDEX_TYPE_UINT32);  // (the objects' draws are indexed: shade.vert)
  const Program* bound = nullptr;
  auto drawWith = [&](const Program& program, const glm::mat4& model, const Object& o, uint32_t i, const SphereLod& lod,
                      const DrawCasters& casters) {
    if (bound != &program) {
      bound = &program;
      bindProgram(ctx_, cmd, *bound,
                  {Bind::sampled(PRISM_BIND_PROBE, probe.prefiltered, probe.sampler),
                   Bind::buf(PRISM_BIND_SH, probe.irradianceSH),
                   Bind::sampled(PRISM_BIND_PROBE_DISTANCE, probe.radiance, nearest_),
                   Bind::sampled(PRISM_BIND_SPHERE_MAP, probe.sphereMap, probe.sphereSampler)},
                  binds_);
    }
    pushConstants(cmd, *bound,
                  gpu::DrawPush{model, o.material, lod.segments, i, casters.list, casters.ends});
    vkCmdDrawIndexed(cmd, 3 * lod.range.triangleCount, 1, 3 * lod.range.firstTriangle, int32_t(lod.range.firstVertex), 0);
  };
  auto program = [&](uint64_t key) -> const Program& {
    auto it = variants_.find(key);
    if (it == variants_.end()) throw Error("shading pass: variant not prepared (call prepare)");
    return it->second;
  };
  auto draw = [&](uint32_t i) {
    const Object& o = scene.objects[i];
    const Material& m = scene.materials.at(o.material);
    const uint32_t v = objectVariant(scene, options, i, inside);
    if (v & PRISM_VARIANT_OPAQUE_CASTERS) ++opaqueCasterDraws_;
    const bool sphere = o.type == Object::Type::Sphere;
    // (A textured sphere's coordinates are its tessellation's; a double-sided or BLEND one shows
    // its back faces, which the octagon has not.)
    const uint32_t tessellated = PRISM_VARIANT_TEXTURED | PRISM_VARIANT_DOUBLE_SIDED | PRISM_VARIANT_INSIDE | PRISM_VARIANT_BLEND;
    const bool silhouette = sphere && options.sphereSilhouettes && !(v & tessellated) && drawsSilhouette(scene, i, time, bounds_);
    silhouetteSpheres_ += silhouette;
    // The octagon is placed by its own matrix (silhouettePlacement) and drawn as a shape that is not
    // a sphere's tessellation (no segments: shade.vert leaves its vertices where they are).
    const SphereLod lod = silhouette ? SphereLod{0u, scene.geometry.sphereSilhouette}
                          : sphere   ? sphereLodFor(scene, o, time, h, (v & PRISM_VARIANT_TEXTURED) != 0u)
                                     : SphereLod{0u, o.geometry};
    const glm::mat4 model = silhouette ? silhouettePlacement(scene.camera, o, time) : objectTransform(o, time);
    // Its shadow rays test only the objects that can shadow it (casters_), in each shadow rect only
    // those whose shadow can fall there (rectCasters_).
    if (!splits(scene, options, i, inside) || !shadowRects(scene, i, viewProj, w, h, balls_, rects_, &rectCasters_)) {
      // (Seen from inside, a convex object's far side lies between its inner surface and a light.)
      drawWith(program(variantKey(v, o)), model, o, i, lod,
               drawCasters(scene, int(i) == inside || !options.cullShadowCasters ? ~0u : casters_.at(i)));
      return;
    }
    // With shadow rays inside the rects, then without them over the whole image: the second draw
    // meets the first's depth where it drew (the same polygon through the same vertex code,
    // shade.vert) and the depth test (greater) leaves those pixels before they are shaded.
    for (size_t k = 0; k < rects_.size(); ++k) {
      vkCmdSetScissor(cmd, 0, 1, &rects_[k]);
      drawWith(program(variantKey(v, o)), model, o, i, lod,
               drawCasters(scene, options.cullShadowCasters ? rectCasters_[k] & casters_.at(i) : ~0u));
    }
    vkCmdSetScissor(cmd, 0, 1, &scissor);
    drawWith(program(variantKey(variantOf(o, m, options, false, false), o)), model, o, i, lod, DrawCasters{});
  };
  for (uint32_t i : opaque) draw(i);
  // The sky: every pixel no opaque object covers (the depth is still the cleared far plane there).
  if (!skyCopied) drawSky(cmd);
  bound = nullptr;
  for (uint32_t i : blended) draw(i);
  vkCmdEndRendering(cmd);
  pipelineBarrier(cmd, {}, {imageBarrier(output_.image, state::colorAttachment, readyState())});
}

}  // namespace prism
