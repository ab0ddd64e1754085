#version 460
#extension GL_GOOGLE_include_directive : require
// Shades objects with the frame's probe: reflection R = reflect(I, N) and refraction
// T = refract(I, N, 1/ior) in world space, mixed by Fresnel, plus direct lights and diffuse ambient.
#include "scene.glsl"

layout(binding = PRISM_BIND_PROBE) uniform samplerCube probe;
layout(push_constant) uniform PushBlock { DrawPush pc; };

layout(location = 0) in vec3 worldPos;
layout(location = 1) in vec3 worldNormal;
layout(location = 0) out vec4 color;

void main() {
  GpuMaterial m = materials[pc.info.x];
  vec3 N = normalize(worldNormal);
  vec3 V = normalize(frame.eye.xyz - worldPos);
  // Interpolated normals can face away from the viewer at silhouettes: bend them back so that
  // N.V >= 0 (no black rims, no reflection into the surface).
  float NdotV = dot(N, V);
  if (NdotV < 1e-4) N = normalize(N + (1e-4 - NdotV) * V);
  NdotV = max(dot(N, V), 1e-4);

  float maxLod = float(frame.counts.z - 1u);
  float lod = m.params.y * maxLod;
  vec3 I = -V;
  vec3 R = reflect(I, N);
  vec3 reflected = textureLod(probe, R, lod).rgb;

  vec3 F = fresnelSchlick(specularF0(m), NdotV);
  vec3 transmitted = vec3(0.0);
  if (m.params.w > 0.0) {
    vec3 T = refract(I, N, 1.0 / m.params.z);
    if (dot(T, T) == 0.0) F = vec3(1.0);  // total internal reflection: everything is reflected
    else transmitted = m.baseColor.rgb * textureLod(probe, T, lod).rgb;
  }
  vec3 diffuseColor = m.baseColor.rgb * (1.0 - m.params.x) * (1.0 - m.params.w);
  vec3 c = directLighting(m, worldPos, N, V) + F * reflected +
           (1.0 - F) * (diffuseColor * frame.ambient.rgb + m.params.w * transmitted) + m.emissive.rgb;
  color = vec4(toHalfRange(c), 1.0);
}
