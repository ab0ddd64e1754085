#ifndef PRISM_PROBE_RENDER_GLSL
#define PRISM_PROBE_RENDER_GLSL
// Renders the probe: one invocation per texel of the cube's level 0, all six faces in one
// dispatch (z = face). Rays start at the probe position; the hero is left out of its own probe.
// RGBA32F: a 69 000 sun survives unclamped (fp16 stops at 65 504), and so does the distance.
// The body of probe_render.comp and of probe_render_uniform.comp (the objects read as a uniform
// block, trace.glsl: PRISM_UNIFORM_OBJECTS).
#include "scene.glsl"

layout(local_size_x = PRISM_PROBE_GROUP, local_size_y = PRISM_PROBE_GROUP, local_size_z = 1) in;
layout(binding = PRISM_BIND_TARGET, rgba32f) uniform writeonly image2DArray probeOut;
layout(push_constant) uniform PushBlock { ProbePush pc; };

void main() {
  uint n = pc.faceSize;
  uvec2 texel = gl_GlobalInvocationID.xy;
  uint face = pc.firstFace + gl_GlobalInvocationID.z;
  if (texel.x >= n || texel.y >= n || gl_GlobalInvocationID.z >= pc.faceCount) return;

  vec3 dir = normalize(cubeDirection(face, (vec2(texel) + 0.5) / float(n)));
  // The texel's ray cone: 2 / n face-plane units wide at distance 1.
  float distance;
  vec3 radiance = radianceAlong(frame.probe.xyz, dir, true, 2.0 / float(n), environmentLod(float(n)), distance);
  // alpha carries the hit distance (for local correction); misses store PRISM_MISS_DISTANCE.
  imageStore(probeOut, ivec3(texel, face), vec4(finiteRadiance(radiance), min(distance, PRISM_MISS_DISTANCE)));
}

#endif
