#version 460
#extension GL_GOOGLE_include_directive : require
// Diffuse irradiance as 9 RGB SH coefficients from one mip of a cube's quadrature cells
// (CubeMoments): each cell's power at its luminance centroid, with the mean of the basis over the
// cell's spread s^2 (lap Y_l = -l (l + 1) Y_l on the sphere: Y_l (1 - l (l + 1) s^2 / 4)), so that
// a sun in a coarse cell projects from where it is. One workgroup, a fixed-order reduction, then
// the clamped cosine (sh_basis.glsl). Like sh_project.comp, whose texels' centres a sun's position
// inside them moves.
#include "cube_map.h"
#include "shared.h"
#include "sh_basis.glsl"

layout(local_size_x = PRISM_SH_GROUP) in;
layout(binding = PRISM_BIND_SOURCE_VIEW) uniform sampler2DArray power;  // power (rgb), every mip as layers
layout(binding = PRISM_BIND_MOMENTS) uniform sampler2DArray cells;      // centroid (xyz), spread (w)
layout(std430, binding = PRISM_BIND_SH) writeonly buffer ShBlock { GpuSH sh; };
layout(push_constant) uniform PushBlock { ShPush pc; };

shared vec3 partial[PRISM_SH_GROUP][9];

void main() {
  const uint n = pc.size, lane = gl_LocalInvocationID.x;
  vec3 c[9], spread[9];  // sum of P Y_k, and of P Y_k s^2
  for (int k = 0; k < 9; ++k) c[k] = spread[k] = vec3(0.0);
  for (uint id = lane; id < 6u * n * n; id += PRISM_SH_GROUP) {
    const ivec3 p = ivec3(id % n, (id / n) % n, id / (n * n));
    const vec4 cell = texelFetch(cells, p, int(pc.mip));
    const vec3 P = texelFetch(power, p, int(pc.mip)).rgb;
    addSH9(c, P, cell.xyz);
    addSH9(spread, P * cell.w, cell.xyz);
  }
  for (uint k = 0u; k < 9u; ++k) {
    const float l = float(bandOf(k));
    partial[lane][k] = c[k] - 0.25 * l * (l + 1.0) * spread[k];
  }
  barrier();
  for (uint stride = PRISM_SH_GROUP / 2u; stride > 0u; stride /= 2u) {
    if (lane < stride)
      for (int k = 0; k < 9; ++k) partial[lane][k] += partial[lane + stride][k];
    barrier();
  }
  if (lane < 9u) sh.coeffs[lane] = vec4(partial[0][lane] * cosineBand(lane), 0.0);
}
