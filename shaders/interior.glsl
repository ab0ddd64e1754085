// Refraction into a transparent object and out of it, written once for the renderers of the
// material model: the shading pass (probe_shading.glsl: light leaves through the probe) and the
// reference (reference.comp: leaves into the traced scene). The includer defines, before it:
//   vec3 exitRadiance(vec3 p, vec3 d, float lod): radiance arriving at p (on the surface, leaving
//     the object) from direction d, blurred like a lobe of `lod` prefiltered levels;
//   float dielectricFresnel(float cosI, float eta): the dielectric Fresnel it uses;
//   const bool kInteriorDispersion: whether dispersive materials get one path per channel;
//   const bool kFirstExitApart: true: the first exit's exitRadiance is called once, after the
//     walk, and the later exits' light comes from vec3 laterExitRadiance(vec3 p, vec3 d, float lod)
//     (a costly first lookup then runs once, not masked in every step of the walk);
//   const bool kInteriorSphere: the object walked is an analytic sphere (the shading pass's sphere
//     variant): the walk in closed form (sphereWalk), not by traceObject, which runs every shape's
//     test and surface at every exit (llvmpipe runs the branches a lane does not take).
#ifndef PRISM_INTERIOR_GLSL
#define PRISM_INTERIOR_GLSL

#include "optics.h"
#include "scene.glsl"

// What a walk's exits have let out so far; with kFirstExitApart the first exit is kept for after
// the walk (total).
struct Exits {
  vec3 sum, firstAt, firstDir, firstShare;
};

// Exit k lets `share` of the light out at `at`, along `dir`.
void leave(inout Exits e, int k, vec3 share, vec3 at, vec3 dir, float lod) {
  if (!kFirstExitApart) e.sum += share * exitRadiance(at, dir, lod);
  else if (k == 0) {
    e.firstAt = at;
    e.firstDir = dir;
    e.firstShare = share;
  } else e.sum += share * laterExitRadiance(at, dir, lod);
}

vec3 total(Exits e, float lod) {
  if (kFirstExitApart && max(e.firstShare.r, max(e.firstShare.g, e.firstShare.b)) > 0.0)
    e.sum += e.firstShare * exitRadiance(e.firstAt, e.firstDir, lod);
  return e.sum;
}

// The walk inside an analytic sphere, in closed form (kInteriorSphere): every chord of a sphere
// meets the surface at the angle it entered at (theta, from the inward normal), so each is
// 2 r cos(theta) long and every inner hit has the same Fresnel F and the same attenuation; the
// k-th hit's normal is the entry's turned in the plane of incidence by k (pi - 2 theta) about the
// centre, and light leaves it at the outer angle asin(ior sin(theta)) (Snell; never totally
// reflected: the angle is the one it entered at). The same exits, weights and directions as the
// general walk below (PRISM_INTERIOR_BOUNCES exits, the last taking what is left) without its
// per-exit intersection, refraction, Fresnel and Beer-Lambert terms, and without its early end
// where less than 1e-4 is left: at this cost per exit ending early saves nothing (measured), and
// on llvmpipe a lane that has left the loop changed the cube lookups of those still in it by a
// rounding step (GpuTest.ASpheresTessellationChangesNoPixelOfIt saw it). p lies on the sphere,
// d (unit) points into it.
vec3 sphereWalk(uint obj, GpuMaterial m, vec3 p, vec3 d, float ior, float lod) {
  const vec4 sphere = objects[obj].params;
  const vec3 n0 = normalize(p - sphere.xyz);  // outward at p
  const float cosT = clamp(-dot(d, n0), 0.0, 1.0);
  vec3 u = d + cosT * n0;  // d along the surface: the plane of incidence is (n0, u)
  const float sinT = length(u);
  const vec3 other = abs(n0.x) < 0.9 ? vec3(1.0, 0.0, 0.0) : vec3(0.0, 1.0, 0.0);
  u = sinT > 1e-7 ? u / sinT : normalize(cross(n0, other));  // head on: any (no turn but by pi)
  const float sinI = min(ior * sinT, 1.0), cosI = sqrt(max(1.0 - sinI * sinI, 0.0));
  const float F = dielectricFresnel(cosT, ior);  // from inside, at every inner hit
  const vec3 chord = exp(-absorption(m) * (2.0 * sphere.w * cosT));
  // The turn from one hit to the next, phi = pi - 2 theta.
  const float cosPhi = sinT * sinT - cosT * cosT, sinPhi = 2.0 * sinT * cosT;
  float c = 1.0, s = 0.0;  // cos and sin of k phi
  vec3 w = vec3(1.0);
  Exits exits = Exits(vec3(0.0), p, d, vec3(0.0));
  for (int k = 0; k < PRISM_INTERIOR_BOUNCES; ++k) {
    const float c1 = c * cosPhi - s * sinPhi;
    s = s * cosPhi + c * sinPhi;
    c = c1;
    w *= chord;
    const vec3 normal = c * n0 + s * u, along = c * u - s * n0;  // the hit's outward normal, its tangent
    const vec3 at = sphere.xyz + sphere.w * normal, dir = cosI * normal + sinI * along;
    const bool last = k + 1 == PRISM_INTERIOR_BOUNCES;
    leave(exits, k, last ? w : w * (1.0 - F), at, dir, lod);
    if (last) break;
    w *= F;
  }
  return total(exits, lod);
}

// Radiance carried out of object `obj` by light that entered at p along the refracted direction d
// (inside), for one IOR: the ray is traced inside the object; at each exit the transmitted part
// leaves (exitRadiance) and the rest reflects back in, PRISM_INTERIOR_BOUNCES exits, at the last
// of which all that is left leaves (refracted, or unbent under total internal reflection): the
// walk's end loses no light (a sphere's rim reflects almost everything inside, and lost 4-6 % of
// it at 8 exits), as the reference's paths that end inside a medium. Open meshes and planes (no
// exit found) fall back to KHR_materials_volume's thickness: a slab with parallel faces. One
// exitRadiance call (the reference's traces the scene: inlined once).
vec3 transmittedThrough(uint obj, GpuMaterial m, vec3 p, vec3 d, vec3 I, vec3 N, float ior, float lod) {
  if (kInteriorSphere) return sphereWalk(obj, m, p, d, ior, lod);
  vec3 sigma = absorption(m);
  vec3 w = vec3(1.0);
  Exits exits = Exits(vec3(0.0), p, d, vec3(0.0));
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
    if (max(share.r, max(share.g, share.b)) > 0.0) leave(exits, k, share, at, dir, lod);
    if (last) break;
    w *= F;
    if (max(w.r, max(w.g, w.b)) < 1e-4) break;
    d = reflectDir(d, h.normal);
    p = h.position;
    N = h.normal;
  }
  return total(exits, lod);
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
