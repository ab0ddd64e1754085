#version 460
#extension GL_GOOGLE_include_directive : require
// Splits a prefilter source into its brightest texels and a residual (PrefilterPass::recordSplit).
// The prefilter then integrates the bright texels exactly, as points of their solid angle with the
// reference's GGX weight, and importance-samples only the residual, whose largest value is the
// threshold T: the noise of a sample hitting a 69 000 sun is gone, the sun's light is not.
//
// One workgroup; lane k owns a contiguous run of texels (face-major, then rows), so every count and
// the order of the list are fixed: the same source gives the same bits.
//  1. M = the largest channel of the source's mean radiance: the mean of its six 1 x 1 top-mip texels;
//  2. each texel's bin k (base 2^k < v <= base 2^(k+1), base = 4 M, v its largest channel), counted
//     per lane and bin in shared memory;
//  3. T = base 2^c for the smallest c that leaves at most `allowed` texels in bins >= c (none: no split);
//  4. an exclusive prefix of the lanes' counts, then the entries in texel order, and the residual
//     min(L, T) for every texel.
#include "cube_map.h"
#include "shared.h"

layout(local_size_x = PRISM_BRIGHT_GROUP) in;
layout(binding = PRISM_BIND_SOURCE) uniform sampler2DArray source;  // level 0 of the source, as layers
layout(binding = PRISM_BIND_SOURCE_VIEW) uniform samplerCube sourceCube;  // the same source, all mips
layout(binding = PRISM_BIND_TARGET, rgba32f) uniform writeonly image2DArray residual;
// The prefiltered cube's mirror level, written here when it has the source's size (pc.size.w = 1):
// the texel itself, clamped to the fp16 range, so that no pass of its own reads the source again.
layout(binding = PRISM_BIND_MIRROR, rgba16f) uniform writeonly image2DArray mirror;
layout(std430, binding = PRISM_BIND_BRIGHT) writeonly buffer BrightBlock {
  BrightHeader header;
  GpuBright entries[];
};
layout(push_constant) uniform PushBlock { BrightPush pc; };

shared uint laneCounts[PRISM_BRIGHT_LEVELS][PRISM_BRIGHT_GROUP];
shared uint offsets[PRISM_BRIGHT_GROUP];
shared uint chosen;

float largest(vec3 c) { return max(c.r, max(c.g, c.b)); }

// A source texel, NaN as 0 (sources are finite: the probe render and the loaders make them so;
// this keeps a stray NaN out of the list, the residual and the mirror level all the same).
vec4 sourceTexel(ivec3 p) {
  vec4 v = texelFetch(source, p, 0);
  return mix(v, vec4(0.0), isnan(v));
}

// The bin of value v: -1 at or below base, else k with base 2^k < v <= base 2^(k+1) (the last bin
// open above).
// From the float's bits (no log2/exp2): x = v / base > 1 has exponent k = floor(log2 x); an exact
// power of two (zero mantissa) belongs to the bin below.
int binOf(float v, float base) {
  if (!(v > base)) return -1;
  uint bits = floatBitsToUint(v / base);
  int k = int(bits >> 23u) - 127;
  if ((bits & 0x7fffffu) == 0u) --k;
  return clamp(k, 0, PRISM_BRIGHT_LEVELS - 1);
}

void main() {
  const uint n = pc.size.x, allowed = pc.size.y;
  const uint total = 6u * n * n;
  const uint lane = gl_LocalInvocationIndex;
  const uint chunk = (total + PRISM_BRIGHT_GROUP - 1u) / PRISM_BRIGHT_GROUP;
  const uint first = min(total, lane * chunk), last = min(total, first + chunk);
#define TEXEL(t) ivec3(int((t) % n), int(((t) / n) % n), int((t) / (n * n)))

  // 1. The mean radiance from the top mip (1 x 1 per face: each face's box average).
  const float top = float(pc.size.z) - 1.0;
  vec3 sum = textureLod(sourceCube, vec3(1, 0, 0), top).rgb + textureLod(sourceCube, vec3(-1, 0, 0), top).rgb +
             textureLod(sourceCube, vec3(0, 1, 0), top).rgb + textureLod(sourceCube, vec3(0, -1, 0), top).rgb +
             textureLod(sourceCube, vec3(0, 0, 1), top).rgb + textureLod(sourceCube, vec3(0, 0, -1), top).rgb;
  const float mean = largest(sum / 6.0);
  const float base = 4.0 * mean;

  // 2. Per lane and bin.
  for (int k = 0; k < PRISM_BRIGHT_LEVELS; ++k) laneCounts[k][lane] = 0u;
  for (uint t = first; t < last; ++t) {
    int k = binOf(largest(sourceTexel(TEXEL(t)).rgb), base);
    if (k >= 0) ++laneCounts[k][lane];
  }
  barrier();

  // 3. The smallest candidate with at most `allowed` texels above it.
  if (lane == 0u) {
    uint above = 0u;
    chosen = uint(PRISM_BRIGHT_LEVELS);
    for (int k = PRISM_BRIGHT_LEVELS - 1; k >= 0 && base > 0.0; --k) {
      for (uint l = 0u; l < PRISM_BRIGHT_GROUP; ++l) above += laneCounts[k][l];
      if (above > allowed) break;
      chosen = uint(k);
    }
  }
  barrier();
  const int c = int(chosen);
  const float T = c < PRISM_BRIGHT_LEVELS ? base * exp2(float(c)) : 3.0e38;

  // 4. Entries in texel order, and the residual.
  uint mine = 0u;
  for (int k = c; k < PRISM_BRIGHT_LEVELS; ++k) mine += laneCounts[k][lane];
  offsets[lane] = mine;
  barrier();
  if (lane == 0u) {  // exclusive prefix, in lane order
    uint running = 0u;
    for (uint l = 0u; l < PRISM_BRIGHT_GROUP; ++l) {
      uint m = offsets[l];
      offsets[l] = running;
      running += m;
    }
    header.info = uvec4(running, allowed, chosen, total);
    header.params = vec4(T, mean, 0.0, 0.0);
  }
  barrier();
  uint at = offsets[lane];
  for (uint t = first; t < last; ++t) {
    ivec3 p = TEXEL(t);
    vec4 v = sourceTexel(p);
    if (c < PRISM_BRIGHT_LEVELS && binOf(largest(v.rgb), base) >= c) {
      vec3 d = normalize(cubeDirection(uint(p.z), (vec2(p.xy) + 0.5) / float(n)));
      entries[at] = GpuBright(vec4(d, cubeTexelSolidAngle(uint(p.x), uint(p.y), n)), vec4(max(v.rgb - vec3(T), vec3(0.0)), 0.0));
      ++at;
    }
    imageStore(residual, p, vec4(min(v.rgb, vec3(T)), 1.0));
    if (pc.size.w != 0u) imageStore(mirror, p, vec4(clamp(v.rgb, vec3(0.0), vec3(PRISM_HALF_MAX)), 1.0));
  }
}
