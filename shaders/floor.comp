#version 460
#extension GL_GOOGLE_include_directive : require
// The device's floors (tools/floor_bench): one invocation a texel of a cube (faces as layers),
// doing the least of one kind of work a pass does (PRISM_FLOOR_*, specialization constant 0) and
// storing the result, so that none of it is optimized away.
#include "shared.h"
#include "cube_map.h"

layout(local_size_x = PRISM_FLOOR_GROUP, local_size_y = PRISM_FLOOR_GROUP, local_size_z = 1) in;
layout(constant_id = 0) const uint kWork = PRISM_FLOOR_STORE;
layout(binding = PRISM_BIND_TARGET, rgba16f) uniform writeonly image2DArray target;
layout(binding = PRISM_BIND_ENV) uniform samplerCube source;
layout(std430, binding = PRISM_BIND_OBJECTS) readonly buffer SphereBlock { vec4 spheres[]; };  // xyz centre, w radius
layout(push_constant) uniform PushBlock { FloorPush pc; };

void main() {
  const uvec3 id = gl_GlobalInvocationID;
  if (id.x >= pc.size || id.y >= pc.size) return;
  vec4 v = vec4(1.0);
  if (kWork != PRISM_FLOOR_STORE) {
    const vec3 d = normalize(cubeDirection(id.z, (vec2(id.xy) + 0.5) / float(pc.size)));
    if (kWork == PRISM_FLOOR_SAMPLE) {
      v = textureLod(source, d, pc.lod);
    } else {
      float best = 3.0e38;
      for (uint k = 0u; k < pc.spheres; ++k) {  // as trace.glsl's hitSphere, from the origin
        const vec4 s = spheres[k];
        const float b = -dot(s.xyz, d), disc = b * b - (dot(s.xyz, s.xyz) - s.w * s.w);
        if (disc < 0.0) continue;
        const float r = sqrt(disc), t = -b - r > 0.0 ? -b - r : -b + r;
        if (t > 0.0 && t < best) best = t;
      }
      v = vec4(best);
    }
  }
  imageStore(target, ivec3(id), v);
}
