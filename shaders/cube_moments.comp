#version 460
#extension GL_GOOGLE_include_directive : require
// Level 0 of a cube's luminance moments, all six faces (z = face): (Y d, Y) per texel, Y the
// radiance's luminance and d the texel centre's unit direction. MipChain's solid-angle weighted
// means then give every cell of every mip sum(Y d omega) / sum(omega) and sum(Y omega) / sum(omega):
// their ratio m is the cell's luminance-weighted mean direction, normalize(m) its centroid and
// 1 - |m|^2 its spread about it (the quadrature prefilter's cells, prefilter.comp).
#include "cube_map.h"
#include "shared.h"

layout(local_size_x = PRISM_MIP_GROUP, local_size_y = PRISM_MIP_GROUP, local_size_z = 1) in;
layout(binding = PRISM_BIND_SOURCE) uniform sampler2DArray radiance;  // level 0 of the cube, as layers
layout(binding = PRISM_BIND_TARGET, rgba32f) uniform writeonly image2DArray moments;
layout(push_constant) uniform PushBlock { MipPush pc; };

void main() {
  const uint n = pc.size;
  const ivec3 p = ivec3(gl_GlobalInvocationID);
  if (p.x >= int(n) || p.y >= int(n)) return;
  const vec3 L = texelFetch(radiance, p, 0).rgb;
  const float Y = dot(L, vec3(0.2126, 0.7152, 0.0722));
  const vec3 d = normalize(cubeDirection(uint(p.z), (vec2(p.xy) + 0.5) / float(n)));
  imageStore(moments, p, vec4(Y * d, Y));
}
