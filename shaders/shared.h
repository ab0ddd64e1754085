// Structs and constants shared by C++ and GLSL; the C++ half checks sizes and offsets. Buffer
// structs are made of 16-byte members (vec4 / uvec4 / mat4) so std140, std430 and C++ agree.
// Push-constant structs have named 4-byte scalars (uint / float; std430, which push constants use,
// and C++ lay those out alike), after a leading mat4 where there is one.
#ifndef PRISM_SHARED_H
#define PRISM_SHARED_H

#ifdef __cplusplus
#include <cstddef>
#include <cstdint>
#include <glm/glm.hpp>
namespace prism::gpu {
using vec4 = glm::vec4;
using uvec4 = glm::uvec4;
using mat4 = glm::mat4;
using uint = std::uint32_t;
#endif

// Workgroup sizes (compute shaders use them in layout(local_size_x = ...); the C++ side checks them
// against the SPIR-V it loads and divides dispatches by them).
#define PRISM_PROBE_GROUP 8
// The probe render's phases (probe_render.glsl's specialization constant 0): all in one dispatch;
// or first the rays alone, each miss written, each row of a group's texels (PRISM_PROBE_GROUP of
// them) with a hit listed, then those rows shaded, a row of a group each (an indirect dispatch).
#define PRISM_PROBE_ONE_PASS 0u
#define PRISM_PROBE_TRACE 1u
#define PRISM_PROBE_SHADE_ROWS 2u
#define PRISM_PROBE_CLASSIFY 3u  // instead of the rays, where only some things moved: the rows with a texel that may show them, listed (from what each holds)
// The probe render kept where nothing it depends on moved (ProbePush.changes, ProbeChanges): at
// most this many spheres, each bounding an object where it was at the last render and where it is
// now; ProbePush.changes = PRISM_PROBE_ALL_CHANGED renders every texel.
#define PRISM_PROBE_CHANGES 16u
#define PRISM_PROBE_ALL_CHANGED 0xFFFFFFFFu
#define PRISM_MIP_GROUP 8
#define PRISM_TONEMAP_GROUP 8
#define PRISM_TEST_GROUP 64
#define PRISM_PREFILTER_GROUP 8
#define PRISM_BRIGHT_GROUP 256   // bright_split.comp: lanes per workgroup
#define PRISM_BRIGHT_TEXELS_PER_LANE 16  // bright_split.comp: each group scans 256 x 16 texels
#define PRISM_BRIGHT_CAPACITY 1024  // entries a BrightList holds at most (settings choose fewer)
// Candidate thresholds: t_k = 4 x mean x 2^(k/4) with the quarter octaves linear in between,
// t_k = 4 mean 2^(k >> 2) (1 + (k & 3) / 4), k = 0 .. 95 (24 octaves).
#define PRISM_BRIGHT_LEVELS 96
// Phases of the split (BrightPush.phase), three dispatches: per group, count its texels per
// candidate; one group: choose the threshold and each group's first entry; per group, write.
#define PRISM_BRIGHT_COUNT 0u
#define PRISM_BRIGHT_SELECT 1u
#define PRISM_BRIGHT_WRITE 2u
#define PRISM_SH_GROUP 256
#define PRISM_LUT_GROUP 64  // the BRDF table's size: one workgroup per row
#define PRISM_SPHERE_GROUP 8
#define PRISM_REFERENCE_GROUP 8

// Descriptor bindings (set 0, push descriptors).
#define PRISM_BIND_FRAME 0       // FrameUniforms (uniform buffer)
#define PRISM_BIND_TLAS 1        // GpuBvhNode[]: the top level over the objects' world boxes (storage buffer, rewritten each frame; ObjectBvh)
#define PRISM_BIND_MATERIALS 2   // GpuMaterial[] (storage buffer)
#define PRISM_BIND_LIGHTS 3      // GpuLight[] (storage buffer)
#define PRISM_BIND_ENV 4         // distant environment, a cube with mips (combined image sampler)
#define PRISM_BIND_PROBE 5       // the probe cube (combined image sampler)
#define PRISM_BIND_TARGET 6      // a storage image written by a compute pass
#define PRISM_BIND_SOURCE 7      // an image read by a compute pass
#define PRISM_BIND_VERTICES 8    // GpuVertex[] of every shape, object space (storage buffer)
#define PRISM_BIND_OBJECTS 9     // GpuObject[] (storage buffer, rewritten each frame; the shading pass reads it as a uniform one where it fits)
#define PRISM_BIND_BVH 10        // GpuBvhNode[] of every mesh (storage buffer)
#define PRISM_BIND_TRIANGLES 11  // GpuTriangle[] of every shape (storage buffer)
#define PRISM_BIND_ENV_SH 12     // GpuSH irradiance of the distant environment (uniform buffer)
#define PRISM_BIND_PROBE_DISTANCE 13  // the probe's radiance cube, alpha = hit distance (nearest sampler)
#define PRISM_BIND_SPHERE_MAP 14      // the sphere map made from the prefiltered probe (combined image sampler)
#define PRISM_BIND_REFERENCE 15       // the reference renderer's output (storage image)
#define PRISM_BIND_TEXTURES 16        // materials' colour textures (base colour, emissive): one sRGB 2D array, a layer each
#define PRISM_BIND_LINEAR_TEXTURES 17 // materials' data textures (metallic-roughness, normal, occlusion, transmission, thickness): one linear 2D array, a layer each
#define PRISM_BIND_MATERIAL_TEXTURES 18  // GpuMaterialTextures[], one per material (storage buffer; read only where textures are)
#define PRISM_BIND_TLAS_OBJECTS 19       // uint[]: the object indices the top level's leaves hold (storage buffer, with PRISM_BIND_TLAS)

// The textures a material can sample (GpuMaterialTextures.textures[i]); base colour, emissive and
// specular colour read the sRGB array, the others the linear one.
#define PRISM_TEXTURE_BASE_COLOR 0
#define PRISM_TEXTURE_EMISSIVE 1
#define PRISM_TEXTURE_METALLIC_ROUGHNESS 2  // glTF: B metallic, G roughness
#define PRISM_TEXTURE_NORMAL 3              // tangent space, rgb = (n + 1) / 2; GpuTexture.info.w: its scale
#define PRISM_TEXTURE_OCCLUSION 4           // R; GpuTexture.info.w: its strength
#define PRISM_TEXTURE_TRANSMISSION 5        // KHR_materials_transmission: R
#define PRISM_TEXTURE_THICKNESS 6           // KHR_materials_volume: G
#define PRISM_TEXTURE_SPECULAR 7            // KHR_materials_specular: A, the specular factor
#define PRISM_TEXTURE_SPECULAR_COLOR 8      // KHR_materials_specular: rgb (sRGB: read from the colour array)
#define PRISM_MATERIAL_TEXTURES 9

// Prefilter bindings (their own programs, so they may reuse numbers freely).
#define PRISM_BIND_KERNEL 20     // GpuTap[] fixed-kernel taps (storage buffer)
#define PRISM_BIND_SH 21         // GpuSH irradiance coefficients (written as a storage buffer, read by the shading pass as a uniform one)
#define PRISM_BIND_BRDF_LUT 22   // split-sum BRDF table (combined image sampler)
#define PRISM_BIND_BRIGHT 23     // BrightList: the source's brightest texels, integrated exactly (storage buffer)
#define PRISM_BIND_SOURCE_VIEW 24  // a second view of a compute pass's source: all mips, or one level as layers
#define PRISM_BIND_MIRROR 25     // the prefiltered cube's mirror level, written by bright_split.comp (storage image)
#define PRISM_BIND_BRIGHT_COUNTS 26  // bright_split.comp's per-group counts per candidate, then each group's first entry (storage buffer)
#define PRISM_BIND_SHADOW_MAP 27     // the lights' shadow maps: one D32 2D array, a layer per view (comparison sampler)
#define PRISM_BIND_SHADOW_VIEWS 28   // GpuShadowView[], one per layer of the shadow maps (storage buffer)
#define PRISM_BIND_ENV_SAMPLES 29    // GpuEnvSample[]: the reference's table for drawing directions of the environment (storage buffer)
#define PRISM_BIND_MOMENTS 30        // a cube's luminance moments, then its quadrature cells' centroids and spreads (CubeMoments; a storage image of one mip, or every mip as a 2D array)
#define PRISM_BIND_SAMPLE_TABLE 31   // prefilter.comp: a level's importance samples, made once (vec4[]: the local direction, its n.l in z; w the LOD) (uniform buffer)
#define PRISM_BIND_REFERENCE_SUMS 32  // reference.comp: the sums its slices carry (GpuGatherSums[]) (storage buffer)
#define PRISM_BIND_LOOP_BUDGET 33  // uvec4, x: the pass's invocations whose loops ran out of the device's budget (loop_budget.glsl; LoopBudgetCount) (storage buffer)
#define PRISM_BIND_PROBE_ROWS 34   // ProbeRows: the probe render's rows of texels whose rays hit something (storage buffer; its head the second dispatch's indirect arguments)
#define PRISM_BIND_PROBE_TILES 35  // the objects each tile of the probe's faces may see (storage buffer, rewritten with the probe's state; ProbeTiles below)
#define PRISM_BIND_SHADOW_GRIDS 36  // the objects each cell of a directional light's grid may shadow (storage buffer, rewritten each frame; shadow grids below)
#define PRISM_BIND_PROBE_CHANGES 37  // ProbeChanges: the bounds of what moved in the probe's view since its last render (uniform buffer)

// Prefilter methods (prefilter.comp's specialization constant 0).
#define PRISM_PREFILTER_MIRROR 0u      // level 0: one fetch per texel, no filtering
#define PRISM_PREFILTER_IMPORTANCE 1u  // GGX importance sampling with per-sample LOD (Krivanek & Colbert)
#define PRISM_PREFILTER_KERNEL 2u      // fixed taps per level, fitted offline (after Manson & Sloan 2016)
#define PRISM_PREFILTER_QUADRATURE 3u  // hierarchical quadrature over the source's mips, with their luminance moments

// GpuObject.info.x: the shape, in object space (docs/SCENE.md gives the object transform).
#define PRISM_OBJECT_SPHERE 0u  // analytic unit sphere at the origin
#define PRISM_OBJECT_BOX 1u     // analytic cube [-1, 1]^3
#define PRISM_OBJECT_PLANE 2u   // analytic square [-1, 1]^2 in y = 0, two-sided
#define PRISM_OBJECT_MESH 3u    // triangles through the mesh's BVH

// The tessellation spheres are rasterized with. The raster draws it enlarged to contain the
// analytic sphere (its faces' planes lie at least cos(a) from the center, a the angular radius of
// one face); the fragment shader then shades the analytic sphere and discards what misses it.
// The finest (an object's own range, what the shadow maps draw), then PRISM_SPHERE_LODS - 1
// coarser ones, each with half the segments and rings of the one before: the shading pass draws
// the coarsest whose polygon lies at most PRISM_SPHERE_LOD_PIXELS in front of the sphere on the
// screen (its depth decides what hides what; SphereLod, sphereLodFor).
#define PRISM_SPHERE_SEGMENTS 96
#define PRISM_SPHERE_RINGS 48
#define PRISM_SPHERE_LODS 4
#define PRISM_SPHERE_LOD_PIXELS 1.0
// The angular radius a of one face of a UV sphere of `segments` segments and segments / 2 rings
// (the circumscribed polygon's vertices lie at 1 / cos(a)): shade.vert and sphereLodFor.
#define PRISM_SPHERE_FACE_ANGLE(segments) (1.4142135623730951 * 3.14159265358979323846 / float(segments))
// A sphere drawn as its silhouette: an octagon facing the camera in the plane of the sphere's
// outline (SceneGeometry::sphereSilhouette, placed by silhouettePlacement's matrix), its vertices
// PRISM_SILHOUETTE_SCALE times the outline's radius from its centre, so that its sides
// lie 1 % beyond the outline and it covers every pixel of the sphere. Six triangles where the
// coarsest UV sphere has 144 (measured: docs/BENCHMARKS.md). It lies within PRISM_SILHOUETTE_SCALE
// r of the sphere's centre, so it is drawn only where no other object's bounds come that near
// (drawsSilhouette), where what hides what is the same.
#define PRISM_SILHOUETTE_SCALE (1.01 / 0.92387953251128674)  // (1 + 1 %) / cos(pi / 8)

// Specialization constant 1 of every shader that traces rays (trace.glsl): the shapes there are to
// intersect, bit (1 << PRISM_OBJECT_*) each; code for the others is left out of the pipeline.
#define PRISM_SHAPES_ALL 15u
// Specialization constant 2 of the same shaders: 1 when some material the rays can hit samples a
// texture or some object has vertex colours (else the texture coordinates, colours and the lookups
// are left out). Constant 3: 1 when some material is not opaque (glTF alphaMode MASK or BLEND: a
// ray goes on through what it does not cover). Constant 4: 1 when direct lights cast shadows.
// Constant 5: 1 when some material has KHR_materials_specular (else its arithmetic is left out).

// GpuMaterial.volume.w: the coverage mode (glTF's alphaMode).
#define PRISM_ALPHA_OPAQUE 0u
#define PRISM_ALPHA_MASK 1u   // covered where alpha >= the cutoff (GpuMaterial.attenuation.a)
#define PRISM_ALPHA_BLEND 2u  // covers alpha of what is behind

// Texture wrap modes (GpuMaterial.textures.z: S in bits 0-1, T in bits 2-3), as glTF's samplers.
#define PRISM_WRAP_REPEAT 0u
#define PRISM_WRAP_CLAMP 1u
#define PRISM_WRAP_MIRROR 2u
// Texture minification filters (GpuTexture.info.z bits 5-7), glTF's: trilinear (LINEAR_MIPMAP_LINEAR,
// the default), without mips, from the nearest mip, nearest texels between two mips.
#define PRISM_MIN_TRILINEAR 0u
#define PRISM_MIN_NEAREST 1u
#define PRISM_MIN_LINEAR 2u
#define PRISM_MIN_NEAREST_MIP_NEAREST 3u
#define PRISM_MIN_LINEAR_MIP_NEAREST 4u
#define PRISM_MIN_NEAREST_MIP_LINEAR 5u

// Surfaces a ray looks through (glTF alphaMode MASK or BLEND) before it takes what lies beyond as
// the environment.
#define PRISM_COVERAGE_LAYERS 8

// Deepest BVH the shaders' traversal stack holds (the builder never goes deeper).
#define PRISM_BVH_STACK 64
// Scenes of at most this many objects are traced by testing every object in order: their top level
// costs more than it saves (measured on lavapipe: docs/BENCHMARKS.md, "Cost against scene size").
#define PRISM_FLAT_OBJECTS 8

// The probe's tiles (engine/passes/probe_tiles.h): every ray of the probe render leaves from the
// probe, so an object can only be hit by the rays whose directions fall inside the cone it
// subtends there. Each face is cut into square tiles of PRISM_PROBE_TILE_SIDE(n) texels (whole
// workgroups: at most 32 a side), and each tile lists the objects whose bounding balls reach into
// it; a ray tests its tile's objects alone, a loop a shape, with no walk of a tree. The buffer
// (uint words): the four shapes' ends in the object list (as FrameUniforms::shapeEnds), that list
// (the objects but the hero, by shape, by index within a shape), then per tile (face by face, rows
// of tiles top to bottom, left to right) a bit per entry of the list, W = ceil(entries / 32) words.
// For scenes of at most PRISM_PROBE_TILE_OBJECTS objects (beyond, the rays walk the top level).
#define PRISM_PROBE_TILE_SIDE(n) (PRISM_PROBE_GROUP * (((n) + 255u) / 256u))
#define PRISM_PROBE_TILE_OBJECTS 1024u
// A directional light's shadow grid (engine/passes/shadow_grids.h): its shadow rays are parallel, so
// an object can only stop those whose line passes through its bounding ball, whose projection on a
// plane across the light is a disk. Where the rays walk the top level (more than PRISM_FLAT_OBJECTS
// objects, at most PRISM_PROBE_TILE_OBJECTS), each directional light gets a square grid of
// PRISM_SHADOW_GRID cells a side on that plane, over the disks of all objects, and each cell lists
// the disks that reach into it; a shadow ray tests its cell's objects alone, a loop a shape. The
// buffer (uint words): the four shapes' ends in the object list, that list (every object, by shape,
// by index within a shape), then a head per light of the scene (PRISM_SHADOW_GRID_HEAD words: the
// plane's axes u and v, each with the grid's first coordinate on it, as float bits, then the cells
// per world unit, 1 where the light has a grid, and where its cells start in the words after the
// shapes' ends), then per light with a grid its cells (row by row along v, each a bit per entry of
// the list, W = ceil(entries / 32) words) and one more, for points off the grid (the objects
// without finite bounds).
#define PRISM_SHADOW_GRID 32u
#define PRISM_SHADOW_GRID_HEAD 12u

// Rays start this far (world units) from their origin: no self-hits at t = 0.
#define PRISM_RAY_TMIN 1e-4

// The shading pass's variants (specialization constant 0 of shade.frag, one pipeline per variant in
// use): what one object's material and the frame's options need, so that each pipeline holds only
// that code (a CPU rasterizer runs both sides of a branch).
#define PRISM_VARIANT_TRANSMISSION 1u    // refraction through the object (transmission > 0, or refraction mode)
#define PRISM_VARIANT_DISPERSION 2u      // one refracted path per channel
#define PRISM_VARIANT_SPHERE 4u          // shaded on the analytic sphere
#define PRISM_VARIANT_SCHLICK 8u         // Schlick's Fresnel (else exact)
#define PRISM_VARIANT_SPHERE_MAP 16u     // look up the sphere map (else the cube)
#define PRISM_VARIANT_CORRECTION_SHIFT 5u  // 2 bits: 0 none, 1 box projection, 2 distance march, 3 scene trace
#define PRISM_VARIANT_MODE_SHIFT 7u        // 2 bits: 0 Fresnel mix, 1 reflection only, 2 refraction only
#define PRISM_VARIANT_TEXTURED 512u        // the material samples a texture, or the object has vertex colours
#define PRISM_VARIANT_ALPHA_MASK 1024u     // glTF alphaMode MASK: discarded below the cutoff
#define PRISM_VARIANT_BLEND 2048u          // glTF alphaMode BLEND: drawn after the sky, premultiplied "over"
#define PRISM_VARIANT_DOUBLE_SIDED 4096u   // glTF doubleSided: no culling, back faces shaded with the frame turned
#define PRISM_VARIANT_SHADOWS 8192u        // direct lights cast shadows on it (rays through the whole scene; without maps, left out where nothing can: shadowReceivers)
#define PRISM_VARIANT_SPECULAR 16384u      // the material has KHR_materials_specular (specialization constant 5)
#define PRISM_VARIANT_SHADOW_MAP 32768u    // shadows looked up in the lights' shadow maps (shade_map.frag) instead of traced
#define PRISM_VARIANT_INSIDE 65536u        // the camera is inside this closed object: its inner faces drawn, seen from inside
#define PRISM_VARIANT_DISPLAY 131072u      // the tone map fused: writes the display value (display.glsl) into an RGBA8 target
#define PRISM_VARIANT_OPAQUE_CASTERS 262144u  // its shadow rays meet only opaque surfaces (shadowReceivers' seeThrough): the first hit stops the light (constant 14: PRISM_SHADOW_HITS_OPAQUE)

// Specialization constant 14 of the shaders that trace shadow rays (scene.glsl's lightThrough):
// what a shadow ray's hit may let through.
#define PRISM_SHADOW_HITS_OPAQUE 0u       // nothing: the rays meet only opaque surfaces
#define PRISM_SHADOW_HITS_BY_MATERIALS 1u // what coverage and transmission say, where some material has them (constants 3 and 6)
#define PRISM_SHADOW_HITS_READ 2u         // the hit's surface and material read in any case (for comparison)
// Specialization constant 4 (kShadowsOn, scene.glsl): how direct lights are shadowed.
#define PRISM_SHADOWS_OFF 0u
#define PRISM_SHADOWS_RAYS 1u  // shadow rays through the scene (lightThrough)
#define PRISM_SHADOWS_MAP 2u   // the lights' shadow maps (shadowMapVisibility; shade_map.frag only)
#define PRISM_SPOT_SINGLE_VIEW_COS 0.5  // a spot whose outer cone is within 60 degrees has one shadow view, a wider one six
#define PRISM_CORRECTION_NONE 0u
#define PRISM_CORRECTION_BOX 1u
#define PRISM_CORRECTION_MARCH 2u
#define PRISM_CORRECTION_TRACE 3u
// Trace correction applies to materials rougher than this only through a roughness texture
// (ShadePass::variant): wider lobes read the probe along their own directions.
#define PRISM_TRACE_MAX_ROUGHNESS 0.5f
#define PRISM_MODE_MIX 0u
#define PRISM_MODE_REFLECTION 1u
#define PRISM_MODE_REFRACTION 2u

// Internal paths followed inside a transparent object (each exit splits off a transmitted ray and
// reflects the rest back inside); the reference renderer's deepest path and its ray stack.
#define PRISM_INTERIOR_BOUNCES 8
#define PRISM_REFERENCE_DEPTH 10
#define PRISM_REFERENCE_STACK 24
// Where a reference path ends on a rough or diffuse surface (up to PRISM_REFERENCE_GATHER_DEPTH
// bounces from the camera), its light is gathered by Monte Carlo (ReferencePush.raysPerLobe rays
// for each of three strategies: GGX, cosine and the environment's luminance, combined by multiple
// importance sampling; Hammersley points shifted per pixel); deeper, it is shaded locally, as the probe render shades what it sees. With depth 1 only
// the surfaces the camera sees directly are gathered: what a mirror or glass shows is shaded exactly
// as in the probe, so its error against the reference is the geometry of environment mapping
// (parallax, resolution, missing self-reflection), not a different lighting model.
#define PRISM_REFERENCE_GATHER_DEPTH 1
// Gathers a reference path may leave pending for after its walk (reference.comp); more are shaded locally.
#define PRISM_REFERENCE_GATHERS 2u
// Steps of the distance-channel march (geometric), then bisection steps on the crossing.
#define PRISM_MARCH_STEPS 32
#define PRISM_MARCH_REFINE 6

#define PRISM_LIGHT_DIRECTIONAL 0u
#define PRISM_LIGHT_POINT 1u
#define PRISM_LIGHT_SPOT 2u

// Largest finite fp16 value: radiance is clamped to it before an RGBA16F store.
#define PRISM_HALF_MAX 65504.0
// Radiance stored in fp32 is clamped here (finite, far above any real sky: a 1e6 sun passes).
#define PRISM_RADIANCE_MAX 1.0e30
// Hit distance stored for a probe ray that hits nothing.
#define PRISM_MISS_DISTANCE 1.0e30

// One texture of a material.
struct GpuTexture {
  uvec4 info;        // x layer + 1 in its array (0: none), y its TEXCOORD set, z its sampler: wrap modes (PRISM_WRAP_*:
                     // S | T << 2), bit 4 magnification nearest, bits 5-7 the minification filter (PRISM_MIN_*),
                     // w the bits of a float: the normal texture's scale, the occlusion's strength (else 1)
  vec4 transformS;   // its coordinates' affine map (KHR_texture_transform): s' = dot(xyz, (s, t, 1)), w unused
  vec4 transformT;   // t' = dot(xyz, (s, t, 1)), w unused
};

struct GpuMaterial {
  vec4 baseColor;  // rgb linear, a alpha (coverage: volume.w)
  vec4 params;     // x metallic, y roughness, z ior, w transmission
  vec4 emissive;   // rgb linear radiance; a the occlusion of indirect light (1: none; an occlusion texture sets it)
  vec4 volume;     // x thickness, y attenuation distance (3e38: none), z dispersion (20 / Abbe), w PRISM_ALPHA_*
  vec4 attenuation;  // rgb attenuation colour, a the alpha cutoff (PRISM_ALPHA_MASK)
  vec4 specular;   // KHR_materials_specular: rgb its colour factor, a its factor (1, 1, 1, 1: none)
};

// A material's textures, apart from its factors (GpuMaterial) so that shading that samples no
// texture never loads them.
struct GpuMaterialTextures {
  GpuTexture textures[PRISM_MATERIAL_TEXTURES];  // PRISM_TEXTURE_*
};

// One scene object at the frame's time. Ray tracing transforms rays into object space with
// objectFromWorld and does not normalize the direction there, so hit distances stay world units.
struct GpuObject {
  mat4 worldFromObject;  // the model matrix (animation and shape size included)
  mat4 objectFromWorld;  // its inverse
  uvec4 info;            // x PRISM_OBJECT_*, y material index, z 1 = the hero (left out of its probe), w unused
  uvec4 geometry;        // x first BVH node, y first triangle, z first vertex, w triangle count
  vec4 params;           // sphere: xyz world center, w world radius; others unused
};

// Geometry of every shape (generated spheres, boxes and planes for the raster, and meshes) is
// packed into three arrays: vertices, triangles and BVH nodes. Indices stored in a shape's own
// entries are relative to the shape's first vertex / triangle / node (GpuObject.geometry).
struct GpuTriangle {
  uvec4 v;  // xyz vertex indices (relative to the shape's first vertex), counter-clockwise seen from outside; w unused
};

// Binary BVH flattened depth-first; the two children of an inner node are adjacent. Bounds are
// object space.
struct GpuBvhNode {
  vec4 boundsMin;  // xyz, w unused
  vec4 boundsMax;  // xyz, w unused
  uvec4 info;      // x inner: first child (relative node index), leaf: first triangle (relative);
                   // y leaf: triangle count (0: inner node); zw unused
};

struct GpuLight {
  vec4 position;  // xyz direction the light travels (directional) or position (point, spot); w type
  vec4 color;     // rgb linear radiance (directional: irradiance at normal incidence), a spot: cos(inner cone angle)
  vec4 spot;      // spot: xyz the unit direction it shines along, w cos(outer cone angle); else unused
};

struct FrameUniforms {
  mat4 viewProj;
  mat4 invViewProj;
  vec4 eye;        // xyz world camera position, w 1 perspective, 0 orthographic (viewRay in scene.glsl)
  vec4 probe;      // xyz world probe position, w probe face size
  uvec4 counts;    // x objects, y lights, z probe mip levels, w 1 + the closed object the camera is inside (0: none)
  vec4 env;        // x environment intensity, y time (s), zw 2 / the image's width and height (a pixel's NDC size)
  mat4 view;       // world to view (the sphere map's frame)
  vec4 boxMin;     // the probe's proxy box for box projection (world), w: 1 = valid
  vec4 boxMax;     // xyz, w: scene extent (world units) for the distance march
  uvec4 shapeEnds; // without the top level: the objects by shape in the top level's index list,
                   // spheres [0, x), boxes [x, y), planes [y, z), meshes [z, w) (traceScene)
  vec4 display;    // x the camera's exposure (the tone map fused into the shading pass); yzw unused
};

struct GpuVertex {
  vec4 position;  // xyz object space, w 1
  vec4 normal;    // xyz object space, w 0
  vec4 uv;        // xy TEXCOORD_0, zw TEXCOORD_1 (zero where the shape has none)
  vec4 tangent;   // xyz object space, w the bitangent's sign (B = w cross(N, T)); zero where the shape has none
  vec4 color;     // glTF COLOR_0 (linear rgba), multiplying the base colour; 1 where the shape has none
};

// Push constants.
struct ProbePush {
  uint faceSize;   // texels
  uint firstFace;  // the faces rendered: firstFace .. firstFace + faceCount - 1
  uint faceCount;
  uint changes;    // the spheres of ProbeChanges in use, or PRISM_PROBE_ALL_CHANGED (every texel rendered)
};

// What moved in the probe's view since the texels it holds were rendered (PRISM_BIND_PROBE_CHANGES):
// each sphere (xyz centre, w radius) bounds one object where it was then and where it is now.
struct ProbeChanges {
  vec4 spheres[PRISM_PROBE_CHANGES];
};

struct MipPush {
  uint size;  // destination face size
  uint mip;   // destination mip
};

struct DrawPush {
  mat4 model;        // object to world
  uint material;     // material index
  uint sphereSegments;  // a sphere's tessellation: its segments (its rings half as many); else 0 (its outline's octagon too)
  uint object;       // object index
  // Without the top level: the spheres, boxes and planes this draw's shadow rays test (drawCasters:
  // those whose shadow can fall where it draws), by shape as FrameUniforms::shapeEnds lists them, a
  // 4-bit index each (PRISM_FLAT_OBJECTS <= 8), and each shape's end in that list, 8 bits a shape
  // (spheres, boxes, planes from the low byte; the rays test every mesh).
  uint casterList;
  uint casterEnds;
};

// One view of a light into its layer of the shadow maps: a directional light has one (orthographic),
// a spot one (perspective) or, wider than PRISM_SPOT_SINGLE_VIEW_COS allows, six like a point light
// (a cube: +x, -x, +y, -y, +z, -z by the major axis of the direction from the light).
struct GpuShadowView {
  mat4 viewProj;  // world to the view's clip space (depth 0 near .. 1 far, standard)
  vec4 info;      // x a texel's width in world units (perspective: per unit of distance), y 1 perspective / 0 orthographic,
                  // z how many views the light has (1 or 6), w unused
};

struct ShadowPush {
  mat4 model;  // object to world
  uint view;   // GpuShadowView index (= the layer rendered)
};

struct SpherePush {
  uint size;   // sphere-map size at this level
  uint level;
};

struct ReferencePush {
  uint width, height;
  uint raysPerLobe;   // where a path is gathered, for each of its strategies
  uint seed;          // the run: each pixel's sample points are shifted by a hash of (pixel, seed)
  uint envTableSize;  // face size of the environment's sampling table (GpuEnvSample); 0: none
  uint rayFirst;      // this dispatch's rays of each strategy: [rayFirst, rayFirst + rayCount) of raysPerLobe
  uint rayCount;      //   (ReferencePass's slices; the first also starts, the last also ends the sums)
  uint two;           // 2: the trip count of loop_budget.glsl's check, given at run time
};

// What the slices of a reference frame carry from one dispatch to the next (reference.comp): per
// pixel (row-major) and pending gather, the Monte Carlo sums of its rays so far.
struct GpuGatherSums {
  vec4 specular;      // rgb: sum of f c over the specular lobe's rays; w: sum of the diffuse lobe's f
  vec4 specularNorm;  // rgb: sum of the specular lobe's f; w unused
  vec4 diffuse;       // rgb: sum of the diffuse lobe's f c; w unused
};

// One texel of the environment's sampling table (environment_sampler.h), a face-major, row-major
// n x n cube: drawn with probability pdf = its light over the whole's, by inverting two cumulative
// distributions (a row of a face, then a texel of the row), then a uniform point of its square on
// the face plane. Inverting keeps the stratification of the points: a sun holding a share p of the
// light gets p n of n points, give or take one.
struct GpuEnvSample {
  float pdf;     // probability of drawing this texel
  float cdf;     // probability of drawing a texel up to this one of its row, given the row (its last: 1)
  float rowCdf;  // entry k < 6 n: probability of drawing a row up to row k (the last: 1); unused past
  float unused;
};

struct TonemapPush {
  uint width, height;
  float exposure;  // multiplier
};

struct PrefilterPush {
  uint size;          // destination face size
  uint count;         // importance samples or taps
  uint firstTap;      // kernel: the level's first tap
  float roughness;    // perceptual
  uint sourceSize;    // source face size
  uint sourceLevels;  // source mip levels
  uint perGroup;      // 1 = one workgroup per texel (its samples split over the group's lanes), 0 = one lane per texel
  float inverseLobeWeight;  // 1 / W, W the lobe's weight integral (0: no bright list)
  uint mirrorFetch;   // 1 = mirror level by texelFetch of the same-size source level
  float lodBias;      // per-sample LOD bias (levels; sampleLod in ggx.h)
  uint grid;          // where the texels' directions lie: PRISM_GRID_CENTRES or PRISM_GRID_EDGES (cube_map.h, gridST)
  float kappa;        // quadrature: a cell is used whole when its angular radius is at most kappa x its distance
  uint finestMip;     // quadrature: the finest mip of the source whose cells exist (CubeMoments)
  float farKappa;     // quadrature: kappa for cells farther than three lobe widths
  uint two;           // 2: the trip count of loop_budget.glsl's check, given at run time
  uint firstFace;     // the first face of the dispatch's (z = face - firstFace): a slice of the level's faces
};

// The bright/residual split of a prefilter source (bright_split.comp): every texel whose largest
// channel exceeds the threshold T contributes max(L - T, 0) here, as a point of its exact solid
// angle, and min(L, T) to the residual cube the samples read. T is the smallest candidate that
// leaves at most the requested number of entries. With blocks (BrightPush.block > 1) an entry is a
// block of b x b texels with any texel above T: the block's power above T at its centroid, with
// its spread, which the prefilter weighs as the quadrature weighs a cell (ggxCellWeight).
struct GpuBright {
  vec4 dirSolidAngle;  // xyz unit direction of the texel centre, w its solid angle
  vec4 radiance;       // rgb max(L - T, 0) (a block: its power over its solid angle), w the spread s^2 (0: one texel)
};
struct BrightHeader {
  uvec4 info;    // x entry count, y entries allowed, z candidate chosen (PRISM_BRIGHT_LEVELS: none), w texels scanned
  vec4 params;   // x threshold T, y the largest channel of the mean radiance (top mip), z the base 4 x mean, w unused
};
struct BrightPush {
  uint sourceSize;    // source face size
  uint allowed;       // entries allowed (<= PRISM_BRIGHT_CAPACITY)
  uint sourceLevels;  // source mip levels
  uint writeMirror;   // 1 = also write the prefiltered mirror level (same size as the source)
  uint phase;         // PRISM_BRIGHT_COUNT / SELECT / WRITE
  uint groups;        // workgroups of the count and write phases
  uint block;         // an entry's texels per side: 1, 2 or 4 (BrightSplitPass: a block's texels above T as one entry)
};

// One fixed-kernel tap in the frame of R (z = R): direction, LOD relative to the source's
// resolution (lod = lodOffset + log2(source face size)), weight (a level's weights sum to 1).
struct GpuTap {
  vec4 dirLod;   // xyz unit direction, w lodOffset
  vec4 weight;   // x weight, yzw unused
};

// Irradiance as 9 RGB spherical-harmonic coefficients (real SH, l = 0..2, m = -l..l, the clamped
// cosine already convolved in): E(n) = sum_k coeffs[k].rgb * Y_k(n). World axes are the SH axes.
struct GpuSH {
  vec4 coeffs[9];
};

struct ShPush {
  uint size;  // source face size (of the mip read)
  uint mip;   // source mip
};

struct ClockPush {
  uint iterations;  // multiply-adds per lane
  uint lanes;
};

// The device's floors (floor.comp, tools/floor_bench): what a pass over a cube's texels pays at
// least, per texel, for its work (specialization constant 0).
#define PRISM_FLOOR_STORE 0u   // store a constant
#define PRISM_FLOOR_SAMPLE 1u  // one trilinear cube sample along the texel's direction, stored
#define PRISM_FLOOR_RAYS 2u    // one ray from the cube's centre against `spheres` spheres, the nearest distance stored
#define PRISM_FLOOR_GROUP 8    // workgroup: 8 x 8 texels of one face

struct FloorPush {
  uint size;     // face size (texels); 0: the dispatch does nothing (its own cost)
  uint spheres;  // PRISM_FLOOR_RAYS: how many of the sphere buffer's
  float lod;     // PRISM_FLOOR_SAMPLE: the level sampled
  uint unused;
};

struct LutPush {
  uint size;     // table size
  uint samples;
};

#ifdef __cplusplus
static_assert(sizeof(PrefilterPush) == 64 && offsetof(PrefilterPush, firstFace) == 60 && offsetof(PrefilterPush, two) == 56 &&
              offsetof(PrefilterPush, farKappa) == 52 && offsetof(PrefilterPush, finestMip) == 48 &&
              offsetof(PrefilterPush, kappa) == 44 && offsetof(PrefilterPush, grid) == 40 && offsetof(PrefilterPush, roughness) == 12 &&
              offsetof(PrefilterPush, perGroup) == 24 && offsetof(PrefilterPush, inverseLobeWeight) == 28 && offsetof(PrefilterPush, lodBias) == 36);
static_assert(sizeof(GpuBright) == 32 && offsetof(GpuBright, radiance) == 16);
static_assert(sizeof(BrightHeader) == 32 && offsetof(BrightHeader, params) == 16);
static_assert(sizeof(BrightPush) == 28 && offsetof(BrightPush, writeMirror) == 12 && offsetof(BrightPush, groups) == 20 &&
              offsetof(BrightPush, block) == 24);
static_assert(sizeof(GpuTap) == 32 && offsetof(GpuTap, weight) == 16);
static_assert(sizeof(GpuSH) == 144);
static_assert(sizeof(GpuShadowView) == 80 && offsetof(GpuShadowView, info) == 64);
static_assert(sizeof(ShadowPush) == 68 && offsetof(ShadowPush, view) == 64);
static_assert(sizeof(ShPush) == 8 && sizeof(LutPush) == 8 && sizeof(ClockPush) == 8);
static_assert(sizeof(FloorPush) == 16 && offsetof(FloorPush, lod) == 8);
static_assert(sizeof(GpuTexture) == 48 && offsetof(GpuTexture, transformS) == 16 && offsetof(GpuTexture, transformT) == 32);
static_assert(sizeof(GpuMaterialTextures) == 48 * PRISM_MATERIAL_TEXTURES);
static_assert(sizeof(GpuMaterial) == 96 && offsetof(GpuMaterial, params) == 16 &&
              offsetof(GpuMaterial, emissive) == 32 && offsetof(GpuMaterial, volume) == 48 &&
              offsetof(GpuMaterial, attenuation) == 64 && offsetof(GpuMaterial, specular) == 80);
static_assert(sizeof(GpuObject) == 176 && offsetof(GpuObject, objectFromWorld) == 64 &&
              offsetof(GpuObject, info) == 128 && offsetof(GpuObject, geometry) == 144 &&
              offsetof(GpuObject, params) == 160);
static_assert(sizeof(GpuTriangle) == 16);
static_assert(sizeof(GpuBvhNode) == 48 && offsetof(GpuBvhNode, boundsMax) == 16 && offsetof(GpuBvhNode, info) == 32);
static_assert(sizeof(GpuLight) == 48 && offsetof(GpuLight, color) == 16 && offsetof(GpuLight, spot) == 32);
static_assert(sizeof(GpuVertex) == 80 && offsetof(GpuVertex, normal) == 16 && offsetof(GpuVertex, uv) == 32 &&
              offsetof(GpuVertex, tangent) == 48 && offsetof(GpuVertex, color) == 64);
static_assert(sizeof(FrameUniforms) == 320 && offsetof(FrameUniforms, invViewProj) == 64 &&
              offsetof(FrameUniforms, eye) == 128 && offsetof(FrameUniforms, probe) == 144 &&
              offsetof(FrameUniforms, counts) == 160 && offsetof(FrameUniforms, env) == 176 &&
              offsetof(FrameUniforms, view) == 192 && offsetof(FrameUniforms, boxMin) == 256 &&
              offsetof(FrameUniforms, boxMax) == 272 && offsetof(FrameUniforms, shapeEnds) == 288 &&
              offsetof(FrameUniforms, display) == 304);
static_assert(sizeof(ProbePush) == 16 && offsetof(ProbePush, faceCount) == 8 && offsetof(ProbePush, changes) == 12);
static_assert(sizeof(ProbeChanges) == 16 * PRISM_PROBE_CHANGES);
static_assert(sizeof(MipPush) == 8);
static_assert(sizeof(DrawPush) == 84 && offsetof(DrawPush, material) == 64 && offsetof(DrawPush, object) == 72 &&
              offsetof(DrawPush, casterEnds) == 80);
static_assert(PRISM_FLAT_OBJECTS <= 8, "DrawPush.casterList holds 8 indices of 4 bits");
static_assert(sizeof(SpherePush) == 8 && sizeof(ReferencePush) == 32 && offsetof(ReferencePush, two) == 28);
static_assert(sizeof(GpuGatherSums) == 48 && offsetof(GpuGatherSums, diffuse) == 32);
static_assert(sizeof(GpuEnvSample) == 16 && offsetof(GpuEnvSample, rowCdf) == 8);
static_assert(sizeof(TonemapPush) == 12 && offsetof(TonemapPush, exposure) == 8);
}  // namespace prism::gpu
#endif

#endif
