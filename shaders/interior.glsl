// Refraction into a transparent object and out of it, written once for the renderers of the
// material model: the shading pass (probe_shading.glsl: light leaves through the probe) and the
// reference (reference.comp: leaves into the traced scene). The includer defines, before it:
//   vec3 exitRadiance(vec3 p, vec3 d, float lod): radiance arriving at p (on the surface, leaving
//     the object) from direction d, blurred like a lobe of `lod` prefiltered levels;
//   float dielectricFresnel(float cosI, float eta): the dielectric Fresnel it uses;
//   const bool kInteriorDispersion: whether dispersive materials get one path per channel;
//   const bool kFirstExitApart: true: the first exit's exitRadiance is called once, after the
//     walk, and the later exits' light comes from vec3 laterExitRadiance(vec3 p, vec3 d, float lod)
//     (a costly first lookup then runs once, not masked in every step of the walk).
#ifndef PRISM_INTERIOR_GLSL
#define PRISM_INTERIOR_GLSL

#include "optics.h"
#include "scene.glsl"

// Radiance carried out of object `obj` by light that entered at p along the refracted direction d
// (inside), for one IOR: the ray is traced inside the object; at each exit the transmitted part
// leaves (exitRadiance) and the rest reflects back in, PRISM_INTERIOR_BOUNCES exits, at the last
// of which all that is left leaves (refracted, or unbent under total internal reflection): the
// walk's end loses no light (a sphere's rim reflects almost everything inside, and lost 4-6 % of
// it at 8 exits), as the reference's paths that end inside a medium. Open meshes and planes (no
// exit found) fall back to KHR_materials_volume's thickness: a slab with parallel faces. One
// exitRadiance call (the reference's traces the scene: inlined once).
vec3 transmittedThrough(uint obj, GpuMaterial m, vec3 p, vec3 d, vec3 I, vec3 N, float ior, float lod) {
  vec3 sigma = absorption(m);
  vec3 sum = vec3(0.0), w = vec3(1.0);
  vec3 firstAt = p, firstDir = d, firstShare = vec3(0.0);  // (kFirstExitApart)
  for (int k = 0; k < PRISM_INTERIOR_BOUNCES; ++k) {
    SurfaceHit h;
    float t = traceObject(obj, p, d, h);
    vec3 at, dir, share;
    float F = 0.0;
    const bool slab = t >= kNoHit, last = slab || k + 1 == PRISM_INTERIOR_BOUNCES;
    if (slab) {
      // No way out found: a slab of the material's thickness (object scale) with faces parallel to
      // the surface at p (normal N), crossed along d, leaving along I.
      float thickness = m.volume.x * length(mat3(objects[obj].worldFromObject)[0]);
      float cosT = max(abs(dot(d, N)), 1e-3);
      at = p + thickness * d;
      dir = k == 0 ? I : d;
      share = w * exp(-sigma * thickness / cosT);
    } else {
      w *= exp(-sigma * t);
      float cosI = -dot(d, h.normal);  // h.normal faces the ray (inward)
      F = dielectricFresnel(cosI, ior);
      at = h.position;
      dir = F < 1.0 ? refractDir(d, h.normal, ior) : d;
      share = last ? w : w * (1.0 - F);
    }
    if (max(share.r, max(share.g, share.b)) > 0.0) {
      if (!kFirstExitApart) sum += share * exitRadiance(at, dir, lod);
      else if (k == 0) {
        firstAt = at;
        firstDir = dir;
        firstShare = share;
      } else sum += share * laterExitRadiance(at, dir, lod);
    }
    if (last) break;
    w *= F;
    if (max(w.r, max(w.g, w.b)) < 1e-4) break;
    d = reflectDir(d, h.normal);
    p = h.position;
    N = h.normal;
  }
  if (kFirstExitApart && max(firstShare.r, max(firstShare.g, firstShare.b)) > 0.0) sum += firstShare * exitRadiance(firstAt, firstDir, lod);
  return sum;
}

// Everything transmitted into object `obj` at p (normal N facing the viewer, incident I), tinted
// by the base colour (KHR_materials_transmission); one path per channel with dispersion.
vec3 transmitted(uint obj, GpuMaterial m, vec3 p, vec3 N, vec3 I, float lod) {
  bool disperse = kInteriorDispersion && m.volume.z > 0.0;
  vec3 iors = disperse ? channelIors(m) : vec3(m.params.z);
  vec3 result;
  for (int c = 0; c < (disperse ? 3 : 1); ++c) {
    float ior = iors[c];
    vec3 T = refractDir(I, N, 1.0 / ior);
    if (dot(T, T) == 0.0) { result[c] = 0.0; continue; }  // total internal reflection (ior < 1)
    vec3 L = transmittedThrough(obj, m, p, T, I, N, ior, lod);
    if (!disperse) return m.baseColor.rgb * L;
    result[c] = L[c];
  }
  return m.baseColor.rgb * result;
}

#endif
