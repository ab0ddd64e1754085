// Ray intersection with the scene's objects (layouts in shared.h): analytic spheres (world space),
// boxes and planes (object space), and triangle meshes through their BVHs (object space,
// Möller–Trumbore). Rays are taken into object space by GpuObject.objectFromWorld without
// renormalizing the direction, so every t is a world distance along the unit world ray.
// Needs `frame` (FrameUniforms) declared before it is included, as scene.glsl does.
#ifndef PRISM_TRACE_GLSL
#define PRISM_TRACE_GLSL

#include "shared.h"

// The objects: a storage buffer, or, where the includer defines PRISM_UNIFORM_OBJECTS (the shading
// pass's fragment shaders and the probe render, for scenes whose objects fit the device's
// maxUniformBufferRange: objectsFitUniformBlock), the same buffer as a uniform block of exactly the
// scene's count (specialization constant 8): llvmpipe loads a storage buffer lane by lane where
// lanes may be inactive, and a uniform block's element at an index all lanes share once for all
// (measured: docs/BENCHMARKS.md).
#ifdef PRISM_UNIFORM_OBJECTS
layout(constant_id = 8) const uint kObjectCount = 1u;
layout(std140, binding = PRISM_BIND_OBJECTS) uniform ObjectBlock { GpuObject objects[kObjectCount]; };
#else
layout(std430, binding = PRISM_BIND_OBJECTS) readonly buffer ObjectBlock { GpuObject objects[]; };
#endif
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

// A hit as the walks keep it: its distance (kNoHit: none) and, on a mesh, the triangle and its
// barycentrics. The surface (normals, texture coordinates) is made once, for the nearest hit
// (candidateAt): keeping a whole Candidate per object tested costs llvmpipe a select per field.
struct RayHit {
  float t;
  uint triangle;
  vec2 uv;
};

const RayHit kNoRayHit = RayHit(kNoHit, 0u, vec2(0.0));

// World-space sphere (xyz center, w radius); dir is unit. The near root unless it is behind. A
// ray leaving from the surface (within rounding: 1e-4 of r^2) outwards meets nothing: without this
// its origin, rounded to just inside, found a root just past kRayTMin where the ray grazes the
// sphere (a shadow ray at the terminator shadowed its own sphere).
float hitSphere(vec3 origin, vec3 dir, vec4 sphere, float tMax) {
  vec3 oc = origin - sphere.xyz;
  float b = dot(oc, dir);
  float c = dot(oc, oc) - sphere.w * sphere.w;
  if (b >= 0.0 && c >= -1e-4 * sphere.w * sphere.w) return kNoHit;
  float disc = b * b - c;
  if (disc < 0.0) return kNoHit;
  float s = sqrt(disc);
  float t = -b - s > kRayTMin ? -b - s : -b + s;
  return t <= kRayTMin || t >= tMax ? kNoHit : t;
}

// The cube [-1, 1]^3 by slabs; from inside, the exit face.
float hitBox(vec3 o, vec3 d, float tMax) {
  vec3 inv = 1.0 / d;
  vec3 t0 = (-1.0 - o) * inv, t1 = (1.0 - o) * inv;
  vec3 lo = min(t0, t1), hi = max(t0, t1);
  float tNear = max(max(lo.x, lo.y), lo.z), tFar = min(min(hi.x, hi.y), hi.z);
  if (tNear > tFar) return kNoHit;
  float t = tNear > kRayTMin ? tNear : tFar;
  return t <= kRayTMin || t >= tMax ? kNoHit : t;
}

// The box's face at p (object space): the axis on which the point is farthest out.
vec3 boxNormal(vec3 p) {
  vec3 a = abs(p);
  return a.x >= a.y && a.x >= a.z ? vec3(sign(p.x), 0.0, 0.0)
       : a.y >= a.z               ? vec3(0.0, sign(p.y), 0.0)
                                  : vec3(0.0, 0.0, sign(p.z));
}

// The square [-1, 1]^2 in y = 0.
float hitPlane(vec3 o, vec3 d, float tMax) {
  if (d.y == 0.0) return kNoHit;
  float t = -o.y / d.y;
  vec3 p = o + t * d;
  return t <= kRayTMin || t >= tMax || abs(p.x) > 1.0 || abs(p.z) > 1.0 ? kNoHit : t;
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
RayHit hitMesh(vec3 o, vec3 d, uvec4 geometry, float tMax) {
  vec3 inv = 1.0 / d;
  float best = tMax;
  if (nodeEntry(bvhNodes[geometry.x], o, inv, best) >= kNoHit) return kNoRayHit;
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
  return bestTriangle == 0xffffffffu ? kNoRayHit : RayHit(best, bestTriangle, bestUV);
}

// The world ray origin + t * dir in object i's space (t stays a world distance: d is not renormalized).
void toObjectSpace(uint i, vec3 origin, vec3 dir, out vec3 o, out vec3 d) {
  mat4 toObject = objects[i].objectFromWorld;
  o = (toObject * vec4(origin, 1.0)).xyz;
  d = mat3(toObject) * dir;
}

// Object i's nearest hit along origin + t * dir (world, dir unit) before tMax, as a shape of
// `type` (its own; where the caller passes a constant, the other shapes' code folds away).
RayHit hitShape(uint i, uint type, vec3 origin, vec3 dir, float tMax) {
  if (kSpheres && type == PRISM_OBJECT_SPHERE) return RayHit(hitSphere(origin, dir, objects[i].params, tMax), 0u, vec2(0.0));
  if (kShapes == (1u << PRISM_OBJECT_SPHERE)) return kNoRayHit;
  vec3 o, d;
  toObjectSpace(i, origin, dir, o, d);
  if (kBoxes && type == PRISM_OBJECT_BOX) return RayHit(hitBox(o, d, tMax), 0u, vec2(0.0));
  if (kPlanes && type == PRISM_OBJECT_PLANE) return RayHit(hitPlane(o, d, tMax), 0u, vec2(0.0));
  if (kMeshes && type == PRISM_OBJECT_MESH) return hitMesh(o, d, objects[i].geometry, tMax);
  return kNoRayHit;
}

RayHit hitObject(uint i, vec3 origin, vec3 dir, float tMax) { return hitShape(i, objects[i].info.x, origin, dir, tMax); }

// Object i's surface at its hit h (h.t < kNoHit), in the space it was found in; `d` is the ray
// direction in that space (for the front-face test).
Candidate candidateAt(uint i, vec3 origin, vec3 dir, RayHit h, out vec3 d) {
  uint type = objects[i].info.x;
  d = dir;
  if (type == PRISM_OBJECT_SPHERE) {
    vec3 n = (origin - objects[i].params.xyz) + h.t * dir;
    return Candidate(h.t, n, n, vec4(0.0), vec2(0.0), vec4(0.0), vec4(1.0));
  }
  vec3 o;
  toObjectSpace(i, origin, dir, o, d);
  if (kMeshes && type == PRISM_OBJECT_MESH) return meshCandidate(objects[i].geometry, h.triangle, h.t, h.uv);
  vec3 n = type == PRISM_OBJECT_BOX ? boxNormal(o + h.t * d) : vec3(0.0, 1.0, 0.0);
  return Candidate(h.t, n, n, vec4(0.0), vec2(0.0), vec4(0.0), vec4(1.0));
}

// The world-space surface of object i at a candidate hit (normal turned to the ray's side). Only
// what the hit needs is read of the object (a divergent index: every field is a gather), the
// texture frame only where a material samples a texture (kTextured).
SurfaceHit surfaceHit(uint i, Candidate c, vec3 origin, vec3 dir, vec3 d) {
  const uvec4 info = objects[i].info;
  const bool sphere = info.x == PRISM_OBJECT_SPHERE;
  // dot(geometric, d) has the same sign in object and world space (normals go by the inverse transpose).
  bool front = dot(c.geometric, d) <= 0.0;
  vec3 n = normalize(sphere ? c.normal : transpose(mat3(objects[i].objectFromWorld)) * c.normal);
  vec2 uvPerWorld = vec2(0.0);
  vec4 tangent = vec4(0.0);
  if (kTextured && !sphere) {
    mat3 toWorld = mat3(objects[i].worldFromObject);
    // Object-space lengths to world ones: the transform's mean scale.
    float det = determinant(toWorld);
    uvPerWorld = c.uvPerUnit / max(pow(abs(det), 1.0 / 3.0), 1e-30);
    // Tangents go as vectors; a mirroring transform turns the frame's handedness.
    tangent = vec4(toWorld * c.tangent.xyz, det < 0.0 ? -c.tangent.w : c.tangent.w);
  }
  return SurfaceHit(origin + c.t * dir, front ? n : -n, info.y, i, front, c.texCoord, uvPerWorld, tangent, c.color);
}

// Keeps object i's hit c when it is nearer than best, or as near and i is lower (the tie rule).
void keepNearer(uint i, RayHit c, inout RayHit best, inout uint bestObject) {
  if (c.t < best.t || (i < bestObject && c.t == best.t && c.t < kNoHit)) {
    best = c;
    bestObject = i;
  }
}

// The farthest distance object i may be hit at to win against best: at best's own distance when
// i is lower (of equal distances the lowest object index wins, as in a loop over the objects).
float tMaxFor(uint i, RayHit best, uint bestObject) {
  return i < bestObject ? uintBitsToFloat(floatBitsToUint(best.t) + 1u) : best.t;
}

// The objects of shape `type` (a constant) listed from `first` to `end` in the index list, each
// tested with that shape's code alone. Meshes are tested as hitObject does, by their type read at
// run time: with hitMesh inlined for a constant shape, llvmpipe's shading pass of a scene with
// meshes and shadow rays went 5 -> 340 ms.
void nearestOfShape(uint type, uint first, uint end, vec3 origin, vec3 dir, bool skipHero, inout RayHit best, inout uint bestObject) {
  for (uint k = first; k < end; ++k) {
    const uint i = tlasObjects[k];
    if (skipHero && objects[i].info.z != 0u) continue;
    const uint shape = type == PRISM_OBJECT_MESH ? objects[i].info.x : type;
    keepNearer(i, hitShape(i, shape, origin, dir, tMaxFor(i, best, bestObject)), best, bestObject);
  }
}

// The nearest hit along origin + t * dir (dir unit), t > kRayTMin; skipHero leaves out the probe's
// owner: its distance (kNoHit when nothing is hit) and object. With the top level, stackless (depth-first order, each node's info.z past its subtree; as bvh.cpp's
// traceObjectBvh). Without it, a loop a shape over the objects listed by shape
// (frame.shapeEnds): llvmpipe runs every branch of a loop's body whatever the lanes take, so a
// loop over all objects would pay each object the tests of every shape. Either way of equal
// distances the lowest object index wins.
RayHit nearestHit(vec3 origin, vec3 dir, bool skipHero, out uint bestObject) {
  RayHit best = kNoRayHit;
  bestObject = 0xffffffffu;
  if (kTopLevel) {
    const vec3 inv = 1.0 / dir;
    const uint end = frame.counts.x == 0u ? 0u : tlasNodes[0].info.z;
    for (uint node = 0u; node < end;) {
      GpuBvhNode n = tlasNodes[node];
      if (nodeEntry(n, origin, inv, best.t) >= kNoHit) {
        node = n.info.z;  // past its subtree
        continue;
      }
      for (uint k = 0u; k < n.info.y; ++k) {
        const uint i = tlasObjects[n.info.x + k];
        if (skipHero && objects[i].info.z != 0u) continue;
        keepNearer(i, hitObject(i, origin, dir, tMaxFor(i, best, bestObject)), best, bestObject);
      }
      ++node;  // its first child, or (a leaf) what follows it
    }
  } else {
    const uvec4 ends = frame.shapeEnds;
    if (kSpheres) nearestOfShape(PRISM_OBJECT_SPHERE, 0u, ends.x, origin, dir, skipHero, best, bestObject);
    if (kBoxes) nearestOfShape(PRISM_OBJECT_BOX, ends.x, ends.y, origin, dir, skipHero, best, bestObject);
    if (kPlanes) nearestOfShape(PRISM_OBJECT_PLANE, ends.y, ends.z, origin, dir, skipHero, best, bestObject);
    if (kMeshes) nearestOfShape(PRISM_OBJECT_MESH, ends.z, ends.w, origin, dir, skipHero, best, bestObject);
  }
  return best;
}

// A function NAME that tests the objects of shape `type` (a constant) listed in BLOCK (a buffer of
// words: the list of objects by shape, then bits, a bit an entry of it; the probe's tiles, the
// shadow grids), the list's entries first .. end - 1 whose bits are set in the bits at
// words[bitsAt], each with that shape's code alone (meshes as nearestOfShape). skipHero leaves out
// the probe's owner.
#define PRISM_NEAREST_OF_LISTED(NAME, BLOCK)                                                                              \
  void NAME(uint type, uint first, uint end, uint bitsAt, vec3 origin, vec3 dir, bool skipHero, inout RayHit best,         \
            inout uint bestObject) {                                                                                      \
    for (uint w = first / 32u; w * 32u < end; ++w) {                                                                      \
      const uint lo = max(first, w * 32u) - w * 32u, hi = min(end - w * 32u, 32u); /* (this word's share of the range) */ \
      uint bits = BLOCK.words[bitsAt + w] & (hi == 32u ? 0xffffffffu : (1u << hi) - 1u) & ~((1u << lo) - 1u);            \
      while (bits != 0u) {                                                                                                \
        const uint i = BLOCK.words[w * 32u + uint(findLSB(bits))];                                                        \
        bits &= bits - 1u;                                                                                                \
        if (skipHero && objects[i].info.z != 0u) continue;                                                                \
        const uint shape = type == PRISM_OBJECT_MESH ? objects[i].info.x : type;                                          \
        keepNearer(i, hitShape(i, shape, origin, dir, tMaxFor(i, best, bestObject)), best, bestObject);                   \
      }                                                                                                                   \
    }                                                                                                                     \
  }

// The nearest hit of the objects listed by NAME's list (the four shapes' ends `ends`) whose bits
// start at bitsAt.
#define PRISM_NEAREST_LISTED(NAME, ends, bitsAt, origin, dir, skipHero, best, bestObject)          \
  if (kSpheres) NAME(PRISM_OBJECT_SPHERE, 0u, ends.x, bitsAt, origin, dir, skipHero, best, bestObject); \
  if (kBoxes) NAME(PRISM_OBJECT_BOX, ends.x, ends.y, bitsAt, origin, dir, skipHero, best, bestObject);  \
  if (kPlanes) NAME(PRISM_OBJECT_PLANE, ends.y, ends.z, bitsAt, origin, dir, skipHero, best, bestObject); \
  if (kMeshes) NAME(PRISM_OBJECT_MESH, ends.z, ends.w, bitsAt, origin, dir, skipHero, best, bestObject)

// The directional lights' shadow grids (shared.h, PRISM_BIND_SHADOW_GRIDS; engine/passes/
// shadow_grids.h): specialization constant 13, where the rays walk the top level. The lists are
// conservative, so a shadow ray's nearest hit is nearestHit's.
layout(constant_id = 13) const uint kShadowGridsOn = 0u;
const bool kShadowGrids = kShadowGridsOn != 0u;
layout(std430, binding = PRISM_BIND_SHADOW_GRIDS) readonly buffer ShadowGridBlock {
  uvec4 shapeEnds;  // each shape's end in the list
  uint words[];     // the list (every object by shape), the lights' heads, the grids' cells
} shadowGrids;

PRISM_NEAREST_OF_LISTED(nearestOfShapeInCell, shadowGrids)

// Where the bits of the cell start that p projects to on light `light`'s grid (its shadow ray, and
// every point farther along it, lie in that cell); off the grid, of the cell after the grid's (what
// has no finite bounds: usually nothing). The light has a grid (it is directional).
uint shadowCellOf(uint light, vec3 p) {
  const uint head = shadowGrids.shapeEnds.w + light * PRISM_SHADOW_GRID_HEAD;
  const vec4 u = uintBitsToFloat(uvec4(shadowGrids.words[head], shadowGrids.words[head + 1u], shadowGrids.words[head + 2u], shadowGrids.words[head + 3u]));
  const vec4 v = uintBitsToFloat(uvec4(shadowGrids.words[head + 4u], shadowGrids.words[head + 5u], shadowGrids.words[head + 6u], shadowGrids.words[head + 7u]));
  const float scale = uintBitsToFloat(shadowGrids.words[head + 8u]);
  const vec2 q = vec2(dot(p, u.xyz) - u.w, dot(p, v.xyz) - v.w) * scale;
  const bool on = q.x >= 0.0 && q.y >= 0.0 && q.x < float(PRISM_SHADOW_GRID) && q.y < float(PRISM_SHADOW_GRID);
  const uvec2 c = on ? uvec2(q) : uvec2(0u);
  const uint cell = on ? c.y * PRISM_SHADOW_GRID + c.x : PRISM_SHADOW_GRID * PRISM_SHADOW_GRID;
  return shadowGrids.words[head + 10u] + cell * ((shadowGrids.shapeEnds.w + 31u) / 32u);
}

// nearestHit for a shadow ray whose cell's bits start at `cell` (shadowCellOf).
RayHit nearestInShadowCell(uint cell, vec3 origin, vec3 dir, bool skipHero, out uint bestObject) {
  RayHit best = kNoRayHit;
  bestObject = 0xffffffffu;
  const uvec4 ends = shadowGrids.shapeEnds;
  PRISM_NEAREST_LISTED(nearestOfShapeInCell, ends, cell, origin, dir, skipHero, best, bestObject);
  return best;
}

#ifdef PRISM_PROBE_TILES
// The probe render's tiles (shared.h, PRISM_BIND_PROBE_TILES; engine/passes/probe_tiles.h): a ray
// from the probe tests only the objects its tile of the face lists (specialization constant 11;
// without it nearestHit's top level or lists). The lists are conservative, so the nearest hit is
// nearestHit's; the hero is never listed (the probe leaves it out). A tile is whole workgroups, so
// every lane of a group loops over the same bits: the loops end together.
layout(constant_id = 11) const uint kProbeTilesOn = 0u;
const bool kProbeTiles = kProbeTilesOn != 0u;
layout(std430, binding = PRISM_BIND_PROBE_TILES) readonly buffer ProbeTileBlock {
  uvec4 shapeEnds;  // each shape's end in the list
  uint words[];     // the list (object indices by shape), then each tile's bits, a bit an entry
} probeTiles;

// The tile of texel (x, y) of face `face` of the n² probe.
uint probeTileOf(uvec2 texel, uint face, uint n) {
  const uint side = PRISM_PROBE_TILE_SIDE(n), tiles = (n + side - 1u) / side;
  return (face * tiles + texel.y / side) * tiles + texel.x / side;
}

PRISM_NEAREST_OF_LISTED(nearestOfShapeInTile, probeTiles)

// nearestHit for a ray of tile `tile` (leaving from the probe, or from a point on such a ray
// farther along it), the hero left out.
RayHit nearestInTile(uint tile, vec3 origin, vec3 dir, out uint bestObject) {
  RayHit best = kNoRayHit;
  bestObject = 0xffffffffu;
  const uvec4 ends = probeTiles.shapeEnds;
  const uint bitsAt = ends.w + tile * ((ends.w + 31u) / 32u);
  PRISM_NEAREST_LISTED(nearestOfShapeInTile, ends, bitsAt, origin, dir, false, best, bestObject);  // (the hero is in no tile)
  return best;
}
#endif

// The distance of hit h of object i along the ray, and its surface in `hit` (where h is none, a
// placeholder whose object is `noHitObject`).
float surfaceOf(uint i, RayHit h, uint noHitObject, vec3 origin, vec3 dir, out SurfaceHit hit) {
  hit = SurfaceHit(vec3(0.0), vec3(0.0, 1.0, 0.0), 0u, noHitObject, true, vec4(0.0), vec2(0.0), vec4(0.0), vec4(1.0));
  if (h.t < kNoHit) {
    vec3 d;
    Candidate c = candidateAt(i, origin, dir, h, d);
    hit = surfaceHit(i, c, origin, dir, d);
  }
  return h.t;
}

// nearestHit's t, and on a hit its surface in `hit`.
float traceScene(vec3 origin, vec3 dir, bool skipHero, out SurfaceHit hit) {
  uint bestObject;
  const RayHit best = nearestHit(origin, dir, skipHero, bestObject);
  return surfaceOf(bestObject, best, 0u, origin, dir, hit);
}

#ifdef PRISM_PROBE_TILES
uint gProbeTile = 0u;  // the tile of the probe texel being rendered (probe_render.glsl sets it)
#endif
// traceScene for a ray along a probe texel's direction (radianceAlong's): with the probe's tiles,
// its tile's objects alone (skipHero must then be true: the hero is in no tile). But for the probe
// render's second phase where its scene is small enough for a loop a shape (no top level): that
// phase's rays are the hits' rows alone, and there the loop was faster, and the tiles' loops were
// slower than the loop in a scene without shadows (1.7x the phase; measured, docs/BENCHMARKS.md).
float traceAlong(vec3 origin, vec3 dir, bool skipHero, out SurfaceHit hit) {
#ifdef PRISM_PROBE_TILES
  if (kProbeTiles && (kTopLevel || kProbePhase != PRISM_PROBE_SHADE_ROWS)) {
    uint bestObject;
    const RayHit best = nearestInTile(gProbeTile, origin, dir, bestObject);
    return surfaceOf(bestObject, best, 0u, origin, dir, hit);
  }
#endif
  return traceScene(origin, dir, skipHero, hit);
}

#ifdef PRISM_DRAW_CASTERS
// The shading pass's shadow rays without the top level: nearestHit over the draw's casters alone
// (DrawPush.casterList, `pc` declared by shade_main.glsl), one loop a shape as there. An object left
// out is one no shadow ray of the draw can meet (ShadePass: conservative), so the nearest hit is
// nearestHit's.
void nearestOfCasters(uint type, uint first, uint end, vec3 origin, vec3 dir, bool skipHero, inout RayHit best, inout uint bestObject) {
  for (uint k = first; k < end; ++k) {
    const uint i = (pc.casterList >> (4u * k)) & 15u;
    if (skipHero && objects[i].info.z != 0u) continue;
    const uint shape = type == PRISM_OBJECT_MESH ? objects[i].info.x : type;
    keepNearer(i, hitShape(i, shape, origin, dir, tMaxFor(i, best, bestObject)), best, bestObject);
  }
}
RayHit nearestOfDrawCasters(vec3 origin, vec3 dir, bool skipHero, out uint bestObject) {
  if (kTopLevel) return nearestHit(origin, dir, skipHero, bestObject);
  RayHit best = kNoRayHit;
  bestObject = 0xffffffffu;
  const uvec4 ends = (uvec4(pc.casterEnds) >> uvec4(0u, 8u, 16u, 24u)) & 255u;
  if (kSpheres) nearestOfCasters(PRISM_OBJECT_SPHERE, 0u, ends.x, origin, dir, skipHero, best, bestObject);
  if (kBoxes) nearestOfCasters(PRISM_OBJECT_BOX, ends.x, ends.y, origin, dir, skipHero, best, bestObject);
  if (kPlanes) nearestOfCasters(PRISM_OBJECT_PLANE, ends.y, ends.z, origin, dir, skipHero, best, bestObject);
  // Meshes as traceScene finds them, all of the scene's: with their list and its end from the push
  // constants too, llvmpipe compiled the BVH walk into code that shaded the meshes demo 6x slower.
  if (kMeshes) nearestOfShape(PRISM_OBJECT_MESH, frame.shapeEnds.z, frame.shapeEnds.w, origin, dir, skipHero, best, bestObject);
  return best;
}
#endif

// The nearest hit of object i alone (a ray inside a transparent object finding its way out).
float traceObject(uint i, vec3 origin, vec3 dir, out SurfaceHit hit) {
  return surfaceOf(i, hitObject(i, origin, dir, kNoHit), i, origin, dir, hit);
}

#endif
