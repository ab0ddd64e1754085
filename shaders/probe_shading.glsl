// Shading a surface with the frame's probe (the shading pass): lookups in the prefiltered cube or
// its sphere map, local correction of the lookup direction (box projection, a march along the
// probe's distance channel, or a trace of the scene), and the refraction through both interfaces of a transparent object
// (interior.glsl, its exits read through the probe), with Beer-Lambert attenuation and per-channel
// IOR for dispersion. What runs is the pipeline's variant (PRISM_VARIANT_*, shared.h), a
// specialization constant, so each pipeline holds only the code its objects need.
#ifndef PRISM_PROBE_SHADING_GLSL
#define PRISM_PROBE_SHADING_GLSL

#include "optics.h"
#include "scene.glsl"

layout(constant_id = 0) const uint kVariant = 0u;
const bool kTransmission = (kVariant & PRISM_VARIANT_TRANSMISSION) != 0u;
const bool kDispersion = (kVariant & PRISM_VARIANT_DISPERSION) != 0u;
const bool kInteriorDispersion = kDispersion;  // (interior.glsl)
const bool kAnalyticSphere = (kVariant & PRISM_VARIANT_SPHERE) != 0u;
const bool kInteriorSphere = kAnalyticSphere;  // (interior.glsl)
const bool kSchlick = (kVariant & PRISM_VARIANT_SCHLICK) != 0u;
const bool kSphereMap = (kVariant & PRISM_VARIANT_SPHERE_MAP) != 0u;
const uint kCorrection = (kVariant >> PRISM_VARIANT_CORRECTION_SHIFT) & 3u;
const uint kMode = (kVariant >> PRISM_VARIANT_MODE_SHIFT) & 3u;
const bool kAlphaMask = (kVariant & PRISM_VARIANT_ALPHA_MASK) != 0u;
const bool kBlend = (kVariant & PRISM_VARIANT_BLEND) != 0u;
const bool kDoubleSided = (kVariant & PRISM_VARIANT_DOUBLE_SIDED) != 0u;
const bool kInside = (kVariant & PRISM_VARIANT_INSIDE) != 0u;
const bool kDisplay = (kVariant & PRISM_VARIANT_DISPLAY) != 0u;

layout(binding = PRISM_BIND_PROBE) uniform samplerCube probe;  // prefiltered: level l = roughness l/(levels-1)
layout(binding = PRISM_BIND_PROBE_DISTANCE) uniform samplerCube probeDistance;  // alpha: hit distance from the probe
layout(binding = PRISM_BIND_SPHERE_MAP) uniform sampler2D sphereMap;  // level l made from probe level l

// The sphere map's texture coordinates for a world direction: the classic mapping of the view-space
// reflection vector r, (s, t) = r.xy / m + 1/2 with m = 2 sqrt(r.x^2 + r.y^2 + (r.z + 1)^2); t grows
// downwards in the image (row 0 at the top). Singular at r = (0, 0, -1), straight ahead.
vec2 sphereMapCoord(vec3 worldDir) {
  vec3 r = mat3(frame.view) * worldDir;
  float m = 2.0 * sqrt(r.x * r.x + r.y * r.y + (r.z + 1.0) * (r.z + 1.0));
  vec2 st = r.xy / max(m, 1e-20);
  return vec2(0.5 + st.x, 0.5 - st.y);
}

// Box projection (Lagarde 2012): where the ray p + t d leaves the probe's proxy box, seen from the
// probe. Outside the box (or with no box) the direction is left alone.
vec3 boxCorrected(vec3 p, vec3 d) {
  vec3 lo = frame.boxMin.xyz, hi = frame.boxMax.xyz;
  if (frame.boxMin.w == 0.0 || any(lessThanEqual(p, lo)) || any(greaterThanEqual(p, hi))) return d;
  vec3 safe = mix(d, vec3(1e-20), equal(d, vec3(0.0)));
  vec3 tHi = (hi - p) / safe, tLo = (lo - p) / safe;
  vec3 tExit = max(tHi, tLo);
  float t = min(min(tExit.x, tExit.y), tExit.z);
  return p + t * d - frame.probe.xyz;
}

// How far x lies beyond what the probe saw in its direction (negative: in front of it).
float beyondProbe(vec3 x) {
  vec3 u = x - frame.probe.xyz;
  float r = length(u);
  return r - textureLod(probeDistance, u, 0.0).a;
}

// A march along the probe's distance channel: the first point of p + t d that the probe saw on a
// surface (geometric steps out to the scene's extent, then bisection); its direction from the probe.
// A ray that crosses only depth discontinuities (passes behind an edge) keeps d (the far environment).
vec3 marchCorrected(vec3 p, vec3 d) {
  float extent = frame.boxMax.w;
  if (extent <= 0.0) return d;
  float tPrev = 0.0, fPrev = beyondProbe(p);
  float t = extent * 1e-3;
  const float grow = pow(2.0 * 1e3, 1.0 / float(PRISM_MARCH_STEPS - 1));  // reaches 2 x extent
  for (int i = 0; i < PRISM_MARCH_STEPS; ++i, t *= grow) {
    float f = beyondProbe(p + t * d);
    if (fPrev < 0.0 && f >= 0.0) {
      float a = tPrev, b = t;
      for (int k = 0; k < PRISM_MARCH_REFINE; ++k) {
        float m = 0.5 * (a + b);
        if (beyondProbe(p + m * d) < 0.0) a = m; else b = m;
      }
      vec3 x = p + b * d;
      // A real surface: the crossing lands on it (a jump behind an edge stays far beyond it).
      if (beyondProbe(x) <= 0.05 * length(x - frame.probe.xyz) + 2.0 * (b - a)) return x - frame.probe.xyz;
    }
    tPrev = t;
    fPrev = f;
  }
  return d;
}

// The probe's lookup direction for a lookup at p along d, found by tracing the scene itself (the
// objects, the hero included, so a non-convex object sees itself): the direction from the probe
// to the first surface the ray meets, or d where it meets none.
vec3 tracedDirection(vec3 p, vec3 d) {
  SurfaceHit hit;
  if (traceScene(p, d, false, hit) >= kNoHit) return d;
  return hit.position - frame.probe.xyz;
}

// The frame's probe (its sphere map, if the options say so) along world direction dir (any
// length), blurred to the prefiltered level `lod`.
vec3 probeLookup(vec3 dir, float lod) {
  if (kSphereMap) return gOutside * textureLod(sphereMap, sphereMapCoord(normalize(dir)), lod).rgb;
  return gOutside * textureLod(probe, dir, lod).rgb;
}

// Radiance arriving at world point p from direction d through the probe, blurred to the
// prefiltered level `lod` (correction and lookup as the frame's options say). With trace
// correction a sharp lookup (below level 1) follows the ray into the scene and shades the surface
// it meets where it is, seen from p, as the probe render shades its hits (scene.glsl,
// radianceAlong: direct light with shadows, the distant environment, which a miss reads): the
// probe holds the same surfaces seen from its centre, which differ from p's view where they are
// glossy, at grazing angles, or hidden from the probe. A rougher lookup reads the probe towards
// the surface the ray meets (tracedDirection).
vec3 probeRadiance(vec3 p, vec3 d, float lod) {
  vec3 dir = d;
  if (kCorrection == PRISM_CORRECTION_TRACE) {
    if (lod < 1.0) {
      float distance;
      return radianceAlong(p, d, false, 0.0, 0.0, distance);
    }
    dir = tracedDirection(p, d);
  } else if (kCorrection == PRISM_CORRECTION_BOX) {
    dir = boxCorrected(p, d);
  } else if (kCorrection == PRISM_CORRECTION_MARCH) {
    dir = marchCorrected(p, d);
  }
  return probeLookup(dir, lod);
}

// The dielectric Fresnel reflectance the options ask for (exact, or Schlick's approximation).
float dielectricFresnel(float cosI, float eta) {
  return kSchlick ? fresnelSchlickDielectric(cosI, eta) : fresnelDielectric(cosI, eta);
}

// The interior walk (interior.glsl) leaves through the probe. With trace correction only its first
// exit is traced (once, after the walk); the later ones carry what the inner surface reflected
// back in, a few % of the light, and read the probe along their own direction.
vec3 exitRadiance(vec3 p, vec3 d, float lod) { return probeRadiance(p, d, lod); }
const bool kFirstExitApart = kCorrection == PRISM_CORRECTION_TRACE;
vec3 laterExitRadiance(vec3 p, vec3 d, float lod) { return probeLookup(d, lod); }
#include "interior.glsl"

#endif
