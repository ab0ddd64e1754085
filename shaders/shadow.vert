#version 460
#extension GL_GOOGLE_include_directive : require
// The shadow maps (ShadowMapPass): an object's triangles, drawn indexed as shade.vert's are, into
// one light view's clip space. Spheres are their inscribed polygon (the
// analytic sphere a receiver is shaded on lies outside it: it does not shadow itself).
#include "shared.h"

layout(std430, binding = PRISM_BIND_VERTICES) readonly buffer VertexBlock { GpuVertex vertices[]; };
layout(std430, binding = PRISM_BIND_SHADOW_VIEWS) readonly buffer ShadowViewBlock { GpuShadowView shadowViews[]; };
layout(push_constant) uniform PushBlock { ShadowPush pc; };

void main() {
  gl_Position = shadowViews[pc.view].viewProj * (pc.model * vec4(vertices[gl_VertexIndex].position.xyz, 1.0));
}
