// The scene as shaders see it: frame uniforms, objects (trace.glsl: buffers and ray intersection),
// materials, lights, the distant environment; surface shading shared by the probe render (compute) and the
// shading pass (fragment), so both light a surface the same way.
#ifndef PRISM_SCENE_GLSL
#define PRISM_SCENE_GLSL

#include "shared.h"
#include "display.glsl"
#include "cube_map.h"
#include "ggx.h"
#include "optics.h"

layout(std140, binding = PRISM_BIND_FRAME) uniform FrameBlock { FrameUniforms frame; };
#include "trace.glsl"  // the objects and ray intersection (uses `frame`)
// The materials and the lights: storage buffers, or, with PRISM_UNIFORM_OBJECTS (as the objects,
// trace.glsl), uniform blocks of exactly the scene's counts (specialization constants 10 and 9):
// a material read at an index all lanes share (the draw's own) is loaded once for all lanes, and
// the loop over a known count of lights reads each light at a constant offset, once.
#ifdef PRISM_UNIFORM_OBJECTS
layout(constant_id = 9) const uint kLightCount = 0u;
layout(constant_id = 10) const uint kMaterialCount = 1u;
layout(std140, binding = PRISM_BIND_MATERIALS) uniform MaterialBlock { GpuMaterial materials[kMaterialCount]; };
const uint kLightSlots = kLightCount + (kLightCount == 0u ? 1u : 0u);  // (an array has at least one)
layout(std140, binding = PRISM_BIND_LIGHTS) uniform LightBlock { GpuLight lights[kLightSlots]; };
uint lightCount() { return kLightCount; }
#else
layout(std430, binding = PRISM_BIND_MATERIALS) readonly buffer MaterialBlock { GpuMaterial materials[]; };
layout(std430, binding = PRISM_BIND_LIGHTS) readonly buffer LightBlock { GpuLight lights[]; };
uint lightCount() { return frame.counts.y; }
#endif
layout(binding = PRISM_BIND_ENV) uniform samplerCube envMap;  // RGBA32F with solid-angle weighted mips
// Irradiance of the distant environment (intensity applied), computed on the host at load.
layout(std140, binding = PRISM_BIND_ENV_SH) uniform EnvShBlock { GpuSH envSH; };  // (uniform: read once for all lanes, shade_main.glsl)
// The materials' textures, a layer each: colour (sRGB) and data (linear) arrays, trilinear, repeat
// (the other wrap modes in wrapTexCoord).
layout(binding = PRISM_BIND_TEXTURES) uniform sampler2DArray colourTextures;
layout(binding = PRISM_BIND_LINEAR_TEXTURES) uniform sampler2DArray dataTextures;
layout(std430, binding = PRISM_BIND_MATERIAL_TEXTURES) readonly buffer MaterialTextureBlock { GpuMaterialTextures materialTextures[]; };

// glTF's wrap modes on one coordinate: repeat (the sampler's), clamp to the edge texels' centres,
// mirrored repeat (continuous, so the repeating sampler filters it right).
float wrapTexCoord(float x, uint mode, float halfTexel) {
  if (mode == PRISM_WRAP_CLAMP) return clamp(x, halfTexel, 1.0 - halfTexel);
  if (mode == PRISM_WRAP_MIRROR) {
    float f = mod(x, 2.0);
    return f > 1.0 ? 2.0 - f : f;
  }
  return x;
}

// Texture t (its array: colour or data) at texture coordinates `texCoord` (TEXCOORD_0 xy, _1 zw),
// filtered over the gradients dx, dy of those coordinates.
vec4 sampleTexture(GpuTexture t, bool colour, vec4 texCoord, vec4 dx, vec4 dy) {
  bool second = t.info.y != 0u;
  // KHR_texture_transform: an affine map of the coordinates; the gradients take its linear part.
  mat2 linear = mat2(t.transformS.x, t.transformT.x, t.transformS.y, t.transformT.y);
  vec2 uv = linear * (second ? texCoord.zw : texCoord.xy) + vec2(t.transformS.z, t.transformT.z);
  vec2 gx = linear * (second ? dx.zw : dx.xy), gy = linear * (second ? dy.zw : dy.xy);
  float size = float(colour ? textureSize(colourTextures, 0).x : textureSize(dataTextures, 0).x);
  float halfTexel = 0.5 / size;
  uv = vec2(wrapTexCoord(uv.x, t.info.z & 3u, halfTexel), wrapTexCoord(uv.y, (t.info.z >> 2u) & 3u, halfTexel));
  float layer = float(t.info.x - 1u);
  bool magNearest = (t.info.z & 16u) != 0u;
  uint minFilter = (t.info.z >> 5u) & 7u;
  if (!magNearest && minFilter == PRISM_MIN_TRILINEAR)  // the sampler's own filtering
    return colour ? textureGrad(colourTextures, vec3(uv, layer), gx, gy) : textureGrad(dataTextures, vec3(uv, layer), gx, gy);
  // glTF's other filters on the trilinear sampler: the LOD from the gradients (the larger axis, as
  // the sampler's), then nearest texels (the texel centre's coordinates) or bilinear at one or two
  // mips as the filter says.
  float lod = log2(max(max(length(gx), length(gy)) * size, 1e-30));
  bool nearest;
  float lo, hi, blend = 0.0;
  float maxLod = float(colour ? textureQueryLevels(colourTextures) : textureQueryLevels(dataTextures)) - 1.0;
  if (lod <= 0.0) {
    nearest = magNearest;
    lo = hi = 0.0;
  } else {
    nearest = minFilter == PRISM_MIN_NEAREST || minFilter == PRISM_MIN_NEAREST_MIP_NEAREST || minFilter == PRISM_MIN_NEAREST_MIP_LINEAR;
    lod = min(lod, maxLod);
    if (minFilter == PRISM_MIN_NEAREST || minFilter == PRISM_MIN_LINEAR) lo = hi = 0.0;
    else if (minFilter == PRISM_MIN_NEAREST_MIP_NEAREST || minFilter == PRISM_MIN_LINEAR_MIP_NEAREST) lo = hi = floor(lod + 0.5);
    else {
      lo = floor(lod);
      hi = min(lo + 1.0, maxLod);
      blend = lod - lo;
    }
  }
  vec4 result = vec4(0.0);
  for (int k = 0; k < 2; ++k) {
    float level = k == 0 ? lo : hi;
    float w = k == 0 ? 1.0 - blend : blend;
    if (w == 0.0) continue;
    float n = max(size / exp2(level), 1.0);
    vec2 at = nearest ? (floor(fract(uv) * n) + 0.5) / n : uv;  // (the sampler repeats: fract keeps the texel)
    result += w * (colour ? textureLod(colourTextures, vec3(at, layer), level) : textureLod(dataTextures, vec3(at, layer), level));
  }
  return result;
}

// The material with its textures applied at a surface point, each multiplying its factor: the
// vertex colour and base colour (sRGB, with alpha), emissive (sRGB), metallic (B) and roughness
// (G), transmission (R), thickness (G), specular (A) and specular colour (sRGB); the occlusion texture's 1 + strength (R - 1) goes to
// emissive.a (what indirect light keeps).
GpuMaterial texturedMaterial(GpuMaterial m, uint index, vec4 texCoord, vec4 dx, vec4 dy, vec4 vertexColor) {
  if (!kTextured) return m;
  m.baseColor *= vertexColor;
  GpuTexture base = materialTextures[index].textures[PRISM_TEXTURE_BASE_COLOR],
             emissive = materialTextures[index].textures[PRISM_TEXTURE_EMISSIVE],
             mr = materialTextures[index].textures[PRISM_TEXTURE_METALLIC_ROUGHNESS],
             occlusion = materialTextures[index].textures[PRISM_TEXTURE_OCCLUSION],
             transmission = materialTextures[index].textures[PRISM_TEXTURE_TRANSMISSION],
             thickness = materialTextures[index].textures[PRISM_TEXTURE_THICKNESS];
  if (base.info.x != 0u) m.baseColor *= sampleTexture(base, true, texCoord, dx, dy);
  if (emissive.info.x != 0u) m.emissive.rgb *= sampleTexture(emissive, true, texCoord, dx, dy).rgb;
  if (mr.info.x != 0u) {
    vec4 c = sampleTexture(mr, false, texCoord, dx, dy);
    m.params.x *= c.b;
    m.params.y *= c.g;
  }
  if (occlusion.info.x != 0u)
    m.emissive.a = 1.0 + uintBitsToFloat(occlusion.info.w) * (sampleTexture(occlusion, false, texCoord, dx, dy).r - 1.0);
  if (transmission.info.x != 0u) m.params.w *= sampleTexture(transmission, false, texCoord, dx, dy).r;
  if (thickness.info.x != 0u) m.volume.x *= sampleTexture(thickness, false, texCoord, dx, dy).g;
  GpuTexture specular = materialTextures[index].textures[PRISM_TEXTURE_SPECULAR],
             specularColor = materialTextures[index].textures[PRISM_TEXTURE_SPECULAR_COLOR];
  if (specular.info.x != 0u) m.specular.a *= sampleTexture(specular, false, texCoord, dx, dy).a;
  if (specularColor.info.x != 0u) m.specular.rgb *= sampleTexture(specularColor, true, texCoord, dx, dy).rgb;
  return m;
}

// The shading normal where material `index` has a normal texture: glTF's
// normalize(TBN ((2 c - 1) (scale, scale, 1))) with T the tangent (xyz, made orthogonal to N), B =
// T.w cross(N, T), N the unit surface normal (the outside one). N itself without a normal texture
// or a tangent.
vec3 mappedNormal(uint index, vec4 texCoord, vec4 dx, vec4 dy, vec3 N, vec4 T) {
  if (!kTextured) return N;
  GpuTexture normalTexture = materialTextures[index].textures[PRISM_TEXTURE_NORMAL];
  if (normalTexture.info.x == 0u) return N;
  vec3 t = T.xyz - N * dot(N, T.xyz);
  if (dot(t, t) < 1e-20) return N;
  t = normalize(t);
  vec3 b = (T.w < 0.0 ? -1.0 : 1.0) * cross(N, t);
  vec3 c = sampleTexture(normalTexture, false, texCoord, dx, dy).xyz * 2.0 - 1.0;
  c.xy *= uintBitsToFloat(normalTexture.info.w);
  vec3 n = t * c.x + b * c.y + N * c.z;
  return dot(n, n) > 1e-20 ? normalize(n) : N;
}

// The same at a ray-traced hit of a ray along `dir`: a ray cone of width `coneWidth` (world units)
// covers coneWidth / |cos| world units on the surface, hit.uvPerWorld texture units each. The
// normal texture bends hit.normal (the outside normal, turned back to the ray's side after, and
// kept facing the ray: facingNormal).
GpuMaterial texturedMaterialAt(GpuMaterial m, inout SurfaceHit hit, float coneWidth, vec3 dir) {
  if (!kTextured) return m;
  vec2 width = hit.uvPerWorld * coneWidth / max(abs(dot(hit.normal, dir)), 0.05);
  vec4 dx = vec4(width.x, 0.0, width.y, 0.0), dy = vec4(0.0, width.x, 0.0, width.y);
  vec3 outside = hit.frontFace ? hit.normal : -hit.normal;
  vec3 n = mappedNormal(hit.material, hit.texCoord, dx, dy, outside, hit.tangent);
  hit.normal = facingNormal(hit.frontFace ? n : -n, -dir);
  return texturedMaterial(m, hit.material, hit.texCoord, dx, dy, hit.color);
}

// Whether some material is not opaque (shared.h: specialization constant 3).
layout(constant_id = 3) const uint kCoverageScene = 0u;
const bool kCoverage = kCoverageScene != 0u;

// How much of what lies behind a surface of material m (textures applied) hides: glTF's alphaMode,
// OPAQUE 1, MASK 0 or 1 by the cutoff, BLEND alpha.
float coverage(GpuMaterial m) {
  if (!kCoverage) return 1.0;
  uint mode = uint(m.volume.w);
  if (mode == PRISM_ALPHA_MASK) return m.baseColor.a >= m.attenuation.a ? 1.0 : 0.0;
  if (mode == PRISM_ALPHA_BLEND) return clamp(m.baseColor.a, 0.0, 1.0);
  return 1.0;
}

// The camera's ray through world point p: its origin (the eye, or for an orthographic camera the
// point of the camera's plane behind p) and direction I (unit, towards p; orthographic: the view's
// forward axis).
struct ViewRay {
  vec3 origin;
  vec3 dir;
};
ViewRay viewRay(vec3 p) {
  if (frame.eye.w != 0.0) return ViewRay(frame.eye.xyz, normalize(p - frame.eye.xyz));
  vec3 forward = -vec3(frame.view[0][2], frame.view[1][2], frame.view[2][2]);
  return ViewRay(p - forward * dot(p - frame.eye.xyz, forward), forward);
}

// The camera's ray through the centre of the pixel at framebuffer position `fragCoord` (xy): the
// same whatever polygon covers the pixel (an analytic sphere's drawn tessellation, SphereLod).
ViewRay fragmentRay(vec2 fragCoord) {
  vec4 ndc = vec4(fragCoord * frame.env.zw - 1.0, 0.5, 1.0);
  vec4 p = frame.invViewProj * ndc;
  return viewRay(p.xyz / p.w);
}

// Radiance of the distant environment seen along d (world space), averaged over a footprint of
// `lod` levels of its mip chain (0: its finest texels).
// 0 where the distant environment cannot be seen: the reference's camera inside a closed opaque
// object (reference.comp); 1 everywhere else.
float gOutside = 1.0;

vec3 environment(vec3 d, float lod) {
  return gOutside * frame.env.x * textureLod(envMap, d, lod).rgb;
}

// The LOD at which one environment texel covers one texel of a cube of face size n (area filter:
// a probe texel then averages the sun instead of point-sampling it).
float environmentLod(float n) {
  return max(0.0, log2(float(textureSize(envMap, 0).x) / n));
}

float saturate(float x) { return clamp(x, 0.0, 1.0); }

// Smith height-correlated visibility (Karis 2013 notation; ggxD is in ggx.h).
float smithVisibility(float NdotV, float NdotL, float a) {
  float a2 = a * a;
  float gv = NdotL * sqrt(NdotV * NdotV * (1.0 - a2) + a2);
  float gl = NdotV * sqrt(NdotL * NdotL * (1.0 - a2) + a2);
  return 0.5 / max(gv + gl, 1e-7);
}
vec3 fresnelSchlick(vec3 f0, float cosTheta) {
  float m = 1.0 - saturate(cosTheta);
  float m2 = m * m;
  return f0 + (1.0 - f0) * (m2 * m2 * m);
}
vec3 specularF0(GpuMaterial m) {
  float ior = m.params.z;
  float f = (ior - 1.0) / (ior + 1.0);
  return mix(vec3(f * f), m.baseColor.rgb, m.params.x);
}

// KHR_materials_specular on a dielectric's reflectance F (exact or Schlick, at some angle): its F0
// ((ior - 1) / (ior + 1))^2 becomes min(F0 specularColor, 1) per channel, the curve above F0
// remapped onto [F0', 1] (so grazing still reflects everything), all of it times the specular
// factor. F itself when the material leaves both at 1.
layout(constant_id = 5) const uint kSpecularScene = 0u;
const bool kSpecularExtension = kSpecularScene != 0u;
vec3 specularFresnel(GpuMaterial m, float F) {
  if (!kSpecularExtension || m.specular == vec4(1.0)) return vec3(F);
  float f = (m.params.z - 1.0) / (m.params.z + 1.0), f0 = f * f;
  vec3 tinted = min(vec3(f0) * m.specular.rgb, vec3(1.0));
  return m.specular.a * (tinted + (1.0 - tinted) * saturate((F - f0) / max(1.0 - f0, 1e-6)));
}

// The material model, one for every renderer of it (the shading pass, the probe render, the
// reference): a GGX specular lobe (height-correlated Smith) over a base that is diffuse, transmits
// or, for a metal, is absent. Its Fresnel: a dielectric's at n.v (exact, or Schlick's where the
// shading pass is asked for it; KHR_materials_specular applied), which the whole lobe carries (so
// the smooth limit is the exact interface), and a metal's Schlick curve from its base colour at
// v.h, mixed by metallic. Single scattering loses the light that bounces more than once between
// the microfacets (60 % of a white metal's at roughness 1); Kulla & Conty (2017) give that energy
// back, E_ms(mu) = (1 - E(mu)) F_ms with F_ms = F_avg^2 E_avg / (1 - F_avg (1 - E_avg)) and
// F_avg = F0 + (1 - F0) / 21 per channel (a coloured metal grows more saturated, as its multiple
// bounces do), spread in the single-scattering lobe's own shape (Filament's and Turquin's choice):
// the lobe is multiplied by 1 + E_ms / E_ss. The base receives what the lobe leaves, 1 - its
// albedo towards V, so that a white material that neither absorbs nor emits returns exactly the
// light it receives (the white furnace). E = A + B and E_avg come from the split-sum table.
layout(binding = PRISM_BIND_BRDF_LUT) uniform sampler2D brdfLut;  // (A, B, E_avg) by (n.v, roughness): BrdfTable

struct SurfaceModel {
  float f0;           // the dielectric's ((ior - 1) / (ior + 1))^2
  float ratio;        // its Fresnel at n.v over Schlick's there (exact: 1 where Schlick is asked for)
  vec3 offset, scale; // KHR_materials_specular, affine on the Fresnel F: offset + scale F (0 and 1 without it)
  vec3 dielectric;    // the dielectric's compensation
  vec3 metal;         // the metal's compensation
  vec3 specular;      // the lobe's directional albedo towards V, multiple scattering included
  vec3 base;          // 1 - the dielectric lobe's albedo: the share left to its base (diffuse, transmission)
};

// The dielectric Fresnel the renderers use unless told otherwise: exact, at n.v.
float viewFresnel(GpuMaterial m, float NdotV) { return fresnelDielectric(NdotV, 1.0 / m.params.z); }

// Kulla & Conty's energy of the light that leaves after more than one bounce, for a single-
// scattering albedo E, its hemispherical average Eavg, and F0.
vec3 multipleScattering(float E, float Eavg, vec3 f0) {
  const vec3 Favg = f0 + (1.0 - f0) / 21.0;
  return max(1.0 - E, 0.0) * Favg * Favg * Eavg / (1.0 - Favg * (1.0 - Eavg));
}

// 1 + E_ms / E_ss, or 1 where the lobe reflects nothing.
vec3 compensation(vec3 single, vec3 multiple) {
  return mix(vec3(1.0), 1.0 + multiple / max(single, vec3(1e-8)), greaterThan(single, vec3(1e-8)));
}

// Material m seen from V at n.v = NdotV; `dielectricF`: the dielectric's Fresnel there (exact, or
// Schlick's where the shading pass is asked for it). glTF's metallic mixes two materials, each of
// which conserves energy on its own: a dielectric lobe over its base, and a metal. Both lobes
// weight each microfacet by its Fresnel at v.h, Schlick's curve (which the split-sum table
// integrates: f0 A + B); the dielectric's curve is scaled by its Fresnel at n.v over Schlick's
// there, so that a smooth surface reflects its exact Fresnel.
SurfaceModel surfaceModel(GpuMaterial m, float NdotV, float dielectricF) {
  SurfaceModel s;
  const float rows = float(textureSize(brdfLut, 0).y);  // row y holds roughness y / (rows - 1)
  const vec3 lut = textureLod(brdfLut, vec2(NdotV, (m.params.y * (rows - 1.0) + 0.5) / rows), 0.0).rgb;
  const float E = lut.x + lut.y, Eavg = max(lut.z, 1e-4);
  const float f = (m.params.z - 1.0) / (m.params.z + 1.0);
  s.f0 = f * f;
  s.ratio = dielectricF / max(fresnelSchlick(vec3(s.f0), NdotV).x, 1e-8);
  s.scale = (specularFresnel(m, 1.0) - specularFresnel(m, s.f0)) / max(1.0 - s.f0, 1e-6);
  s.offset = specularFresnel(m, 1.0) - s.scale;
  const vec3 dielectric = s.offset * E + s.scale * s.ratio * (s.f0 * lut.x + lut.y), metal = m.baseColor.rgb * lut.x + lut.y;
  const vec3 dielectricMs = multipleScattering(E, Eavg, specularFresnel(m, s.f0)), metalMs = multipleScattering(E, Eavg, m.baseColor.rgb);
  s.dielectric = compensation(dielectric, dielectricMs);
  s.metal = compensation(metal, metalMs);
  s.specular = mix(dielectric + dielectricMs, metal + metalMs, m.params.x);
  s.base = max(1.0 - dielectric - dielectricMs, vec3(0.0));
  return s;
}

// The lobe's Fresnel for one direction of light (half vector h): what a Monte Carlo sample of the
// lobe or a direct light is weighted by, compensation included. Its integral over the lobe is
// s.specular.
vec3 lobeFresnel(GpuMaterial m, SurfaceModel s, float VdotH) {
  const vec3 dielectric = (s.offset + s.scale * s.ratio * fresnelSchlick(vec3(s.f0), VdotH).x) * s.dielectric;
  return mix(dielectric, fresnelSchlick(m.baseColor.rgb, VdotH) * s.metal, m.params.x);
}

vec3 absorption(GpuMaterial m);

// How direct lights cast shadows (shared.h: specialization constant 4, PRISM_SHADOWS_*): not at
// all, by shadow rays (lightThrough) or from the lights' shadow maps (shade_map.frag only).
layout(constant_id = 4) const uint kShadowsOn = PRISM_SHADOWS_OFF;
const bool kShadows = kShadowsOn == PRISM_SHADOWS_RAYS;

#ifdef PRISM_SHADOW_MAPS
layout(binding = PRISM_BIND_SHADOW_MAP) uniform sampler2DArrayShadow shadowMaps;  // compare: lit where ref <= stored
layout(std430, binding = PRISM_BIND_SHADOW_VIEWS) readonly buffer ShadowViewBlock { GpuShadowView shadowViews[]; };

// What of a light reaches p (normal N) by its shadow map: the light's views start at `firstView`;
// `toLight` is the light's position minus p (a directional light: unused). The point is moved off
// its surface along N by 1.5 texels (normal offset: covers the half-texel misplacement of the map's
// samples and the bilinear comparison's footprint at any slope, without a depth bias to tune); a
// point light's cube (or a wide spot's) picks the face by the major axis of the moved point from
// the light, so the lookup stays inside that face's widened view. One bilinear comparison (2x2
// texels, zero gradients: one level), as hard as the punctual light's true shadow. Outside the
// view (and in front of its near plane) nothing casts: lit; beyond its far plane: behind every caster.
float shadowMapVisibility(uint firstView, vec3 p, vec3 N, vec3 toLight) {
  GpuShadowView first = shadowViews[firstView];
  float texel = first.info.y > 0.5 ? first.info.x * length(toLight) : first.info.x;  // (every face of a cube alike)
  vec3 q = p + N * (1.5 * texel);
  uint view = firstView;
  if (first.info.z > 1.5) {
    vec3 d = q - (p + toLight), a = abs(d);
    uint axis = a.x >= a.y && a.x >= a.z ? 0u : a.y >= a.z ? 1u : 2u;
    view += 2u * axis + (d[axis] < 0.0 ? 1u : 0u);
  }
  vec4 c = shadowViews[view].viewProj * vec4(q, 1.0);
  if (c.w <= 0.0) return 1.0;
  vec3 ndc = c.xyz / c.w;
  vec2 uv = ndc.xy * 0.5 + 0.5;
  if (ndc.z < 0.0 || any(lessThan(uv, vec2(0.0))) || any(greaterThan(uv, vec2(1.0)))) return 1.0;
  return textureGrad(shadowMaps, vec4(uv, float(view), min(ndc.z, 1.0 - 1e-7)), vec2(0.0), vec2(0.0));
}
#endif

// The kinds of light the scene has (specialization constant 12, TraceFeatures::lightKinds): bit
// 1 << PRISM_LIGHT_* each. The code of a kind it lacks is left out (llvmpipe would run a point
// light's falloff and a spot's cone for a directional light too, masked).
layout(constant_id = 12) const uint kLightKinds = 7u;
const bool kDirectionalLights = (kLightKinds & (1u << PRISM_LIGHT_DIRECTIONAL)) != 0u;
const bool kPositionedLights = (kLightKinds & ~(1u << PRISM_LIGHT_DIRECTIONAL)) != 0u;
const bool kSpotLights = (kLightKinds & (1u << PRISM_LIGHT_SPOT)) != 0u;

// Whether some material the pipeline's rays can meet transmits (TraceFeatures, constant 6):
// without one a hit's transmission (shadeProbeHit's lookup straight through) is left out of the
// code (llvmpipe would run the lookup at every hit, taken or not).
layout(constant_id = 6) const uint kTransmissionScene = 0u;
// Whether a shadow ray may meet a surface that lets light through (constant 14, PRISM_SHADOW_HITS_*):
// by the materials, some material the rays can meet transmits (constant 6) or is not opaque (3);
// a shading pass draw whose shadow rays can meet nothing that lets light through says none
// (PRISM_VARIANT_OPAQUE_CASTERS).
// Without one, a shadow ray's first hit within reach lets none of the light through, and the hit's
// surface and material are left out of the code (llvmpipe runs them for every shadow ray, hit or not).
layout(constant_id = 14) const uint kShadowHits = PRISM_SHADOW_HITS_BY_MATERIALS;
const bool kSeeThroughShadows = (kShadowHits >> 1u) + (kShadowHits & 1u) * (kCoverageScene + kTransmissionScene) != 0u;  // (no ||, &&: glslang branches)

// What of a light's radiance reaches p from direction L (unit) over the distance maxT: all of it
// without shadows; else what the surfaces in between let through, up to PRISM_COVERAGE_LAYERS of
// them: what a surface does not cover (coverage), and of what it covers, the transmitted part
// ((1 - metallic) transmission) through each interface, 1 - F (exact dielectric Fresnel at the
// angle on the air side, as through a slab with parallel faces, whose two crossings reflect alike),
// tinted by the base colour on the way in, Beer-Lambert on the way out. No refraction: the shadow
// ray keeps its direction (no caustics). skipHero leaves out the probe's owner. `light`: its index
// (a directional light's shadow rays test their grid cell's objects: kShadowGrids).
vec3 lightThrough(vec3 p, vec3 L, float maxT, bool skipHero, uint light) {
  if (!kShadows) return vec3(1.0);
  // With the grids every directional light has one (maxT: kNoHit); without positioned lights the
  // other path is left out of the code.
  const bool grid = kShadowGrids && (!kPositionedLights || maxT >= kNoHit);
  const uint cell = grid ? shadowCellOf(light, p) : 0u;
  vec3 pass = vec3(1.0);
  for (int layer = 0; layer < PRISM_COVERAGE_LAYERS; ++layer) {
    uint object;
#ifdef PRISM_DRAW_CASTERS
    const RayHit nearest = grid ? nearestInShadowCell(cell, p, L, skipHero, object)
                                : nearestOfDrawCasters(p, L, skipHero, object);  // (the shading pass: its draw's casters)
#else
    const RayHit nearest = grid ? nearestInShadowCell(cell, p, L, skipHero, object) : nearestHit(p, L, skipHero, object);
#endif
    if (!kSeeThroughShadows) return nearest.t >= maxT ? pass : vec3(0.0);  // (an opaque surface: pass *= 1 - 1)
    SurfaceHit h;
    const float t = surfaceOf(object, nearest, 0u, p, L, h);
    if (t >= maxT) return pass;
    GpuMaterial m = texturedMaterialAt(materials[h.material], h, 0.0, L);
    float a = coverage(m);
    float through = (1.0 - m.params.x) * m.params.w;
    if (through > 0.0) {
      float F = fresnelDielectric(abs(dot(L, h.normal)), 1.0 / m.params.z);
      vec3 crossing = through * (1.0 - F) * (h.frontFace ? m.baseColor.rgb : exp(-absorption(m) * t));
      pass *= (1.0 - a) + a * crossing;
    } else {
      pass *= 1.0 - a;
    }
    if (max(pass.r, max(pass.g, pass.b)) <= 1e-4) return vec3(0.0);
    p = h.position;
    maxT -= t;
  }
  return pass;
}

// Direct lighting from the scene's lights at point p with normal N seen from V (all world space),
// shadowed (lightThrough; skipHero: as the probe sees the scene), through the material model s.
vec3 directLighting(GpuMaterial m, SurfaceModel s, vec3 p, vec3 N, vec3 V, bool skipHero) {
  vec3 sum = vec3(0.0);
  float a = max(m.params.y * m.params.y, 1e-3);
  vec3 diffuseColor = m.baseColor.rgb * (1.0 - m.params.x) * (1.0 - m.params.w);
  float NdotV = max(dot(N, V), 1e-4);
  uint firstView = 0u;  // the light's first shadow view (PRISM_SHADOWS_MAP)
  for (uint i = 0u; i < lightCount(); ++i) {
    GpuLight light = lights[i];
#ifdef PRISM_SHADOW_MAPS
    uint lightViews = kShadowsOn == PRISM_SHADOWS_MAP ? uint(shadowViews[firstView].info.z) : 0u;
#endif
    vec3 L;
    vec3 radiance = light.color.rgb;
    float distance = kNoHit;
    if (kDirectionalLights && (!kPositionedLights || uint(light.position.w) == PRISM_LIGHT_DIRECTIONAL)) {
      L = -normalize(light.position.xyz);
    } else {
      vec3 d = light.position.xyz - p;
      float d2 = max(dot(d, d), 1e-8);
      L = d * inversesqrt(d2);
      radiance /= d2;
      distance = sqrt(d2);
      if (kSpotLights && uint(light.position.w) == PRISM_LIGHT_SPOT) {
        // KHR_lights_punctual's cone: full inside the inner angle, none outside the outer, the
        // square of a linear ramp between (in the cosine).
        float t = saturate((dot(-L, light.spot.xyz) - light.spot.w) / max(light.color.a - light.spot.w, 1e-4));
        radiance *= t * t;
      }
    }
    float NdotL = dot(N, L);
#ifdef PRISM_SHADOW_MAPS
    uint view = firstView;
    firstView += lightViews;
    if (NdotL <= 0.0) continue;
    if (kShadowsOn == PRISM_SHADOWS_MAP) radiance *= shadowMapVisibility(view, p, N, light.position.xyz - p);
#else
    if (NdotL <= 0.0) continue;
    radiance *= lightThrough(p, L, distance, skipHero, i);
#endif
    vec3 H = normalize(L + V);
    float NdotH = saturate(dot(N, H));
    vec3 spec = lobeFresnel(m, s, dot(V, H)) * ggxD(NdotH, a) * smithVisibility(NdotV, NdotL, a);
    vec3 diff = s.base * diffuseColor / float(PRISM_PI);
    sum += (diff + spec) * radiance * NdotL;
  }
  return sum;
}

// Irradiance E(n) (not divided by pi) from 9 RGB SH coefficients; world axes are the SH axes.
vec3 evalIrradianceSH(GpuSH s, vec3 n) {
  return s.coeffs[0].rgb * 0.282095 + s.coeffs[1].rgb * (0.488603 * n.y) + s.coeffs[2].rgb * (0.488603 * n.z) +
         s.coeffs[3].rgb * (0.488603 * n.x) + s.coeffs[4].rgb * (1.092548 * n.x * n.y) +
         s.coeffs[5].rgb * (1.092548 * n.y * n.z) + s.coeffs[6].rgb * (0.315392 * (3.0 * n.z * n.z - 1.0)) +
         s.coeffs[7].rgb * (1.092548 * n.x * n.z) + s.coeffs[8].rgb * (0.546274 * (n.x * n.x - n.y * n.y));
}

// Radiance leaving a surface hit by a probe ray: direct light, diffuse from the distant
// environment's irradiance SH (the shading pass uses the probe's own SH the same way), a one-bounce
// reflection of the environment (blurred with roughness along its mip chain), transmission as a
// thin slab (the environment behind, same blur), and emission, weighted by the material model
// (surfaceModel) as the shading pass weights them. `footprintLod`: the finest environment level the lookups may use (the probe texel's footprint,
// or a Monte Carlo sample's).

vec3 shadeProbeHit(GpuMaterial m, vec3 p, vec3 N, vec3 V, float footprintLod, bool skipHero) {
  float NdotV = max(dot(N, V), 1e-4);
  SurfaceModel s = surfaceModel(m, NdotV, viewFresnel(m, NdotV));
  vec3 diffuseColor = m.baseColor.rgb * (1.0 - m.params.x) * (1.0 - m.params.w);
  float maxLod = float(textureQueryLevels(envMap) - 1);
  float lod = mix(min(footprintLod, maxLod), maxLod, saturate(m.params.y));
  vec3 spec = environment(reflect(-V, N), lod);
  vec3 diffuse = gOutside * diffuseColor * max(evalIrradianceSH(envSH, N), vec3(0.0)) / float(PRISM_PI);
  // Transmission as a thin slab: the environment straight through, tinted, blurred like the lobe.
  vec3 through = kTransmissionScene != 0u ? (1.0 - m.params.x) * m.params.w * m.baseColor.rgb * environment(-V, lod) : vec3(0.0);
  float occlusion = m.emissive.a;  // of indirect light (an occlusion texture)
  return directLighting(m, s, p, N, V, skipHero) + s.base * (occlusion * diffuse + through) + occlusion * s.specular * spec +
         m.emissive.rgb;
}

// Radiance arriving at `origin` along `dir` (unit): the surfaces hit shaded locally (shadeProbeHit,
// textures at a ray cone `spread` wide per unit of distance), seen through what they do not cover
// (coverage: up to PRISM_COVERAGE_LAYERS of them), and the environment beyond, all lookups at
// `lod` levels or coarser. `distance`: to the first surface that covers at least half
// (PRISM_MISS_DISTANCE: none). skipHero leaves out the probe's owner.
// `missLod`: the environment's level where the ray escapes (lod elsewhere: the surfaces' lookups).
vec3 radianceAlong(vec3 origin, vec3 dir, bool skipHero, float spread, float lod, float missLod, out float distance) {
  vec3 sum = vec3(0.0);
  float keep = 1.0, travelled = 0.0;
  distance = PRISM_MISS_DISTANCE;
  for (int layer = 0; layer < (kCoverage ? PRISM_COVERAGE_LAYERS : 1); ++layer) {
    SurfaceHit hit;
    float t = traceAlong(origin, dir, skipHero, hit);  // (the probe render: its tile's objects)
    if (t >= kNoHit) return sum + keep * environment(dir, missLod);
    travelled += t;
    GpuMaterial m = texturedMaterialAt(materials[hit.material], hit, travelled * spread, dir);  // (bends hit.normal)
    float a = coverage(m);
    if (a >= 0.5 && distance == PRISM_MISS_DISTANCE) distance = travelled;
    if (a > 0.0) sum += keep * a * shadeProbeHit(m, hit.position, hit.normal, -dir, lod, skipHero);
    keep *= 1.0 - a;
    if (keep <= 1e-4) return sum;
    origin = hit.position;
  }
  return sum + keep * environment(dir, missLod);
}
vec3 radianceAlong(vec3 origin, vec3 dir, bool skipHero, float spread, float lod, out float distance) {
  return radianceAlong(origin, dir, skipHero, spread, lod, lod, distance);
}

// Beer-Lambert: the absorption coefficient per channel (per world unit) of material m.
vec3 absorption(GpuMaterial m) {
  float distance = m.volume.y;
  if (distance >= 1e38) return vec3(0.0);
  return -log(max(m.attenuation.rgb, vec3(1e-6))) / max(distance, 1e-6);
}

// The three channels' IOR under KHR_materials_dispersion (dispersion = 20 / Abbe number): the
// Abbe number V = (n_d - 1) / (n_F - n_C) spreads n_F - n_C = (n_d - 1) dispersion / 20 around n_d,
// red at the C line, blue at the F line.
vec3 channelIors(GpuMaterial m) {
  float ior = m.params.z;
  float half_ = (ior - 1.0) * m.volume.z / 40.0;
  return vec3(ior - half_, ior, ior + half_);
}

// fp32 storage of radiance: no NaN (becomes 0), no Inf (clamped), never negative.
vec3 finiteRadiance(vec3 c) {
  c = mix(c, vec3(0.0), isnan(c));
  return clamp(c, vec3(0.0), vec3(PRISM_RADIANCE_MAX));
}

// fp16 storage: no NaN, no Inf, nothing above the largest half.
vec3 toHalfRange(vec3 c) {
  c = mix(c, vec3(0.0), isnan(c));
  return clamp(c, vec3(0.0), vec3(PRISM_HALF_MAX));
}

// What the shading pass writes for radiance c (sky.frag, shade_main.glsl): the HDR target's value,
// or with the tone map fused into the pass (`display`: an RGBA8 target, ShadePass::Target::Display)
// the display value the tone-mapping pass makes of that HDR value. c is first cut to fp16's 10
// mantissa bits, as lavapipe's RGBA16F target rounds it (toward zero; packHalf2x16 rounds
// otherwise there): there both ways give the same image to the bit. A device whose target rounds
// to nearest differs from it by one 8-bit step at a few pixels (display.glsl's curve moves less
// than a step for fp16's 2^-11).
vec3 shadedOutput(vec3 c, bool display) {
  c = toHalfRange(c);
  if (!display) return c;
  return displayEncode(uintBitsToFloat(floatBitsToUint(c) & 0xFFFFE000u), frame.display.x);
}

#endif
