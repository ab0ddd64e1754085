#version 460
#extension GL_GOOGLE_include_directive : require
// The distant environment behind everything, looked up along the world-space view ray. A still
// camera's is drawn once and copied in (SkyCache, engine/passes/sky_cache.h): whatever this shader
// reads that can change between frames must be in SkyInputs.
#include "scene.glsl"

layout(constant_id = 0) const bool kSkyDisplay = false;  // the tone map fused (PRISM_VARIANT_DISPLAY's sky)

layout(location = 0) in vec2 ndc;
layout(location = 0) out vec4 color;

void main() {
  vec4 far = frame.invViewProj * vec4(ndc, 0.0, 1.0);   // reversed-Z: depth 0 is the far plane
  vec4 near = frame.invViewProj * vec4(ndc, 1.0, 1.0);
  vec3 dir = normalize(far.xyz / far.w - near.xyz / near.w);
  // One pixel's footprint: the angle between neighbouring pixels' rays, in environment levels.
  float pixelAngle = length(fwidth(dir));
  float texelAngle = float(PRISM_PI) / (2.0 * float(textureSize(envMap, 0).x));
  float lod = max(0.0, log2(pixelAngle / texelAngle));
  color = vec4(shadedOutput(environment(dir, lod), kSkyDisplay), 1.0);
}
