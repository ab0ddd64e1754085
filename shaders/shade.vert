#version 460
#extension GL_GOOGLE_include_directive : require
// Objects: an indexed draw over the shape's triangles (SceneGpu::indices, from 3 x its first
// triangle, the shape's first vertex the vertex offset), its vertices pulled from the scene's
// buffer, transformed to world and clip space.
#include "shared.h"

layout(std140, binding = PRISM_BIND_FRAME) uniform FrameBlock { FrameUniforms frame; };
layout(std430, binding = PRISM_BIND_VERTICES) readonly buffer VertexBlock { GpuVertex vertices[]; };
layout(push_constant) uniform PushBlock { DrawPush pc; };
// The fragment shader's variant (its specialization constant 0): without PRISM_VARIANT_TEXTURED
// the tangent and the vertex colour are constants, which the driver folds away instead of
// interpolating them (a CPU rasterizer pays for every varying).
layout(constant_id = 0) const uint kVariant = 0u;
const bool kSurfaceData = (kVariant & PRISM_VARIANT_TEXTURED) != 0u;

layout(location = 0) out vec3 worldPos;
layout(location = 1) out vec3 worldNormal;
layout(location = 2) out vec4 texCoord;
layout(location = 3) out vec4 worldTangent;  // xyz world (not unit), w the bitangent's sign
layout(location = 4) out vec4 vertexColor;   // glTF COLOR_0 (1 where the shape has none)

void main() {
  GpuVertex v = vertices[gl_VertexIndex];  // (the index plus the shape's first vertex)
  vec3 p = v.position.xyz;
  if (pc.sphereSegments != 0u) {  // a sphere (DrawPush)
    // Circumscribe the analytic sphere: no rim pixel of it is left uncovered by the polygon (of
    // pc.sphereSegments segments and half as many rings: the tessellation drawn, SphereLod).
    float a = PRISM_SPHERE_FACE_ANGLE(pc.sphereSegments);
    p /= cos(a);
  }
  vec4 world = pc.model * vec4(p, 1.0);
  worldPos = world.xyz;
  texCoord = v.uv;
  vertexColor = kSurfaceData ? v.color : vec4(1.0);
  // Normal matrix: inverse transpose of the model's upper 3x3 (non-uniform scale safe).
  worldNormal = transpose(inverse(mat3(pc.model))) * v.normal.xyz;
  // Tangents go as vectors; a mirroring model matrix turns the frame's handedness.
  worldTangent = kSurfaceData ? vec4(mat3(pc.model) * v.tangent.xyz, determinant(mat3(pc.model)) < 0.0 ? -v.tangent.w : v.tangent.w)
                              : vec4(0.0);
  // The same in every variant (nothing of it depends on kVariant): an object split by its shadow
  // rects is drawn twice, and the second draw's depth test (greater) fails where the first drew
  // (ShadePass::record). (`invariant gl_Position` would say so, but spirv-val warns of it on
  // glslang's gl_PerVertex block.)
  gl_Position = frame.viewProj * world;
}
