// HDR (linear, scene-referred) radiance to the display's value: exposure, the ACES filmic fit of
// Narkowicz 2015, sRGB encoding. One definition for the tone-mapping pass (tonemap.comp) and for
// the shading pass where the tone map is fused into it (scene.glsl's shadedOutput).
#ifndef PRISM_DISPLAY_GLSL
#define PRISM_DISPLAY_GLSL

vec3 acesFit(vec3 x) {
  return clamp((x * (2.51 * x + 0.03)) / (x * (2.43 * x + 0.59) + 0.14), 0.0, 1.0);
}

vec3 srgbEncode(vec3 c) {
  return mix(12.92 * c, 1.055 * pow(c, vec3(1.0 / 2.4)) - 0.055, greaterThan(c, vec3(0.0031308)));
}

// `hdr` as the HDR target holds it (an RGBA16F value) to the sRGB-encoded display value in 0..1.
vec3 displayEncode(vec3 hdr, float exposure) {
  vec3 c = hdr * exposure;
  c = mix(c, vec3(0.0), isnan(c));
  return srgbEncode(acesFit(max(c, vec3(0.0))));
}

#endif
