#version 460
#extension GL_GOOGLE_include_directive : require
// One mip of the quadrature prefilter's cells, all six faces (z = face), from the cube's mean
// radiance and its luminance moments at that mip (cube_moments.comp + MipChain): the cell's power
// (mean radiance x exact solid angle) with rho, the half-height of its light across a horizon
// (rho^2 = 3 s^2 / 2, a square's), and, in place of its moments, its luminance centroid (unit) with
// its spread s^2 = 1 - |m|^2. A dark cell has no power and its geometric centre.
#include "cube_map.h"
#include "shared.h"

layout(local_size_x = PRISM_MIP_GROUP, local_size_y = PRISM_MIP_GROUP, local_size_z = 1) in;
layout(binding = PRISM_BIND_SOURCE) uniform sampler2DArray radiance;  // the cube, every mip, as layers
layout(binding = PRISM_BIND_MOMENTS, rgba32f) uniform image2DArray cells;  // this mip: moments in, centroid and spread out
layout(binding = PRISM_BIND_TARGET, rgba32f) uniform writeonly image2DArray power;  // this mip
layout(push_constant) uniform PushBlock { MipPush pc; };

void main() {
  const uint n = pc.size;
  const ivec3 p = ivec3(gl_GlobalInvocationID);
  if (p.x >= int(n) || p.y >= int(n)) return;
  const vec4 m = imageLoad(cells, p);
  const vec3 L = texelFetch(radiance, p, int(pc.mip)).rgb;
  if (!(m.w > 0.0)) {
    imageStore(cells, p, vec4(normalize(cubeDirection(uint(p.z), (vec2(p.xy) + 0.5) / float(n))), 0.0));
    imageStore(power, p, vec4(0.0));
    return;
  }
  const vec3 mean = m.xyz / m.w;
  const float spread = clamp(1.0 - dot(mean, mean), 0.0, 1.0);
  imageStore(cells, p, vec4(normalize(mean), spread));
  imageStore(power, p, vec4(L * cubeTexelSolidAngle(uint(p.x), uint(p.y), n), sqrt(1.5 * spread)));
}
