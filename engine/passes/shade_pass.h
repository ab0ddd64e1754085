// The graphics pass: the environment behind everything, then the objects rasterized with
// dynamic rendering into an HDR target, shaded with the frame's probe.
#pragma once
#include <array>
#include <map>
#include <vector>

#include "passes/hdr_target.h"
#include "passes/sky_cache.h"
#include "passes/sphere_lod.h"
#include "scene/scene.h"
#include "shared.h"
#include "vk/barriers.h"
#include "vk/pipeline.h"
#include "vk/resources.h"

namespace prism {

class SceneGpu;

// How the shading pass uses the probe (switchable per frame: FrameUniforms.shading).
struct ShadingOptions {
  enum class Fresnel : uint32_t { Exact = 0, Schlick = 1 };
  // Mix: Fresnel-weighted reflection + refraction; the other two show one term alone (unweighted).
  enum class Mode : uint32_t { Mix = 0, Reflection = 1, Refraction = 2 };
  // Local correction of probe lookups: none (the environment is far away), box projection
  // (Lagarde 2012, against the probe's proxy box), a march along the probe's distance channel, or
  // a trace of the scene: a sharp lookup shades the surface the ray meets where it is, a rough one
  // reads the probe towards it (probe_shading.glsl, probeRadiance).
  enum class Correction : uint32_t { None = 0, Box = 1, March = 2, Trace = 3 };
  // Where reflection and refraction are looked up: the prefiltered cube, or a sphere map made from
  // it for the current view (the lecture's classic, view dependent; the lecture: docs/CONVENTIONS.md, *Sources*).
  enum class Lookup : uint32_t { Cube = 0, SphereMap = 1 };
  Fresnel fresnel = Fresnel::Exact;
  Mode mode = Mode::Mix;
  Correction correction = Correction::None;
  Lookup lookup = Lookup::Cube;
  bool dispersion = true;  // per-channel IOR for materials with dispersion > 0
  bool shadows = true;     // direct lights cast shadows
  // How the shading pass finds them (the probe render and the reference always trace rays):
  // shadow rays through the scene, the lights' shadow maps (ShadowMapPass), or Auto, the measured
  // choice (docs/BENCHMARKS.md): maps where every object is opaque (shadowMapsSuffice), rays where
  // glass, BLEND or MASK need what a depth map cannot hold. The Renderer resolves Auto (the
  // shading pass itself takes Auto as rays). Fixed for a renderer's life, as `shadows` is.
  enum class ShadowTechnique : uint32_t { Auto = 0, Rays = 1, Map = 2 };
  ShadowTechnique shadowTechnique = ShadowTechnique::Auto;
  // Texels per side of each view of a light (maps); 0: autoShadowMapSize of the image (the Renderer resolves it).
  uint32_t shadowMapSize = 0;
  // Shadow rays: traced only from objects that some object can shadow this frame (shadowReceivers;
  // the others are drawn by a variant without them: llvmpipe runs a branch not taken). false:
  // from every object (for comparison: the same image).
  bool cullShadowRays = true;
  // Shadow rays: an object that can be shadowed (and cannot shadow itself: a sphere, box or
  // plane; not blended) is drawn with them only inside the screen rects its shadows can fall in
  // (shadowRects), and by the variant without them everywhere else: llvmpipe runs every branch of
  // a shader whatever its lanes take, and its early depth test keeps the second draw off the
  // pixels the first drew. false: with shadow rays at every pixel (for comparison: the same image).
  bool splitShadowRays = true;
  // Shadow rays (without the top level): a draw's rays test only the spheres, boxes and planes whose
  // shadow can fall where it draws (shadowReceivers' casters, shadowRects' per rect; drawCasters),
  // not every object. false: every object (for comparison: the same image).
  bool cullShadowCasters = true;
  // The fragment shaders read the objects, lights and materials as uniform blocks where they fit the device's
  // maxUniformBufferRange (sceneFitsUniformBlocks, scene_gpu.h). false: as storage buffers, for comparison
  // (the same image, within llvmpipe's rounding). Fixed for a renderer's life.
  bool uniformObjects = true;
  // Shadow rays of directional lights where the rays walk the top level: each tests the objects of
  // its cell of the light's grid alone (shadow_grids.h), in the shading pass, the probe render and
  // the reference. false: the top level (for comparison: the same image). Fixed for a renderer's life.
  bool shadowGrids = true;
  // A shadow ray that can meet only opaque surfaces stops at its first hit, the hit's surface and
  // material left out of the code (llvmpipe runs them for every shadow ray, hit or not): in the
  // shading pass a draw whose shadow rays meet no surface that lets light through (shadowReceivers'
  // seeThrough: PRISM_VARIANT_OPAQUE_CASTERS), in the probe render and the reference a scene whose
  // rays meet no such material. false: every shadow ray makes the surface it meets (for
  // comparison: the same image). Fixed for a renderer's life.
  bool opaqueShadowHits = true;
  // The sky of a still camera drawn once and copied in at the start of each later frame, its draw
  // left out (SkyCache, sky_cache.h: the camera, the environment and the exposure as the frame
  // before's). false: the sky drawn every frame where no opaque object is (for comparison: the
  // same image).
  bool keepStillSky = true;
  // An object whose bounds lie wholly outside the camera's view volume is not drawn (its draw
  // would make no fragment: outsideView). false: every object drawn (for comparison: the same image).
  bool cullOutsideView = true;
  // A sphere that nothing else comes near is drawn as the octagon around its outline instead of a
  // tessellation (drawsSilhouette; its pixels are the same: shaded on the analytic sphere, ordered
  // the same by the depth test). false: always a tessellation (for comparison: the same image).
  bool sphereSilhouettes = true;
};
const char* name(ShadingOptions::Fresnel v);
const char* name(ShadingOptions::Mode v);
const char* name(ShadingOptions::Correction v);
const char* name(ShadingOptions::Lookup v);
const char* name(ShadingOptions::ShadowTechnique v);


// What the shading pass reads of the frame's probe.
struct ProbeLighting {
  VkImageView prefiltered;  // cube, all levels, shader-read-only
  VkSampler sampler;
  uint32_t levels;
  VkBuffer irradianceSH;  // GpuSH
  VkImageView radiance;   // the probe's radiance cube (alpha: hit distance), for the distance march
  VkImageView sphereMap;  // SphereMapPass's map (read only when the options ask for it)
  VkSampler sphereSampler;
};

// Which objects can receive a shadow at `time` (one flag per object, in the scene's order): those
// with another object's bounds within reach of the rays from their own bounds to some light (the
// bounds' spheres, a sphere's own: the rays from a receiver's sphere to a directional light sweep
// the sphere's radius around a half-line, to a point or spot light around a segment; from an
// analytic sphere's lit half to a directional light, a half-cylinder); a mesh (or torus) can
// shadow itself, the convex shapes cannot. Conservative: never false where a shadow ray could hit.
// `balls`: scratch (each object's bounding sphere), kept by a caller that asks every frame.
// `casters` (optional): for each object, which objects (bit j: object j) its shadow rays can meet
// (itself where it can shadow itself), by the same test; every bit where the scene has over 32 objects.
// `seeThrough` (optional): for each object, whether its shadow rays can meet a surface that lets
// light through (seesThrough), by the same test; else their first hit stops all of the light
// (PRISM_VARIANT_OPAQUE_CASTERS).
void shadowReceivers(const Scene& scene, double time, std::vector<uint8_t>& receives, std::vector<glm::vec4>& balls,
                     std::vector<uint32_t>* casters = nullptr, std::vector<uint8_t>* seeThrough = nullptr);
// Whether a shadow ray that meets material m may go on through it: glTF's MASK or BLEND, or
// transmission where the metallic (its factor, or a metallic texture) can be below 1: what the
// shaders' lightThrough may let through.
bool seesThrough(const Material& m);

// A draw's shadow casters as the shading pass's shadow rays read them without the top level
// (DrawPush.casterList, casterEnds; trace.glsl's nearestOfDrawCasters): the spheres, boxes and planes of
// `mask` (bit j: object j) by shape in FrameUniforms::shapeEnds' order, 4 bits an index, and each
// shape's end, 8 bits a shape (the meshes are not listed: the rays test all of the scene's). A
// scene that walks the top level (over PRISM_FLAT_OBJECTS objects) gets zeros: its rays walk the
// top level over every object.
struct DrawCasters {
  uint32_t list = 0, ends = 0;
};
DrawCasters drawCasters(const Scene& scene, uint32_t mask);

// At most this many shadow rects an object (shadowRects), and at most this part of the object's
// own rect (its bounding sphere's on the screen) they may cover for its draw to be split.
constexpr size_t kMaxShadowRects = 4;
constexpr double kShadowRectsMostOfOwn = 0.6;
// The pixel rects (within the w x h image seen through viewProj) outside of which no shadow ray
// from object `receiver` can pass near another object's bounding sphere (`balls`, as
// shadowReceivers makes them): for each light and other object, the projection of the capsule its
// ball sweeps away from the light through the receiver's bounds (on a sphere, only as far as its
// lit side), within the receiver's own rect; merged down to kMaxShadowRects. Conservative. false
// where a light is not directional, a capsule reaches behind the camera (no bound), or the rects
// cover more than kShadowRectsMostOfOwn of the receiver's own rect: rays everywhere.
// `rectCasters` (optional): for each rect, the objects (bit j: object j, of at most 32) whose shadow
// can fall in it: those whose capsule's own rect meets it (a pixel of two overlapping rects is drawn
// by the first alone, and sees the casters of both).
bool shadowRects(const Scene& scene, uint32_t receiver, const glm::mat4& viewProj, uint32_t w, uint32_t h,
                 std::span<const glm::vec4> balls, std::vector<VkRect2D>& rects, std::vector<uint32_t>* rectCasters = nullptr);

// Whether the box `bounds` (world {min, max}) lies wholly outside the view volume of `viewProj`
// (clip space -w <= x, y <= w, 0 <= z <= w, Vulkan's): all of its corners outside one of the six
// planes (beyond it by more than 1e-5 of the terms its clip coordinates sum: float rounding),
// tested in homogeneous clip space, so corners behind the camera count too. false for bounds that
// are not finite. What is outside makes no fragment: a draw of it can be left out.
bool outsideView(const glm::mat4& viewProj, const std::array<glm::vec3, 2>& bounds);

class ShadePass {
 public:
  // What the pass writes: HDR radiance (an RGBA16F target, for the tone-mapping pass and HDR
  // read-backs), or the display image itself, the tone map fused into the pass (an RGBA8 target
  // holding TonemapPass's sRGB-encoded values at the camera's exposure: the same image without its
  // pass, display.glsl). Display draws nothing blended (BLEND is "over" in linear radiance): a
  // scene with a BLEND object is refused (prism::Error at prepare).
  enum class Target { Hdr, Display };
  ShadePass(const Context& ctx, uint32_t width, uint32_t height, Target target = Target::Hdr);

  // Creates the pipeline variants the scene's objects need under `options` (each variant once;
  // the first use of a variant pays its compilation, outside any recorded pass).
  // `inside`: the object the camera is inside (containingObject; -1 none), drawn from inside.
  // `time`: the frame's (which objects receive shadows, shadowReceivers).
  void prepare(const Scene& scene, const ShadingOptions& options, int inside = -1, double time = 0.0);
  // Whether some variant made so far traces shadow rays through the directional lights' grids
  // (its specialization constant 13: shadow_grids.h).
  bool tracesShadowGrids() const { return tracesShadowGrids_; }
  // The objects of the last record() whose shadow rays stop at their first hit (PRISM_VARIANT_OPAQUE_CASTERS).
  uint32_t opaqueCasterDraws() const { return opaqueCasterDraws_; }
  // How many of the last frame's objects were left undrawn, outside the view (cullOutsideView).
  uint32_t culledObjects() const { return culledObjects_; }
  // How many of the last frame's spheres were drawn as their outline's octagon (sphereSilhouettes).
  uint32_t silhouetteSpheres() const { return silhouetteSpheres_; }
  // Leaves the HDR target in `kHdrReadyState` for the tone mapper. prepare() must have seen `options`.
  // `sceneGpu`: the scene's buffers as updated for this frame (its bindings, its uniforms, from
  // which the sky is drawn: skyInputs, and its index buffer: the objects' draws are indexed).
  // `shadowMaps`: ShadowMapPass::binds(), where options ask for shadow maps (else empty).
  void record(VkCommandBuffer cmd, const Scene& scene, double time, const SceneGpu& sceneGpu, const ProbeLighting& probe,
              const ShadingOptions& options, int inside = -1, std::span<const Bind> shadowMaps = {});
  // The still camera's sky (ShadingOptions::keepStillSky): how many frames filled it and started from it.
  const SkyCache& skyCache() const { return skyCache_; }
  // The shade.frag variant (PRISM_VARIANT_* bits) object `o` is drawn with (`inside`: seen from
  // inside; `shadowed`: some object can shadow it, else shadow rays are left out; `opaqueCasters`:
  // its shadow rays meet only opaque surfaces, shadowReceivers' seeThrough).
  static uint32_t variant(const Object& o, const Material& m, const ShadingOptions& options, bool inside = false, bool shadowed = true,
                          bool opaqueCasters = false);
  size_t variantCount() const { return variants_.size(); }

  // The target (HDR radiance or the display image, by `target()`), left by record() in readyState().
  const Image& output() const { return output_; }
  Target target() const { return target_; }
  ImageState readyState() const { return target_ == Target::Hdr ? kHdrReadyState : kDisplayReadyState; }
  static constexpr VkFormat kHdrFormat = VK_FORMAT_R16G16B16A16_SFLOAT;
  static constexpr VkFormat kDisplayFormat = VK_FORMAT_R8G8B8A8_UNORM;  // sRGB-encoded values, as TonemapPass's
  static constexpr VkFormat formatOf(Target t) { return t == Target::Hdr ? kHdrFormat : kDisplayFormat; }
  static constexpr VkFormat kDepthFormat = VK_FORMAT_D32_SFLOAT;
  static constexpr ImageState kDisplayReadyState{VK_PIPELINE_STAGE_2_COLOR_ATTACHMENT_OUTPUT_BIT,
                                                VK_ACCESS_2_COLOR_ATTACHMENT_WRITE_BIT, VK_IMAGE_LAYOUT_GENERAL};

 private:
  const Context& ctx_;
  Target target_;
  Image output_, depth_;
  UniqueSampler nearest_;  // the distance channel: no blending across depth edges
  Program sky_;
  SkyCache skyCache_;
  Shader vertex_, fragment_, fragmentMap_;  // shade.frag, shade_map.frag (with the shadow maps)
  Shader fragmentUniform_, fragmentMapUniform_;  // the same with the objects a uniform block (uniformObjects)
  bool tracesShadowGrids_ = false;
  uint32_t opaqueCasterDraws_ = 0;
  uint32_t culledObjects_ = 0, silhouetteSpheres_ = 0;
  std::vector<uint8_t> culled_;  // per object, this frame: outside the view
  std::vector<std::array<glm::vec3, 2>> bounds_;  // per object, this frame: objectBounds
  std::array<size_t, 3> madeFor_{};  // the objects, lights and materials of the scene the variants were made for
  std::map<uint64_t, Program> variants_;  // by variant and shape
  std::vector<VkRect2D> rects_;  // shadowRects' of the object being drawn
  std::vector<uint32_t> rectCasters_;  // (and each one's casters)
  bool splits(const Scene& scene, const ShadingOptions& options, uint32_t object, int inside) const;
  // variant() with the target's bit (PRISM_VARIANT_DISPLAY).
  uint32_t variantOf(const Object& o, const Material& m, const ShadingOptions& options, bool inside, bool shadowed,
                     bool opaqueCasters = false) const {
    return variant(o, m, options, inside, shadowed, opaqueCasters) | (target_ == Target::Display ? PRISM_VARIANT_DISPLAY : 0u);
  }
  // The variant object `object` is drawn with this frame (findReceivers' receives_ and seeThrough_).
  uint32_t objectVariant(const Scene& scene, const ShadingOptions& options, uint32_t object, int inside) const;
  std::vector<uint32_t> opaque_, blended_;  // record()'s draw order, kept between frames (no per-frame allocation)
  std::vector<uint64_t> drawKey_;           // (the opaque ones' pipelines, by which they are drawn)
  std::vector<float> distance_;
  std::vector<uint8_t> receives_;  // shadowReceivers of the frame being prepared and recorded
  std::vector<uint32_t> casters_;  // (and each object's casters)
  std::vector<uint8_t> seeThrough_;  // (and whether its shadow rays can meet a surface that lets light through)
  std::vector<glm::vec4> balls_;   // (its scratch)
  void findReceivers(const Scene& scene, const ShadingOptions& options, double time);
  std::vector<Bind> binds_;  // the scene's and the shadow maps' bindings
};

}  // namespace prism
