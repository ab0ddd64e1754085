// Ray intersection with the scene's objects (layouts in shared.h): analytic spheres (world space),
// boxes and planes (object space), and triangle meshes through their BVHs (object space,
// Möller–Trumbore). Rays are taken into object space by GpuObject.objectFromWorld without
// renormalizing the direction, so every t is a world distance along the unit world ray.
// Needs `frame` (FrameUniforms) declared before it is included, as scene.glsl does.
#ifndef PRISM_TRACE_GLSL
#define PRISM_TRACE_GLSL

#include "shared.h"

layout(std430, binding = PRISM_BIND_OBJECTS) readonly buffer ObjectBlock { GpuObject objects[]; };
layout(std430, binding = PRISM_BIND_VERTICES) readonly buffer VertexBlock { GpuVertex vertices[]; };
layout(std430, binding = PRISM_BIND_TRIANGLES) readonly buffer TriangleBlock { GpuTriangle triangles[]; };
layout(std430, binding = PRISM_BIND_BVH) readonly buffer BvhBlock { GpuBvhNode bvhNodes[]; };
// The top level over the objects (scene/bvh.h, ObjectBvh): leaves hold ranges of tlasObjects.
layout(std430, binding = PRISM_BIND_TLAS) readonly buffer TlasBlock { GpuBvhNode tlasNodes[]; };
layout(std430, binding = PRISM_BIND_TLAS_OBJECTS) readonly buffer TlasObjectBlock { uint tlasObjects[]; };

// The shapes this pipeline intersects (shared.h: specialization constant 1).
layout(constant_id = 1) const uint kShapes = PRISM_SHAPES_ALL;
const bool kSpheres = (kShapes & (1u << PRISM_OBJECT_SPHERE)) != 0u;
const bool kBoxes = (kShapes & (1u << PRISM_OBJECT_BOX)) != 0u;
const bool kPlanes = (kShapes & (1u << PRISM_OBJECT_PLANE)) != 0u;
const bool kMeshes = (kShapes & (1u << PRISM_OBJECT_MESH)) != 0u;
// Whether a material the rays can hit samples a texture (shared.h: specialization constant 2): else
// the hits' texture coordinates are never computed.
layout(constant_id = 2) const uint kTexturedScene = 0u;
const bool kTextured = kTexturedScene != 0u;
// Whether rays walk the top level over the objects (specialization constant 7: more than
// PRISM_FLAT_OBJECTS of them), or test every object in order.
layout(constant_id = 7) const uint kTopLevelScene = 0u;
const bool kTopLevel = kTopLevelScene != 0u;

const float kNoHit = 3.0e38;
const float kRayTMin = PRISM_RAY_TMIN;

struct SurfaceHit {
  vec3 position;   // world
  vec3 normal;     // world, unit; turned to the side the ray came from
  uint material;
  uint object;
  bool frontFace;  // the ray hit the outside (the normal was not turned)
  vec4 texCoord;   // TEXCOORD_0 xy, TEXCOORD_1 zw (meshes, with kTextured; else 0)
  vec2 uvPerWorld; // texture-coordinate units per world unit on the triangle, per set (for the texture LOD)
  vec4 tangent;    // world xyz (not unit), w the bitangent's sign, of the outside surface (meshes, with kTextured; else 0)
  vec4 color;      // the vertex colour (meshes, with kTextured; else 1)
};

// A hit candidate: distance, normal (shading and geometric) in the space it was found in, and
// (meshes, with kTextured) the texture coordinates and their units per object-space unit.
struct Candidate {
  float t;
  vec3 normal;
  vec3 geometric;
  vec4 texCoord;
  vec2 uvPerUnit;
  vec4 tangent;
  vec4 color;
};

const Candidate kMiss = Candidate(kNoHit, vec3(0.0, 1.0, 0.0), vec3(0.0, 1.0, 0.0), vec4(0.0), vec2(0.0), vec4(0.0), vec4(1.0));

// World-space sphere (xyz center, w radius); dir is unit. The near root unless it is behind.
Candidate hitSphere(vec3 origin, vec3 dir, vec4 sphere, float tMax) {
  vec3 oc = origin - sphere.xyz;
  float b = dot(oc, dir);
  float disc = b * b - (dot(oc, oc) - sphere.w * sphere.w);
  if (disc < 0.0) return kMiss;
  float s = sqrt(disc);
  float t = -b - s > kRayTMin ? -b - s : -b + s;
  if (t <= kRayTMin || t >= tMax) return kMiss;
  vec3 n = oc + t * dir;
  return Candidate(t, n, n, vec4(0.0), vec2(0.0), vec4(0.0), vec4(1.0));
}

// The cube [-1, 1]^3 by slabs; from inside, the exit face.
Candidate hitBox(vec3 o, vec3 d, float tMax) {
  vec3 inv = 1.0 / d;
  vec3 t0 = (-1.0 - o) * inv, t1 = (1.0 - o) * inv;
  vec3 lo = min(t0, t1), hi = max(t0, t1);
  float tNear = max(max(lo.x, lo.y), lo.z), tFar = min(min(hi.x, hi.y), hi.z);
  if (tNear > tFar) return kMiss;
  float t = tNear > kRayTMin ? tNear : tFar;
  if (t <= kRayTMin || t >= tMax) return kMiss;
  // The face is the axis on which the hit point is farthest out.
  vec3 p = o + t * d, a = abs(p);
  vec3 n = a.x >= a.y && a.x >= a.z ? vec3(sign(p.x), 0.0, 0.0)
         : a.y >= a.z               ? vec3(0.0, sign(p.y), 0.0)
                                    : vec3(0.0, 0.0, sign(p.z));
  return Candidate(t, n, n, vec4(0.0), vec2(0.0), vec4(0.0), vec4(1.0));
}

// The square [-1, 1]^2 in y = 0.
Candidate hitPlane(vec3 o, vec3 d, float tMax) {
  if (d.y == 0.0) return kMiss;
  float t = -o.y / d.y;
  vec3 p = o + t * d;
  if (t <= kRayTMin || t >= tMax || abs(p.x) > 1.0 || abs(p.z) > 1.0) return kMiss;
  return Candidate(t, vec3(0.0, 1.0, 0.0), vec3(0.0, 1.0, 0.0), vec4(0.0), vec2(0.0), vec4(0.0), vec4(1.0));
}

// Entry distance into a BVH node's box within (kRayTMin, tMax), else kNoHit (as bvh.cpp).
float nodeEntry(GpuBvhNode n, vec3 o, vec3 inv, float tMax) {
  vec3 t0 = (n.boundsMin.xyz - o) * inv, t1 = (n.boundsMax.xyz - o) * inv;
  vec3 lo = min(t0, t1), hi = max(t0, t1);
  float tNear = max(max(lo.x, lo.y), max(lo.z, kRayTMin));
  float tFar = min(min(hi.x, hi.y), min(hi.z, tMax));
  return tNear <= tFar ? tNear : kNoHit;
}

vec3 meshVertex(uint firstVertex, uint index) { return vertices[firstVertex + index].position.xyz; }

// Möller–Trumbore (as bvh.cpp's intersectTriangle); keeps the hit in t / uv when nearer than t.
bool hitTriangle(vec3 o, vec3 d, uvec4 geometry, uint triangle, inout float t, inout vec2 uv) {
  uvec4 v = triangles[geometry.y + triangle].v;
  vec3 a = meshVertex(geometry.z, v.x);
  vec3 e1 = meshVertex(geometry.z, v.y) - a, e2 = meshVertex(geometry.z, v.z) - a;
  vec3 p = cross(d, e2);
  float det = dot(e1, p);
  if (det == 0.0) return false;
  float inv = 1.0 / det;
  vec3 s = o - a;
  float u = dot(s, p) * inv;
  if (u < 0.0 || u > 1.0) return false;
  vec3 q = cross(s, e1);
  float w = dot(d, q) * inv;
  if (w < 0.0 || u + w > 1.0) return false;
  float th = dot(e2, q) * inv;
  if (!(th > kRayTMin && th < t)) return false;
  t = th;
  uv = vec2(u, w);
  return true;
}

// The mesh's interpolated vertex normal and face normal at barycentrics uv.
Candidate meshCandidate(uvec4 geometry, uint triangle, float t, vec2 uv) {
  uvec4 v = triangles[geometry.y + triangle].v;
  GpuVertex a = vertices[geometry.z + v.x], b = vertices[geometry.z + v.y], c = vertices[geometry.z + v.z];
  vec3 n = (1.0 - uv.x - uv.y) * a.normal.xyz + uv.x * b.normal.xyz + uv.y * c.normal.xyz;
  vec3 g = cross(b.position.xyz - a.position.xyz, c.position.xyz - a.position.xyz);
  vec4 tc = vec4(0.0), tangent = vec4(0.0), color = vec4(1.0);
  vec2 perUnit = vec2(0.0);
  if (kTextured) {
    tc = (1.0 - uv.x - uv.y) * a.uv + uv.x * b.uv + uv.y * c.uv;
    tangent = vec4((1.0 - uv.x - uv.y) * a.tangent.xyz + uv.x * b.tangent.xyz + uv.y * c.tangent.xyz, a.tangent.w);
    color = (1.0 - uv.x - uv.y) * a.color + uv.x * b.color + uv.y * c.color;
    // Ray cones (Akenine-Moller et al. 2019): the triangle's texture-space over its surface area.
    vec4 e1 = b.uv - a.uv, e2 = c.uv - a.uv;
    vec2 uvArea = abs(vec2(e1.x * e2.y - e1.y * e2.x, e1.z * e2.w - e1.w * e2.z));
    perUnit = sqrt(uvArea / max(length(g), 1e-30));
  }
  return Candidate(t, n, g, tc, perUnit, tangent, color);
}

// Stack traversal, nearer child first; the farther one is pushed with its entry distance and
// skipped when popped behind the best hit. Node and triangle indices are relative to the mesh's.
Candidate hitMesh(vec3 o, vec3 d, uvec4 geometry, float tMax) {
  vec3 inv = 1.0 / d;
  float best = tMax;
  if (nodeEntry(bvhNodes[geometry.x], o, inv, best) >= kNoHit) return kMiss;
  uint stack[PRISM_BVH_STACK];
  float stackT[PRISM_BVH_STACK];
  uint sp = 0u, node = 0u, bestTriangle = 0xffffffffu;
  vec2 bestUV = vec2(0.0);
  while (true) {
    GpuBvhNode n = bvhNodes[geometry.x + node];
    if (n.info.y != 0u) {
      for (uint k = 0u; k < n.info.y; ++k)
        if (hitTriangle(o, d, geometry, n.info.x + k, best, bestUV)) bestTriangle = n.info.x + k;
    } else {
      uint left = n.info.x;
      float tl = nodeEntry(bvhNodes[geometry.x + left], o, inv, best);
      float tr = nodeEntry(bvhNodes[geometry.x + left + 1u], o, inv, best);
      bool leftFirst = tl <= tr;
      float tFar = leftFirst ? tr : tl;
      if (tFar < kNoHit) {
        stack[sp] = leftFirst ? left + 1u : left;
        stackT[sp] = tFar;
        ++sp;
      }
      if (min(tl, tr) < kNoHit) {
        node = leftFirst ? left : left + 1u;
        continue;
      }
    }
    while (sp > 0u && stackT[sp - 1u] >= best) --sp;
    if (sp == 0u) break;
    node = stack[--sp];
  }
  return bestTriangle == 0xffffffffu ? kMiss : meshCandidate(geometry, bestTriangle, best, bestUV);
}

// Object i's nearest hit along origin + t * dir (world, dir unit) before tMax, in the space it was
// found in; `d` is the ray direction in that space (for the front-face test).
Candidate hitObject(uint i, vec3 origin, vec3 dir, float tMax, out vec3 d) {
  uvec4 info = objects[i].info;
  d = dir;
  if (kSpheres && info.x == PRISM_OBJECT_SPHERE) return hitSphere(origin, dir, objects[i].params, tMax);
  if (kShapes == (1u << PRISM_OBJECT_SPHERE)) return kMiss;
  mat4 toObject = objects[i].objectFromWorld;
  vec3 o = (toObject * vec4(origin, 1.0)).xyz;
  d = mat3(toObject) * dir;
  if (kBoxes && info.x == PRISM_OBJECT_BOX) return hitBox(o, d, tMax);
  if (kPlanes && info.x == PRISM_OBJECT_PLANE) return hitPlane(o, d, tMax);
  if (kMeshes && info.x == PRISM_OBJECT_MESH) return hitMesh(o, d, objects[i].geometry, tMax);
  return kMiss;
}

// The world-space surface of object i at a candidate hit (normal turned to the ray's side).
SurfaceHit surfaceHit(uint i, Candidate c, vec3 origin, vec3 dir, vec3 d) {
  GpuObject o = objects[i];
  // dot(geometric, d) has the same sign in object and world space (normals go by the inverse transpose).
  bool front = dot(c.geometric, d) <= 0.0;
  vec3 n = o.info.x == PRISM_OBJECT_SPHERE ? c.normal : transpose(mat3(o.objectFromWorld)) * c.normal;
  n = normalize(n);
  // Object-space lengths to world ones: the transform's mean scale.
  float det = o.info.x == PRISM_OBJECT_SPHERE ? 1.0 : determinant(mat3(o.worldFromObject));
  float scale = pow(abs(det), 1.0 / 3.0);
  // Tangents go as vectors; a mirroring transform turns the frame's handedness.
  vec4 tangent = vec4(mat3(o.worldFromObject) * c.tangent.xyz, det < 0.0 ? -c.tangent.w : c.tangent.w);
  return SurfaceHit(origin + c.t * dir, front ? n : -n, o.info.y, i, front, c.texCoord, c.uvPerUnit / max(scale, 1e-30), tangent, c.color);
}

// The nearest hit along origin + t * dir (dir unit), t > kRayTMin; skipHero leaves out the probe's
// owner. Returns t (kNoHit when nothing is hit) and, on a hit, the surface in `hit`. Through the
// top level, stackless (depth-first order, each node's info.z past its subtree; as bvh.cpp's
// traceObjectBvh): of equal distances the lowest object index wins, as in a loop over the objects.
float traceScene(vec3 origin, vec3 dir, bool skipHero, out SurfaceHit hit) {
  hit = SurfaceHit(vec3(0.0), vec3(0.0, 1.0, 0.0), 0u, 0u, true, vec4(0.0), vec2(0.0), vec4(0.0), vec4(1.0));
  Candidate best = kMiss;
  uint bestObject = 0xffffffffu;
  vec3 bestD = dir;
  const vec3 inv = 1.0 / dir;
  // A small scene is one leaf of every object in order (kTopLevel).
  const bool walk = kTopLevel;
  const uint end = frame.counts.x == 0u ? 0u : walk ? tlasNodes[0].info.z : 1u;
  for (uint node = 0u; node < end;) {
    uint first = 0u, count = frame.counts.x;
    if (walk) {
      GpuBvhNode n = tlasNodes[node];
      if (nodeEntry(n, origin, inv, best.t) >= kNoHit) {
        node = n.info.z;  // past its subtree
        continue;
      }
      first = n.info.x;
      count = n.info.y;
    }
    for (uint k = 0u; k < count; ++k) {
      const uint i = walk ? tlasObjects[first + k] : k;
      if (skipHero && objects[i].info.z != 0u) continue;
      const bool earlier = i < bestObject;  // then a hit at the same distance wins
      vec3 d;
      Candidate c = hitObject(i, origin, dir, earlier ? uintBitsToFloat(floatBitsToUint(best.t) + 1u) : best.t, d);
      if (c.t < best.t || (earlier && c.t == best.t && c.t < kNoHit)) {
        best = c;
        bestObject = i;
        bestD = d;
      }
    }
    ++node;  // its first child, or (a leaf) what follows it
  }
  if (best.t < kNoHit) hit = surfaceHit(bestObject, best, origin, dir, bestD);
  return best.t;
}

// The nearest hit of object i alone (a ray inside a transparent object finding its way out).
float traceObject(uint i, vec3 origin, vec3 dir, out SurfaceHit hit) {
  hit = SurfaceHit(vec3(0.0), vec3(0.0, 1.0, 0.0), 0u, i, true, vec4(0.0), vec2(0.0), vec4(0.0), vec4(1.0));
  vec3 d;
  Candidate c = hitObject(i, origin, dir, kNoHit, d);
  if (c.t < kNoHit) hit = surfaceHit(i, c, origin, dir, d);
  return c.t;
}

#endif
