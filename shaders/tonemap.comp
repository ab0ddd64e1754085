#version 460
#extension GL_GOOGLE_include_directive : require
// HDR (linear, scene-referred) to display: exposure, the ACES filmic fit of Narkowicz 2015, sRGB
// encoding. The output is RGBA8 UNORM holding sRGB-encoded values (storage images cannot be sRGB).
#include "shared.h"

layout(local_size_x = PRISM_TONEMAP_GROUP, local_size_y = PRISM_TONEMAP_GROUP, local_size_z = 1) in;
layout(binding = PRISM_BIND_SOURCE, rgba16f) uniform readonly image2D hdr;
layout(binding = PRISM_BIND_TARGET, rgba8) uniform writeonly image2D ldr;
layout(push_constant) uniform PushBlock { TonemapPush pc; };

vec3 acesFit(vec3 x) {
  return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
}

vec3 srgbEncode(vec3 c) {
  return mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, greaterThan(c, vec3(0.0031308)));
}

void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (p.x >= int(pc.width) || p.y >= int(pc.height)) return;
  vec3 c = imageLoad(hdr, p).rgb * pc.exposure;
  c = mix(c, vec3(0.0), isnan(c));
  imageStore(ldr, p, vec4(srgbEncode(acesFit(max(c, vec3(0.0)))), 1.0));
}
