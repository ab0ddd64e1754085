#version 460
#extension GL_GOOGLE_include_directive : require
// The reference renderer: the frame's scene ray traced per pixel, no probe. Smooth specular paths
// are exact and recursive: every mirror and every dielectric interface splits the ray into its
// reflected and refracted parts with the exact Fresnel (a ray stack, PRISM_REFERENCE_DEPTH deep),
// through every object, the hero included (self-reflection, inter-reflection, parallax), with
// Beer-Lambert inside media and one path per channel for dispersion. Where a path ends on a rough
// or diffuse surface, its light is gathered by Monte Carlo (gatherSums: GGX
// and cosine sampling and the environment's luminance, combined by multiple importance sampling,
// the points shifted per pixel; each ray traced through the scene; a ray that escapes reads the
// environment at its footprint, one that hits a surface takes that surface's local shading,
// shadeProbeHit). Direct lights cast shadows as in the shading pass
// (lightThrough, when on). Every surface is shaded with the one material model of scene.glsl
// (surfaceModel: multiple scattering compensated, the base taking what the lobe leaves), the
// shading pass's. Limits, by design: rough refraction follows the smooth path through the object
// (interior.glsl, as the shading pass) with its exits' light blurred by the roughness, and light
// that bounces more than once off rough surfaces is shaded locally.
// Misses see the distant environment at its finest level (the primary ray at the pixel's footprint,
// as the sky pass). Alpha holds 1 + the index of the object the primary ray hit (0: none), so that
// errors can be measured on one object's pixels.
#include "loop_budget.glsl"
#include "optics.h"
#include "scene.glsl"

layout(local_size_x = PRISM_REFERENCE_GROUP, local_size_y = PRISM_REFERENCE_GROUP, local_size_z = 1) in;
layout(binding = PRISM_BIND_REFERENCE, rgba16f) uniform writeonly image2D outImage;
layout(push_constant) uniform PushBlock { ReferencePush pc; };
// The sums one slice of the frame's gather rays leaves to the next (ReferencePass's slices).
layout(std430, binding = PRISM_BIND_REFERENCE_SUMS) buffer SumsBlock { GpuGatherSums carried[]; };
// The invocations whose loops ran out of the device's budget (LoopBudgetCount).
layout(std430, binding = PRISM_BIND_LOOP_BUDGET) buffer BudgetBlock { uvec4 outOfBudget; };

struct PathRay {
  vec3 origin;
  vec3 dir;
  vec3 weight;
  uint depth;
  int medium;   // the object the ray travels inside, or -1 (air)
  int channel;  // -1: all channels; 0..2: one channel's IOR (dispersion)
};

// The world ray through pixel coordinate `pixel` (0..size, y down).
vec3 pixelRay(vec2 pixel) {
  vec2 ndc = 2.0 * pixel / vec2(pc.width, pc.height) - 1.0;
  vec4 far = frame.invViewProj * vec4(ndc, 0.0, 1.0);  // reversed-Z: depth 0 is the far plane
  vec4 near = frame.invViewProj * vec4(ndc, 1.0, 1.0);
  return normalize(far.xyz / far.w - near.xyz / near.w);
}

// One channel's IOR (channel 0..2, channelIors), or the material's own for -1.
float channelIor(GpuMaterial m, int channel) { return channel < 0 ? m.params.z : channelIors(m)[channel]; }

// Radiance arriving at p from direction L: the surface it hits, shaded locally, or the environment
// at `lod` levels.
// The spread of the pixel's ray cone (radians): texture footprints are this times the distance
// (Akenine-Moller et al. 2019, without the growth at curved surfaces).
float gConeAngle = 0.0;

vec3 incoming(vec3 p, vec3 L, float lod, float missLod) {
  float distance;
  return radianceAlong(p, L, false, gConeAngle, lod, missLod, distance);
}
vec3 incoming(vec3 p, vec3 L, float lod) { return incoming(p, L, lod, lod); }

// A rough transparent surface's refraction: the shading pass's interior walk (interior.glsl), its
// exits into the traced scene at the roughness's blur.
vec3 exitRadiance(vec3 p, vec3 d, float lod) { return incoming(p, d, lod); }
const bool kFirstExitApart = false;
vec3 laterExitRadiance(vec3 p, vec3 d, float lod) { return vec3(0.0); }  // (not called: kFirstExitApart)
float dielectricFresnel(float cosI, float eta) { return fresnelDielectric(cosI, eta); }
const bool kInteriorDispersion = true;
const bool kInteriorSphere = false;  // any object: traceObject
#include "interior.glsl"
// (kTransmissionScene, constant 6: some material transmits; scene.glsl)

// The environment's sampling table (environment_sampler.h, GpuEnvSample): texel k drawn with
// probability envSamples[k].pdf (its light), then a uniform point of its face square.
layout(std430, binding = PRISM_BIND_ENV_SAMPLES) readonly buffer EnvSampleBlock { GpuEnvSample envSamples[]; };

// The density (per steradian) of environmentSample's directions at d: the texel's probability over
// its area on the face plane, (2 / n)^2, times the plane's (1 + s^2 + t^2)^(3/2) per steradian.
float environmentPdf(vec3 d) {
  const uint n = pc.envTableSize;
  const uvec3 t = cubeTexel(d, n);
  const vec3 a = abs(d);
  const float major = max(a.x, max(a.y, a.z));
  const float r = length(d) / major;  // |d| on the face plane at distance 1
  return envSamples[(t.x * n + t.z) * n + t.y].pdf * 0.25 * float(n * n) * r * r * r;
}

// The first row (rowCdf), or texel of a row (cdf), whose cumulative probability is above u (the
// last if none): binary searches whose trip count is the same in every lane (powers of two down
// from the count's), the lanes differing only in which steps they take.
float cumulative(uint k, bool rows) { return rows ? envSamples[k].rowCdf : envSamples[k].cdf; }
uint firstAbove(float u, uint first, uint count, bool rows) {
  uint below = 0u;  // entries known to be <= u
  for (uint step = 1u << findMSB(count); step > 0u; step >>= 1u) {
    const uint probe = below + step;
    if (probe <= count && cumulative(first + probe - 1u, rows) <= u) below = probe;
  }
  return first + min(below, count - 1u);
}

// A direction drawn from the table with uniforms xi: xi.y picks the row (of all faces' rows),
// xi.x the texel in it, each by inverting its cumulative distribution; what is left of each,
// rescaled to [0, 1), places the point in the texel.
vec3 environmentSample(vec2 xi) {
  const uint n = pc.envTableSize;
  const uint row = firstAbove(xi.y, 0u, 6u * n, true);
  const float rowLo = row > 0u ? envSamples[row - 1u].rowCdf : 0.0, rowHi = envSamples[row].rowCdf;
  const float v = (xi.y - rowLo) / max(rowHi - rowLo, 1e-30);
  const uint k = firstAbove(xi.x, row * n, n, false);
  const float lo = k > row * n ? envSamples[k - 1u].cdf : 0.0, hi = envSamples[k].cdf;
  const float u = (xi.x - lo) / max(hi - lo, 1e-30);
  const uint face = row / n, j = row % n, i = k - row * n;
  return normalize(cubeDirection(face, (vec2(i, j) + clamp(vec2(u, v), vec2(0.0), vec2(0.99999994))) / float(n)));
}

// Per-pixel shifts of the sample points (Cranley-Patterson rotation), from a hash of (pixel,
// gather, strategy, run): neighbouring pixels see independent points, so what is left of the
// estimate's error is noise that averages out, not a pattern shared by a region.
uint gPixel = 0u;
uint gGathers = 0u;
uint hashWord(uint x) {  // (Jarzynski & Olano 2020, PCG)
  uint state = x * 747796405u + 2891336453u;
  uint word = ((state >> ((state >> 28u) + 4u)) ^ state) * 277803737u;
  return (word >> 22u) ^ word;
}
vec2 sampleShift(uint strategy) {
  const uint h = hashWord(gPixel ^ hashWord((gGathers * 3u + strategy) ^ hashWord(pc.seed)));
  return vec2(h & 0xffffu, hashWord(h) & 0xffffu) / 65536.0;
}

const uint kHitFootprintRays = 128u;

// Light leaving a rough or diffuse surface towards V, by Monte Carlo over its two lobes with three
// strategies, n rays each: GGX half vectors, cosine, and the environment's table (where it holds
// light and can be seen), combined by the balance heuristic: every ray, however drawn, adds
// f c / q to its lobe's integral, q = sum of n_k pdf_k(L) over the strategies (Veach 1997). Each
// lobe's integral is taken as the ratio of two such sums, of f c and of f, times the lobe's
// albedo from the material model (a ratio estimator): the lobe's energy is the model's at every
// pixel, and the rays only say where its light comes from (consistent: it converges to the lobe's
// integral as the rays grow). f: the specular lobe's D Vis F (n.l), F the lobe's Fresnel with its
// multiple-scattering compensation; the diffuse lobe's (n.l) / pi.
// In slices (ReferencePass: each dispatch a share of the rays, so that no invocation runs out of
// the device's loop budget, loop_budget.glsl): gatherSums adds this dispatch's rays of each
// strategy (i in pc.rayFirst .. pc.rayFirst + pc.rayCount - 1, of n) to `sums` (the earlier
// slices'; zero in the first), ray i of a strategy the same ray whichever slice takes it; the last
// slice's gatherFinish takes the ratios.
void gatherSums(GpuMaterial m, vec3 p, vec3 N, vec3 V, inout GpuGatherSums sums) {
  const uint n = pc.raysPerLobe;
  float a = max(m.params.y * m.params.y, 1e-3);
  float NdotV = max(dot(N, V), 1e-4);
  vec3 diffuseColor = m.baseColor.rgb * (1.0 - m.params.x) * (1.0 - m.params.w);
  float envSize = float(textureSize(envMap, 0).x);
  mat3 basis = basisAround(N);
  SurfaceModel s = surfaceModel(m, NdotV, viewFresnel(m, NdotV));  // (scene.glsl: the model the shading pass renders)
  const bool diffuse = max(diffuseColor.r, max(diffuseColor.g, diffuseColor.b)) > 0.0;
  const bool fromEnvironment = pc.envTableSize != 0u && gOutside > 0.0;
  const float nSpecular = float(n), nDiffuse = diffuse ? float(n) : 0.0, nEnvironment = fromEnvironment ? float(n) : 0.0;
  const vec2 shift[3] = vec2[3](sampleShift(0u), sampleShift(1u), sampleShift(2u));
  ++gGathers;
  vec3 specSum = vec3(0.0), specNorm = vec3(0.0), diffSum = vec3(0.0);
  float diffNorm = 0.0;
  // Ray i of each strategy in turn: one traced lookup in the loop (incoming() is the whole
  // scene's shading, inlined once).
  const uint end = min(pc.rayFirst + pc.rayCount, n);
  for (uint j = 3u * pc.rayFirst; j < 3u * end; ++j) {
    const uint i = j / 3u, strategy = j - 3u * i;
    if ((strategy == 1u && !diffuse) || (strategy == 2u && !fromEnvironment)) continue;
    const vec2 xi = fract(hammersley(i, n) + shift[strategy]);
    vec3 L;
    if (strategy == 0u) {
      L = reflect(-V, basis * sampleGgxHalfVector(xi, a));
    } else if (strategy == 1u) {
      float r = sqrt(xi.y), phi = float(2.0 * PRISM_PI) * xi.x;
      L = basis * vec3(r * cos(phi), r * sin(phi), sqrt(max(0.0, 1.0 - xi.y)));
    } else {
      L = environmentSample(xi);
    }
    const float NdotL = dot(N, L);
    if (NdotL <= 0.0) continue;
    const vec3 H = normalize(V + L);
    const float NdotH = max(dot(N, H), 1e-4), VdotH = max(dot(V, H), 1e-4);
    const float D = ggxD(NdotH, a);
    const float q = nSpecular * D * NdotH / (4.0 * VdotH) + nDiffuse * NdotL / float(PRISM_PI) +
                    (fromEnvironment ? nEnvironment * environmentPdf(L) : 0.0);
    const vec3 fs = D * smithVisibility(NdotV, NdotL, a) * NdotL * lobeFresnel(m, s, VdotH) / q;
    const float fd = NdotL / (float(PRISM_PI) * q);
    // Rays that escape read the environment's finest texels where its own strategy draws them
    // (the light of a sun blurred into a coarser level would reach rays that did not expect it).
    // Rays that hit a surface shade it locally with its lookups blurred to the footprint the ray
    // would have among kHitFootprintRays rays per strategy, whatever the rays here: a sun in a
    // glass's or a mirror's reflection is a caustic no strategy here draws, and a footprint that
    // shrank with the rays would make it ever brighter and rarer (noise that more rays do not
    // reduce); this way more rays converge, to the caustic blurred by that fixed footprint.
    const float footprint = sampleLod(q * float(kHitFootprintRays) / float(n), 1u, envSize);
    const vec3 c = incoming(p, L, footprint, fromEnvironment ? 0.0 : sampleLod(q, 1u, envSize));
    specSum += fs * c;
    specNorm += fs;
    diffSum += fd * c;
    diffNorm += fd;
  }
  sums.specular += vec4(specSum, diffNorm);
  sums.specularNorm.rgb += specNorm;
  sums.diffuse.rgb += diffSum;
}

// The light leaving the surface towards V, once every slice's rays are in `sums`: the lobes' ratios
// weighted by the material model, with direct light, emission and the rough refraction.
vec3 gatherFinish(uint obj, GpuMaterial m, vec3 p, vec3 N, vec3 V, GpuGatherSums sums) {
  float NdotV = max(dot(N, V), 1e-4);
  vec3 diffuseColor = m.baseColor.rgb * (1.0 - m.params.x) * (1.0 - m.params.w);
  SurfaceModel s = surfaceModel(m, NdotV, viewFresnel(m, NdotV));
  const vec3 specSum = sums.specular.rgb, specNorm = sums.specularNorm.rgb, diffSum = sums.diffuse.rgb;
  const float diffNorm = sums.specular.w;
  const float through = (1.0 - m.params.x) * m.params.w;
  const vec3 transmission = kTransmissionScene != 0u && through > 0.0 ? through * transmitted(obj, m, p, N, -V, mix(0.0, float(textureQueryLevels(envMap) - 1), m.params.y))
                                          : vec3(0.0);
  float occlusion = m.emissive.a;  // an occlusion texture darkens indirect light, gathered or not (glTF)
  const vec3 specular = mix(vec3(0.0), s.specular * specSum / max(specNorm, vec3(1e-30)), greaterThan(specNorm, vec3(0.0)));
  const vec3 diff = diffNorm > 0.0 ? diffSum / diffNorm : vec3(0.0);
  return directLighting(m, s, p, N, V, false) + m.emissive.rgb + occlusion * specular +
         s.base * (occlusion * diffuseColor * diff + transmission);
}

const uint kPendingGathers = PRISM_REFERENCE_GATHERS;

vec3 channelMask(int channel) { return channel < 0 ? vec3(1.0) : vec3(equal(ivec3(channel), ivec3(0, 1, 2))); }

void main() {
  uvec2 px = gl_GlobalInvocationID.xy;
  if (px.x >= pc.width || px.y >= pc.height) return;
  gPixel = hashWord(px.y * pc.width + px.x);
  vec2 centre = vec2(px) + 0.5;
  vec3 dir = pixelRay(centre);
  // The sky pass's footprint (fwidth of the ray direction) for primary misses.
  vec3 dx = pixelRay(centre + vec2(1.0, 0.0)) - dir, dy = pixelRay(centre + vec2(0.0, 1.0)) - dir;
  float pixelAngle = length(abs(dx) + abs(dy));
  gConeAngle = pixelAngle;
  float texelAngle = float(PRISM_PI) / (2.0 * float(textureSize(envMap, 0).x));
  float skyLod = max(0.0, log2(pixelAngle / texelAngle));

  PathRay stack[PRISM_REFERENCE_STACK];
  uint sp = 0u;
  // (An orthographic camera's rays start on its near plane, each pixel's own.)
  vec4 nearPoint = frame.invViewProj * vec4(2.0 * centre / vec2(pc.width, pc.height) - 1.0, 1.0, 1.0);
  vec3 origin = frame.eye.w != 0.0 ? frame.eye.xyz : nearPoint.xyz / nearPoint.w;
  // A camera inside a closed object (SceneGpu: frame.counts.w): inside a transparent one the ray
  // starts in its medium; inside an opaque one no light from outside reaches it.
  const int inside = int(frame.counts.w) - 1;
  const bool insideTransparent = inside >= 0 && (1.0 - materials[objects[inside].info.y].params.x) * materials[objects[inside].info.y].params.w > 0.0;
  if (inside >= 0 && !insideTransparent) gOutside = 0.0;
  stack[sp++] = PathRay(origin, dir, vec3(1.0), 0u, insideTransparent ? inside : -1, -1);
  vec3 sum = vec3(0.0);
  float primary = 0.0;  // alpha: 1 + the object the primary ray hits, 0 for the sky
  // The gathers near the camera (the primary hit and what shows through its coverage), made after
  // the paths are followed, outside their loop: every lane then runs the long gather loop in the
  // same place (past the first kPendingGathers, the rest are shaded locally). Called inside the
  // path loop, lavapipe (Mesa 22.3.6) darkened pixels that gather nothing beside pixels that
  // gathered >= ~900 rays per strategy (docs/BENCHMARKS.md).
  uint pending = 0u;
  uint pendingObject[kPendingGathers];
  GpuMaterial pendingMaterial[kPendingGathers];
  vec3 pendingPoint[kPendingGathers], pendingNormal[kPendingGathers], pendingView[kPendingGathers], pendingWeight[kPendingGathers];
  while (sp > 0u) {
    PathRay r = stack[--sp];
    SurfaceHit h;
    float t = traceScene(r.origin, r.dir, false, h);
    if (r.medium >= 0) r.weight *= exp(-absorption(materials[objects[r.medium].info.y]) * min(t, 1e30));
    if (t >= kNoHit) {
      sum += r.weight * environment(r.dir, r.depth == 0u ? skyLod : 0.0);
      continue;
    }
    GpuMaterial m = texturedMaterialAt(materials[h.material], h, t * gConeAngle, r.dir);
    // What the surface does not cover (alphaMode MASK, BLEND) goes on behind it, unchanged.
    float covered = coverage(m);
    if (covered < 1.0 && sp < uint(PRISM_REFERENCE_STACK))
      stack[sp++] = PathRay(h.position, r.dir, r.weight * (1.0 - covered), r.depth, r.medium, r.channel);
    if (r.depth == 0u && covered >= 0.5 && primary == 0.0) primary = float(h.object + 1u);
    if (covered <= 0.0) continue;
    r.weight *= covered;
    vec3 N = h.normal, I = r.dir, V = -I;
    float NdotV = max(dot(N, V), 1e-4);
    float metallic = m.params.x, roughness = m.params.y, transmission = m.params.w;
    bool smooth_ = roughness == 0.0;
    if (!smooth_ || r.depth + 1u >= PRISM_REFERENCE_DEPTH) {
      // A rough or diffuse end of the path: gathered near the camera, shaded locally deeper.
      if (r.medium < 0) {
        if (r.depth < PRISM_REFERENCE_GATHER_DEPTH && pending < kPendingGathers) {
          pendingObject[pending] = h.object;
          pendingMaterial[pending] = m;
          pendingPoint[pending] = h.position;
          pendingNormal[pending] = N;
          pendingView[pending] = V;
          pendingWeight[pending] = r.weight;
          ++pending;
        } else {
          sum += r.weight * shadeProbeHit(m, h.position, N, V, 0.0, false);
        }
      } else {
        // A path that ends inside a medium leaves through the surface it reached, refracted (unbent
        // under total internal reflection), as the shading pass's interior walk ends: no light is
        // lost at the end of the walk.
        // (Pushed at the depth limit: what it meets is shaded locally, as incoming() does.)
        vec3 T = refractDir(r.dir, N, channelIor(m, r.channel));
        if (sp < uint(PRISM_REFERENCE_STACK))
          stack[sp++] = PathRay(h.position, dot(T, T) > 0.0 ? T : r.dir, r.weight, max(r.depth + 1u, uint(PRISM_REFERENCE_DEPTH)), -1, r.channel);
      }
      continue;
    }
    // Inside the object the ray travels from n = ior into air, outside from air into n.
    float ior = channelIor(m, r.channel);
    float eta = h.frontFace ? 1.0 / ior : ior;
    float Fd = fresnelDielectric(NdotV, eta);
    vec3 f0 = m.baseColor.rgb;
    vec3 Fm = f0 + (1.0 - f0) * pow(1.0 - NdotV, 5.0);  // metals: Schlick with the base colour as F0
    // KHR_materials_specular on the surface seen from outside (inside, the plain interface).
    const vec3 Fdielectric = h.frontFace ? specularFresnel(m, Fd) : vec3(Fd);
    vec3 F = mix(Fdielectric, Fm, metallic);
    if (r.medium < 0) sum += r.weight * (directLighting(m, surfaceModel(m, NdotV, Fd), h.position, N, V, false) + m.emissive.rgb);
    // The rest of the surface: the diffuse part shaded locally (only seen from outside).
    vec3 diffuseColor = m.baseColor.rgb * (1.0 - metallic) * (1.0 - transmission);
    if (r.medium < 0 && max(diffuseColor.r, max(diffuseColor.g, diffuseColor.b)) > 0.0)
      sum += r.weight * (1.0 - F) * m.emissive.a * diffuseColor * gOutside * max(evalIrradianceSH(envSH, N), vec3(0.0)) / float(PRISM_PI);
    vec3 wr = r.weight * F * (r.medium < 0 ? m.emissive.a : 1.0);  // (occlusion, as the shading pass's reflection)
    int mediumAfterReflection = r.medium;
    if (max(wr.r, max(wr.g, wr.b)) > 1e-4 && sp < uint(PRISM_REFERENCE_STACK))
      stack[sp++] = PathRay(h.position, reflectDir(I, N), wr, r.depth + 1u, mediumAfterReflection, r.channel);
    float through = (1.0 - metallic) * transmission;
    if (through <= 0.0 || Fd >= 1.0) continue;
    bool disperse = m.volume.z > 0.0 && r.channel < 0;
    int medium = h.frontFace ? int(h.object) : -1;
    vec3 tint = h.frontFace ? m.baseColor.rgb : vec3(1.0);  // KHR_materials_transmission: tinted once, on entry
    for (int c = disperse ? 0 : -1; c < (disperse ? 3 : 0); ++c) {
      int channel = disperse ? c : r.channel;
      float etaC = h.frontFace ? 1.0 / channelIor(m, channel) : channelIor(m, channel);
      float Fc = disperse ? fresnelDielectric(NdotV, etaC) : Fd;
      vec3 T = refractDir(I, N, etaC);
      vec3 wt = r.weight * (1.0 - (h.frontFace ? specularFresnel(m, Fc) : vec3(Fc))) * through * tint * channelMask(channel);
      if (dot(T, T) == 0.0 || max(wt.r, max(wt.g, wt.b)) <= 1e-4 || sp >= uint(PRISM_REFERENCE_STACK)) continue;
      SurfaceHit exit;
      if (h.frontFace && traceObject(h.object, h.position, T, exit) >= kNoHit) {
        // No way out of an open mesh or a plane: KHR_materials_volume's thin slab of the material's
        // thickness (as the shading pass: parallel faces, leaving along I).
        float thickness = m.volume.x * length(mat3(objects[h.object].worldFromObject)[0]);
        wt *= exp(-absorption(m) * thickness / max(abs(dot(T, N)), 1e-3));
        stack[sp++] = PathRay(h.position + thickness * T, I, wt, r.depth + 1u, -1, channel);
      } else {
        stack[sp++] = PathRay(h.position, T, wt, r.depth + 1u, medium, channel);
      }
    }
  }
  // This slice's rays of the pending gathers, added to the earlier slices' sums; the last slice
  // ends them and writes the pixel.
  const bool firstSlice = pc.rayFirst == 0u, lastSlice = pc.rayFirst + pc.rayCount >= pc.raysPerLobe;
  const uint at = (px.y * pc.width + px.x) * kPendingGathers;
  for (uint k = 0u; k < kPendingGathers; ++k) {
    if (k >= pending) continue;
    GpuGatherSums sums = GpuGatherSums(vec4(0.0), vec4(0.0), vec4(0.0));
    if (!firstSlice) {  // (member by member: the buffer's block and a local struct are not one type in SPIR-V)
      sums.specular = carried[at + k].specular;
      sums.specularNorm = carried[at + k].specularNorm;
      sums.diffuse = carried[at + k].diffuse;
    }
    gatherSums(pendingMaterial[k], pendingPoint[k], pendingNormal[k], pendingView[k], sums);
    if (lastSlice) {
      sum += pendingWeight[k] * gatherFinish(pendingObject[k], pendingMaterial[k], pendingPoint[k], pendingNormal[k], pendingView[k], sums);
    } else {
      carried[at + k].specular = sums.specular;
      carried[at + k].specularNorm = sums.specularNorm;
      carried[at + k].diffuse = sums.diffuse;
    }
  }
  if (lastSlice) imageStore(outImage, ivec2(px), vec4(toHalfRange(sum), primary));
  if (loopBudgetSpent(pc.two)) atomicAdd(outOfBudget.x, 1u);
}
