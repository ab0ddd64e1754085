#version 460
#extension GL_GOOGLE_include_directive : require
// One mip (pc.mip, of face size pc.size) of a cube's luminance moments, all six faces (z = face),
// straight from its level 0: per cell, the solid-angle weighted means of (Y d, Y) over the level-0
// texels it covers, Y the radiance's luminance and d a texel centre's unit direction (the weights
// are the texels' solid angles to first order, 1 / |p|^3 on the face plane: only their ratios within
// a cell count). MipChain's solid-angle weighted means then give the coarser mips: every cell's
// ratio m = mean(Y d) / mean(Y) is its luminance-weighted mean direction, normalize(m) its centroid
// and 1 - |m|^2 its spread about it (cube_cells.comp).
#include "cube_map.h"
#include "shared.h"

layout(local_size_x = PRISM_MIP_GROUP, local_size_y = PRISM_MIP_GROUP, local_size_z = 1) in;
layout(binding = PRISM_BIND_SOURCE) uniform sampler2DArray radiance;  // level 0 of the cube, as layers
layout(binding = PRISM_BIND_TARGET, rgba32f) uniform writeonly image2DArray moments;  // mip pc.mip
layout(push_constant) uniform PushBlock { MipPush pc; };

void main() {
  const uint n = pc.size, k = 1u << pc.mip, fine = n * k;
  const ivec3 p = ivec3(gl_GlobalInvocationID);
  if (p.x >= int(n) || p.y >= int(n)) return;
  vec4 sum = vec4(0.0);
  float weight = 0.0;
  for (uint j = 0u; j < k; ++j)
    for (uint i = 0u; i < k; ++i) {
      const uvec2 t = uvec2(p.xy) * k + uvec2(i, j);
      const vec3 q = cubeDirection(uint(p.z), (vec2(t) + 0.5) / float(fine));
      const float il = inversesqrt(dot(q, q));
      const float w = il * il * il;
      const float Y = dot(texelFetch(radiance, ivec3(t, p.z), 0).rgb, vec3(0.2126, 0.7152, 0.0722));
      sum += w * Y * vec4(q * il, 1.0);
      weight += w;
    }
  imageStore(moments, p, sum / weight);
}
