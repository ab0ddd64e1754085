// Shades objects with the frame's probe, in world space (probe_shading.glsl): reflection
// R = reflect(I, N) and refraction through both interfaces read the prefiltered probe at the level
// of the material's roughness; Fresnel (exact or Schlick) mixes them; split-sum specular (Karis
// 2013) with the BRDF table, multiple scattering compensated (scene.glsl's material model);
// diffuse from the irradiance SH; direct lights.
// Spheres are shaded on the analytic sphere (the raster's circumscribed polygon only finds the
// pixel; its depth decides what hides what). One pipeline per variant (probe_shading.glsl's
// kVariant). The body of shade.frag and shade_map.frag (the same with the lights' shadow maps
// bound: PRISM_SHADOW_MAPS), each also with the objects as a uniform block (PRISM_UNIFORM_OBJECTS,
// trace.glsl): shade_uniform.frag and shade_map_uniform.frag.
#include "shared.h"
layout(push_constant) uniform PushBlock { DrawPush pc; };
#define PRISM_DRAW_CASTERS 1  // shadow rays test the draw's casters (trace.glsl's nearestOfDrawCasters)
#include "probe_shading.glsl"

// A uniform buffer, not a storage buffer: llvmpipe loads a storage buffer lane by lane in a fragment
// shader (its lanes may be inactive) and a uniform block's constant offsets once for all lanes.
layout(std140, binding = PRISM_BIND_SH) uniform ShBlock { GpuSH sh; };

layout(location = 0) in vec3 worldPos;
layout(location = 1) in vec3 worldNormal;
layout(location = 2) in vec4 texCoord;
layout(location = 3) in vec4 worldTangent;
layout(location = 4) in vec4 vertexColor;
layout(location = 0) out vec4 color;

// The pixel's radiance c, out: with BLEND premultiplied by the material's alpha ("over", the
// pipeline's blend: HDR only), else opaque, as HDR radiance or, the tone map fused, its display value.
float gAlpha = 1.0;
void writeColor(vec3 c) {
  color = kBlend ? vec4(toHalfRange(c) * gAlpha, gAlpha) : vec4(shadedOutput(c, kDisplay), 1.0);
}

// The inner surface of the object the camera is inside, at P (N facing the camera, incident I,
// the camera at `eye`). A transparent object: the light from outside refracted in (the exact
// Fresnel from inside, total internal reflection) and what the inner surface reflects, walked
// inside the object (interior.glsl), attenuated over the way from the camera, one path per channel
// with dispersion; the light is not tinted (KHR_materials_transmission tints on entry, and the
// camera's light leaves). An opaque object lets no light from outside in: only the lights inside
// and its emission. As the reference does (reference.comp, a camera inside).
vec3 seenFromInside(uint obj, GpuMaterial m, vec3 P, vec3 N, vec3 I, float NdotV, float lod, vec3 eye) {
  const vec3 opaque = directLighting(m, surfaceModel(m, NdotV, viewFresnel(m, NdotV)), P, N, -I, false) + m.emissive.rgb;
  const float through = (1.0 - m.params.x) * m.params.w;
  if (!kTransmission || through <= 0.0) return opaque;
  const bool disperse = kDispersion && m.volume.z > 0.0;
  const vec3 iors = disperse ? channelIors(m) : vec3(m.params.z);
  vec3 result = vec3(0.0);
  for (int c = 0; c < (disperse ? 3 : 1); ++c) {
    const float ior = iors[c];
    const float F = dielectricFresnel(NdotV, ior);  // from inside into air: eta = ior
    vec3 L = F * transmittedThrough(obj, m, P, reflectDir(I, N), I, N, ior, lod);
    if (F < 1.0) L += (1.0 - F) * probeRadiance(P, refractDir(I, N, ior), lod);
    if (!disperse) {
      result = L;
      break;
    }
    result[c] = L[c];
  }
  return through * exp(-absorption(m) * length(P - eye)) * result + (1.0 - through) * opaque;
}

void main() {
  uint obj = pc.object;
  // Inside a closed opaque object nothing from outside is seen: neither the probe nor its irradiance.
  const uint enclosure = frame.counts.w;
  if (enclosure > 0u) {
    const GpuMaterial e = materials[objects[enclosure - 1u].info.y];
    if ((1.0 - e.params.x) * e.params.w <= 0.0) gOutside = 0.0;
  }
  vec4 dx = dFdx(texCoord), dy = dFdy(texCoord);  // (before any lane of the quad discards)
  vec3 P = worldPos;
  ViewRay ray = viewRay(worldPos);
  vec3 I = ray.dir;
  if (kAnalyticSphere) {
    // The analytic sphere along the ray through the pixel's centre, first: the polygon's margin
    // costs no shading, and which polygon covers the pixel changes nothing.
    ray = fragmentRay(gl_FragCoord.xy);
    I = ray.dir;
    vec4 s = objects[obj].params;
    vec3 oc = ray.origin - s.xyz;
    float b = dot(oc, I);
    float disc = b * b - (dot(oc, oc) - s.w * s.w);
    if (disc < 0.0) discard;  // the enlarged polygon's margin (shade.vert)
    P = ray.origin + (kInside ? -b + sqrt(disc) : -b - sqrt(disc)) * I;  // from inside: the far root
  }
  GpuMaterial m = texturedMaterial(materials[pc.material], pc.material, texCoord, dx, dy, vertexColor);
  if (kAlphaMask && m.baseColor.a < m.attenuation.a) discard;  // glTF MASK: below the cutoff
  gAlpha = clamp(m.baseColor.a, 0.0, 1.0);
  // A double-sided material's back face: the frame (N and the tangent's) turned, as glTF says; so
  // is the inner face of the object the camera is inside.
  bool back = (kDoubleSided || kInside) && !gl_FrontFacing;
  vec3 N = mappedNormal(pc.material, texCoord, dx, dy, normalize(worldNormal), worldTangent);
  if (back) N = -N;
  if (kAnalyticSphere) {
    vec3 c = objects[obj].params.xyz;
    N = kInside ? normalize(c - P) : normalize(P - c);
  }
  vec3 V = -I;
  N = facingNormal(N, V);  // bent back where interpolation makes it face away (optics.h)
  float NdotV = clamp(dot(N, V), 1e-4, 1.0);

  float roughness = m.params.y, metallic = m.params.x, transmission = m.params.w;
  float lod = roughness * float(frame.counts.z - 1u);
  if (kInside) {
    writeColor(seenFromInside(obj, m, P, N, I, NdotV, lod, ray.origin));
    return;
  }
  vec3 R = reflectDir(I, N);
  vec3 reflected = probeRadiance(P, R, lod);
  if (kMode == PRISM_MODE_REFLECTION) {
    writeColor(reflected);
    return;
  }
  if (kMode == PRISM_MODE_REFRACTION) {
    writeColor(kTransmission ? transmitted(obj, m, P, N, I, lod) : vec3(0.0));
    return;
  }
  // The material model (scene.glsl's surfaceModel): the lobe's albedo towards V, multiple
  // scattering included, weights the prefiltered reflection; the base takes what it leaves.
  SurfaceModel s = surfaceModel(m, NdotV, dielectricFresnel(NdotV, 1.0 / m.params.z));
  vec3 through = kTransmission ? transmitted(obj, m, P, N, I, lod) : vec3(0.0);
  vec3 diffuseColor = m.baseColor.rgb * (1.0 - metallic) * (1.0 - transmission);
  vec3 diffuse = gOutside * diffuseColor * max(evalIrradianceSH(sh, N), vec3(0.0)) / float(PRISM_PI);
  float occlusion = m.emissive.a;  // of indirect light (an occlusion texture)
  vec3 c = directLighting(m, s, P, N, V, false) + occlusion * s.specular * reflected +
           s.base * ((1.0 - metallic) * transmission * through + occlusion * diffuse) + m.emissive.rgb;
  writeColor(c);
}
