#version 460
#extension GL_GOOGLE_include_directive : require
// Makes one level of the sphere map from the same level of the prefiltered probe, for the current
// view (the lecture's classic, docs/CONVENTIONS.md *Sources*: the image of a mirror ball seen from far away along the view axis).
// Texel (s, t) holds the direction r whose sphere-map coordinate it is (probe_shading.glsl's
// sphereMapCoord): n = (x, y, sqrt(1 - x^2 - y^2)) with x = 2s - 1, y = 1 - 2t, r = 2 n.z n - (0, 0, 1)
// in view space. Texels outside the disc repeat its rim (bilinear lookups near it stay on the rim).
#include "shared.h"

layout(local_size_x = PRISM_SPHERE_GROUP, local_size_y = PRISM_SPHERE_GROUP, local_size_z = 1) in;
layout(std140, binding = PRISM_BIND_FRAME) uniform FrameBlock { FrameUniforms frame; };
layout(binding = PRISM_BIND_PROBE) uniform samplerCube probe;
layout(binding = PRISM_BIND_TARGET, rgba16f) uniform writeonly image2D sphereOut;
layout(push_constant) uniform PushBlock { SpherePush pc; };

void main() {
  uint n = pc.size;
  uvec2 texel = gl_GlobalInvocationID.xy;
  if (texel.x >= n || texel.y >= n) return;
  vec2 st = (vec2(texel) + 0.5) / float(n);
  vec2 xy = vec2(2.0 * st.x - 1.0, 1.0 - 2.0 * st.y);
  float r2 = dot(xy, xy);
  if (r2 > 1.0) xy *= inversesqrt(r2);
  vec3 nrm = vec3(xy, sqrt(max(0.0, 1.0 - dot(xy, xy))));
  vec3 r = 2.0 * nrm.z * nrm - vec3(0.0, 0.0, 1.0);
  vec3 world = transpose(mat3(frame.view)) * r;  // the view's rotation is orthonormal
  imageStore(sphereOut, ivec2(texel), vec4(textureLod(probe, world, float(pc.level)).rgb, 1.0));
}
