#version 460
#extension GL_GOOGLE_include_directive : require
// HDR (linear, scene-referred) to display (display.glsl: exposure, ACES fit, sRGB encoding). The
// output is RGBA8 UNORM holding sRGB-encoded values (storage images cannot be sRGB).
#include "shared.h"
#include "display.glsl"

layout(local_size_x = PRISM_TONEMAP_GROUP, local_size_y = PRISM_TONEMAP_GROUP, local_size_z = 1) in;
layout(binding = PRISM_BIND_SOURCE, rgba16f) uniform readonly image2D hdr;
layout(binding = PRISM_BIND_TARGET, rgba8) uniform writeonly image2D ldr;
layout(push_constant) uniform PushBlock { TonemapPush pc; };

void main() {
  ivec2 p = ivec2(gl_GlobalInvocationID.xy);
  if (p.x >= int(pc.width) || p.y >= int(pc.height)) return;
  imageStore(ldr, p, vec4(displayEncode(imageLoad(hdr, p).rgb, pc.exposure), 1.0));
}
