#ifndef PRISM_PROBE_RENDER_GLSL
#define PRISM_PROBE_RENDER_GLSL
// Renders the probe: one invocation per texel of the cube's level 0, all six faces in one
// dispatch (z = face). Rays start at the probe position; the hero is left out of its own probe.
// RGBA32F: a 69 000 sun survives unclamped (fp16 stops at 65 504), and so does the distance.
// The body of probe_render.comp and of probe_render_uniform.comp (the objects read as a uniform
// block, trace.glsl: PRISM_UNIFORM_OBJECTS).
#include "shared.h"
// What runs (PRISM_PROBE_*, ProbePass::Phases). llvmpipe runs all of a shader's code for every
// SIMD block of lanes, whatever the lanes take: a block of texels whose rays all miss paid for the
// shading of a hit (direct light and its shadow ray, SH, the environment) as much as one that hit
// (docs/BENCHMARKS.md). So the rays go first alone, the misses are written there, and only the rows
// with a hit are shaded, in a second dispatch: the same rows of texels in the same lanes, so the
// same values.
// (Declared before the scene: trace.glsl's traceAlong reads it.)
layout(constant_id = 0) const uint kProbePhase = PRISM_PROBE_ONE_PASS;
#define PRISM_PROBE_TILES 1  // (trace.glsl: its rays test their tile's objects, with constant 11)
#include "scene.glsl"

layout(local_size_x = PRISM_PROBE_GROUP, local_size_y = PRISM_PROBE_GROUP, local_size_z = 1) in;
layout(binding = PRISM_BIND_TARGET, rgba32f) uniform image2DArray probeOut;  // (read by PRISM_PROBE_CLASSIFY)
layout(push_constant) uniform PushBlock { ProbePush pc; };

// The rows with a hit, written by PRISM_PROBE_TRACE, read by PRISM_PROBE_SHADE_ROWS: the head is
// the second dispatch's VkDispatchIndirectCommand (x: its groups, PRISM_PROBE_GROUP rows each),
// then the count of rows; `rows` holds first the list, each row its group's x and y (11 bits each),
// face (3) and row (3), then a flag per row of the cube (zeroed before: the first hit of a row lists it).
layout(std430, binding = PRISM_BIND_PROBE_ROWS) buffer ProbeRowBlock {
  uint groupsX, groupsY, groupsZ, rowCount;
  uint rows[];
} hitRows;

// What moved in the probe's view since its last render (ProbePass::recordRender; read where
// pc.changes is a count): a texel whose ray and shadow rays meet none of these spheres keeps what
// it holds, which is what rendering it again would give: nothing it depends on has moved.
layout(std140, binding = PRISM_BIND_PROBE_CHANGES) uniform ProbeChangeBlock { ProbeChanges changed; };

// Whether the segment o + t d (d unit), 0 <= t <= tMax, meets sphere s (xyz centre, w radius).
bool segmentMeetsSphere(vec3 o, vec3 d, float tMax, vec4 s) {
  const vec3 oc = s.xyz - o;
  const float tc = dot(oc, d);
  const float miss = dot(oc, oc) - tc * tc - s.w * s.w;  // the closest approach's squared distance past the radius
  if (miss > 0.0) return false;
  const float h = sqrt(-miss);
  return tc + h >= 0.0 && tc - h <= tMax;
}

// Whether a texel may show something else than at the last render, from what it holds: its ray
// from the probe along dir met its first surface at distance `before` then (the alpha channel;
// PRISM_MISS_DISTANCE: none). Where the ray up to there meets no sphere of what moved, that
// surface is still the first (it did not move: its bounds then held the hit), at the same
// distance, and nothing moved in front of it; where besides no shadow ray from the hit to a light
// meets one, nothing the texel's shading reads has changed. With coverage (a ray may go on through
// what it meets, and its later hits cast shadow rays of their own) every texel may. (A hit at
// 1e30 or farther would read as none: ProbeHistory renders everything where bounds reach 1e29.)
bool texelMayHaveChanged(vec3 origin, vec3 dir, float before) {
  if (pc.changes == PRISM_PROBE_ALL_CHANGED || kCoverage) return true;
  const bool hit = before < PRISM_MISS_DISTANCE;
  const vec3 p = origin + before * dir;
  for (uint k = 0u; k < pc.changes; ++k) {
    const vec4 s = changed.spheres[k];
    if (segmentMeetsSphere(origin, dir, hit ? before : kNoHit, s)) return true;
    if (!hit || !kShadows) continue;
    for (uint i = 0u; i < lightCount(); ++i) {
      const vec4 light = lights[i].position;
      if (uint(light.w) == PRISM_LIGHT_DIRECTIONAL) {
        if (segmentMeetsSphere(p, -normalize(light.xyz), kNoHit, s)) return true;
      } else {
        const vec3 d = light.xyz - p;
        const float far = length(d);
        if (far > 0.0 && segmentMeetsSphere(p, d / far, far, s)) return true;
      }
    }
  }
  return false;
}

// The texel's radiance and hit distance, stored.
void renderTexel(uvec2 texel, uint face, uint n) {
  gProbeTile = probeTileOf(texel, face, n);
  vec3 dir = normalize(cubeDirection(face, (vec2(texel) + 0.5) / float(n)));
  // The texel's ray cone: 2 / n face-plane units wide at distance 1.
  float distance;
  vec3 radiance = radianceAlong(frame.probe.xyz, dir, true, 2.0 / float(n), environmentLod(float(n)), distance);
  // alpha carries the hit distance (for local correction); misses store PRISM_MISS_DISTANCE.
  imageStore(probeOut, ivec3(texel, face), vec4(finiteRadiance(radiance), min(distance, PRISM_MISS_DISTANCE)));
}

// Lists this invocation's row of its group's texels (face `face`) for PRISM_PROBE_SHADE_ROWS, once.
void listRow(uint face, uint n) {
  const uvec3 groups = uvec3((n + PRISM_PROBE_GROUP - 1u) / PRISM_PROBE_GROUP, (n + PRISM_PROBE_GROUP - 1u) / PRISM_PROBE_GROUP, 6u);
  const uint rowsInCube = groups.x * groups.y * groups.z * PRISM_PROBE_GROUP;
  const uint row = ((face * groups.y + gl_WorkGroupID.y) * groups.x + gl_WorkGroupID.x) * PRISM_PROBE_GROUP + gl_LocalInvocationID.y;
  if (atomicOr(hitRows.rows[rowsInCube + row], 1u) == 0u) {
    const uint k = atomicAdd(hitRows.rowCount, 1u);
    if (k % PRISM_PROBE_GROUP == 0u) atomicAdd(hitRows.groupsX, 1u);
    hitRows.rows[k] = gl_WorkGroupID.x | gl_WorkGroupID.y << 11 | face << 22 | gl_LocalInvocationID.y << 25;
  }
}

void main() {
  uint n = pc.faceSize;
  if (kProbePhase == PRISM_PROBE_SHADE_ROWS) {
    // Row `k` of the list, a lane a texel of it (the group's y is the row within the dispatch's group).
    const uint k = gl_WorkGroupID.x * PRISM_PROBE_GROUP + gl_LocalInvocationID.y;
    if (k >= hitRows.rowCount) return;
    const uint r = hitRows.rows[k];
    const uvec2 texel = uvec2(r & 2047u, (r >> 11) & 2047u) * PRISM_PROBE_GROUP + uvec2(gl_LocalInvocationID.x, r >> 25);
    if (texel.x < n && texel.y < n) renderTexel(texel, (r >> 22) & 7u, n);
    return;
  }
  uvec2 texel = gl_GlobalInvocationID.xy;
  uint face = pc.firstFace + gl_GlobalInvocationID.z;
  const bool inside = texel.x < n && texel.y < n && gl_GlobalInvocationID.z < pc.faceCount;
  if (kProbePhase == PRISM_PROBE_ONE_PASS) {
    if (inside) renderTexel(texel, face, n);
    return;
  }
  if (!inside) return;
  vec3 dir = normalize(cubeDirection(face, (vec2(texel) + 0.5) / float(n)));
  if (kProbePhase == PRISM_PROBE_CLASSIFY) {
    // A whole render where only some things moved: the rows with a texel that may show them are
    // listed, and rendered whole by PRISM_PROBE_SHADE_ROWS; every other texel keeps what it holds.
    if (texelMayHaveChanged(frame.probe.xyz, dir, imageLoad(probeOut, ivec3(texel, face)).a)) listRow(face, n);
    return;
  }
  // PRISM_PROBE_TRACE: the ray alone; a miss is what radianceAlong gives it, the environment.
  uint object;
  const RayHit hit = kProbeTiles ? nearestInTile(probeTileOf(texel, face, n), frame.probe.xyz, dir, object)
                                 : nearestHit(frame.probe.xyz, dir, true, object);
  if (hit.t >= kNoHit) {
    imageStore(probeOut, ivec3(texel, face), vec4(finiteRadiance(environment(dir, environmentLod(float(n)))), PRISM_MISS_DISTANCE));
    return;
  }
  listRow(face, n);
}

#endif
