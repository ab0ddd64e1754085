#version 460
#extension GL_GOOGLE_include_directive : require
// The reference renderer: the frame's scene ray traced per pixel, no probe. Smooth specular paths
// are exact and recursive: every mirror and every dielectric interface splits the ray into its
// reflected and refracted parts with the exact Fresnel (a ray stack, PRISM_REFERENCE_DEPTH deep),
// through every object, the hero included (self-reflection, inter-reflection, parallax), with
// Beer-Lambert inside media and one path per channel for dispersion. Where a path ends on a rough
// or diffuse surface, its light is gathered by Monte Carlo (gather(): GGX and cosine importance
// sampling, the same deterministic points in every pixel, each ray traced through the scene; a
// ray that escapes reads the environment at its sample's footprint, one that hits a surface takes
// that surface's local shading, shadeProbeHit). Direct lights cast shadows as in the shading pass
// (lightThrough, when on). Every surface is shaded with the one material model of scene.glsl
// (surfaceModel: multiple scattering compensated, the base taking what the lobe leaves), the
// shading pass's. Limits, by design: rough refraction follows the smooth path through the object
// (interior.glsl, as the shading pass) with its exits' light blurred by the roughness, and light
// that bounces more than once off rough surfaces is shaded locally.
// Misses see the distant environment at its finest level (the primary ray at the pixel's footprint,
// as the sky pass). Alpha holds 1 + the index of the object the primary ray hit (0: none), so that
// errors can be measured on one object's pixels.
#include "optics.h"
#include "scene.glsl"

layout(local_size_x = PRISM_REFERENCE_GROUP, local_size_y = PRISM_REFERENCE_GROUP, local_size_z = 1) in;
layout(binding = PRISM_BIND_REFERENCE, rgba16f) uniform writeonly image2D outImage;
layout(push_constant) uniform PushBlock { ReferencePush pc; };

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

vec3 incoming(vec3 p, vec3 L, float lod) {
  float distance;
  return radianceAlong(p, L, false, gConeAngle, lod, distance);
}

// A rough transparent surface's refraction: the shading pass's interior walk (interior.glsl), its
// exits into the traced scene at the roughness's blur.
vec3 exitRadiance(vec3 p, vec3 d, float lod) { return incoming(p, d, lod); }
float dielectricFresnel(float cosI, float eta) { return fresnelDielectric(cosI, eta); }
const bool kInteriorDispersion = true;
#include "interior.glsl"
layout(constant_id = 6) const uint kTransmissionScene = 0u;  // some material transmits (TraceFeatures)

// Light leaving a rough or diffuse surface towards V, by Monte Carlo over its two lobes. The
// specular lobe's samples average the incoming light weighted by the lobe (F Vis cos / pdf, the
// Fresnel and compensation included), and that average is scaled by the lobe's albedo from the
// material model (a ratio estimator): the lobe's energy is the model's, exactly, at every pixel,
// and the samples only say where the light comes from (consistent: it converges to the lobe's
// integral as the rays grow).
vec3 gather(uint obj, GpuMaterial m, vec3 p, vec3 N, vec3 V) {
  const uint n = pc.raysPerLobe;
  float a = max(m.params.y * m.params.y, 1e-3);
  float NdotV = max(dot(N, V), 1e-4);
  vec3 diffuseColor = m.baseColor.rgb * (1.0 - m.params.x) * (1.0 - m.params.w);
  float envSize = float(textureSize(envMap, 0).x);
  mat3 basis = basisAround(N);
  SurfaceModel s = surfaceModel(m, NdotV, viewFresnel(m, NdotV));  // (scene.glsl: the model the shading pass renders)
  vec3 spec = vec3(0.0), specWeight = vec3(0.0), diff = vec3(0.0);
  const bool diffuse = max(diffuseColor.r, max(diffuseColor.g, diffuseColor.b)) > 0.0;
  // Sample i of each lobe, specular (even j) then diffuse (odd j): one traced lookup in the loop
  // (incoming() is the whole scene's shading, inlined once).
  for (uint j = 0u; j < 2u * n; ++j) {
    const uint i = j >> 1u;
    const bool specular = (j & 1u) == 0u;
    if (!specular && !diffuse) continue;
    vec2 xi = hammersley(i, n);
    vec3 L, w = vec3(1.0);
    float pdf;
    if (specular) {
      // Specular: L about a GGX half vector; BRDF cos / pdf = F Vis 4 (V.H) (N.L) / (N.H), F the
      // lobe's Fresnel with its multiple-scattering compensation.
      vec3 H = basis * sampleGgxHalfVector(xi, a);
      L = reflect(-V, H);
      float NdotL = dot(N, L), NdotH = max(dot(N, H), 1e-4), VdotH = max(dot(V, H), 1e-4);
      if (NdotL <= 0.0) continue;
      pdf = ggxD(NdotH, a) * NdotH / (4.0 * VdotH);
      w = lobeFresnel(m, s, VdotH) * smithVisibility(NdotV, NdotL, a) * 4.0 * VdotH * NdotL / NdotH;
    } else {
      // Diffuse: cosine-weighted, BRDF cos / pdf = the diffuse colour.
      float r = sqrt(xi.y), phi = float(2.0 * PRISM_PI) * xi.x;
      L = basis * vec3(r * cos(phi), r * sin(phi), sqrt(max(0.0, 1.0 - xi.y)));
      pdf = max(dot(N, L), 1e-4) / float(PRISM_PI);
    }
    const vec3 c = incoming(p, L, sampleLod(pdf, n, envSize));
    if (specular) {
      spec += w * c;
      specWeight += w;
    } else {
      diff += c;
    }
  }
  const float through = (1.0 - m.params.x) * m.params.w;
  const vec3 transmission = kTransmissionScene != 0u && through > 0.0 ? through * transmitted(obj, m, p, N, -V, mix(0.0, float(textureQueryLevels(envMap) - 1), m.params.y))
                                          : vec3(0.0);
  float occlusion = m.emissive.a;  // an occlusion texture darkens indirect light, gathered or not (glTF)
  const vec3 specular = mix(vec3(0.0), s.specular * spec / max(specWeight, vec3(1e-20)), greaterThan(specWeight, vec3(0.0)));
  return directLighting(m, s, p, N, V, false) + m.emissive.rgb + occlusion * specular +
         s.base * (occlusion * diffuseColor * diff / float(n) + transmission);
}

vec3 channelMask(int channel) { return channel < 0 ? vec3(1.0) : vec3(equal(ivec3(channel), ivec3(0, 1, 2))); }

void main() {
  uvec2 px = gl_GlobalInvocationID.xy;
  if (px.x >= pc.width || px.y >= pc.height) return;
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
        sum += r.weight * (r.depth < PRISM_REFERENCE_GATHER_DEPTH ? gather(h.object, m, h.position, N, V) : shadeProbeHit(m, h.position, N, V, 0.0, false));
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
  imageStore(outImage, ivec2(px), vec4(toHalfRange(sum), primary));
}
