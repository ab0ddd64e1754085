#version 460
#extension GL_GOOGLE_include_directive : require
// Shades objects with the frame's probe, in world space: reflection R = reflect(I, N) and
// refraction T = refract(I, N, 1/ior) read the prefiltered cube at the level of the material's
// roughness; split-sum specular (Karis 2013) with the BRDF table; diffuse from the irradiance SH;
// direct lights.
#include "optics.h"
#include "scene.glsl"

layout(binding = PRISM_BIND_PROBE) uniform samplerCube probe;  // prefiltered: level l = roughness l/(levels-1)
layout(std430, binding = PRISM_BIND_SH) readonly buffer ShBlock { GpuSH sh; };
layout(binding = PRISM_BIND_BRDF_LUT) uniform sampler2D brdfLut;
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
  NdotV = clamp(dot(N, V), 1e-4, 1.0);

  float roughness = m.params.y;
  float lod = roughness * float(frame.counts.z - 1u);
  vec3 I = -V;
  vec3 reflected = textureLod(probe, reflectDir(I, N), lod).rgb;
  vec2 ab = textureLod(brdfLut, vec2(NdotV, roughness), 0.0).rg;
  vec3 f0 = specularF0(m);
  vec3 specularWeight = f0 * ab.x + ab.y;  // split-sum: directional albedo of the specular lobe

  vec3 transmitted = vec3(0.0);
  float transmission = m.params.w;
  if (transmission > 0.0) {
    float eta = 1.0 / m.params.z;  // entering from air
    vec3 T = refractDir(I, N, eta);
    if (totalInternalReflection(NdotV, eta)) specularWeight = vec3(1.0);  // all reflected, no zero-vector lookup
    else transmitted = m.baseColor.rgb * textureLod(probe, T, lod).rgb;
  }
  vec3 diffuseColor = m.baseColor.rgb * (1.0 - m.params.x) * (1.0 - transmission);
  vec3 diffuse = diffuseColor * max(evalIrradianceSH(sh, N), vec3(0.0)) / float(PRISM_PI);
  vec3 c = directLighting(m, worldPos, N, V) + specularWeight * reflected +
           (1.0 - specularWeight) * (diffuse + transmission * transmitted) + m.emissive.rgb;
  color = vec4(toHalfRange(c), 1.0);
}
