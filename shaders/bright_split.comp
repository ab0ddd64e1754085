#version 460
#extension GL_GOOGLE_include_directive : require
// Splits a prefilter source into its brightest texels and a residual (PrefilterPass::recordSplit).
// The prefilter then integrates the bright texels exactly, as points of their solid angle with the
// reference's GGX weight, and importance-samples only the residual, whose largest value is the
// threshold T: the noise of a sample hitting a 69 000 sun is gone, the sun's light is not.
//
// Three dispatches of this shader (pc.phase), over G groups of 256 lanes; group g owns the
// texels [g 4096, (g + 1) 4096) in face-major, then block, then row order (blocks of b x b texels,
// b = pc.block: 1, 2 or 4, in row order; b = 1 is plain row order), and its lane k a contiguous
// run of 16 of them (whole blocks), so every count and the order of the list are fixed: the same
// source gives the same bits, whatever the device runs in parallel. A block is an entry of the
// list where any of its texels is above T; the candidates count blocks (a block's bin is its
// brightest texel's).
//  COUNT  (G groups): M = the largest channel of the source's mean radiance (the mean of its six
//         1 x 1 top-mip texels), base = 4 M; each block's candidate bin k (t_k < v <= t_k+1, v the
//         largest channel of its brightest texel, t_k = base 2^(k >> 2) (1 + (k & 3) / 4)),
//         counted per group;
//  SELECT (1 group): T = t_c for the smallest c that leaves at most `allowed` blocks in bins >= c
//         (none: no split), and each group's first entry, an exclusive prefix in group order;
//  WRITE  (G groups): an exclusive prefix of the lanes' counts, then the entries in scan order,
//         and the residual min(L, T) (and the mirror level) for every texel.
#include "cube_map.h"
#include "shared.h"

layout(local_size_x = PRISM_BRIGHT_GROUP) in;
layout(binding = PRISM_BIND_SOURCE) uniform sampler2DArray source;  // level 0 of the source, as layers
layout(binding = PRISM_BIND_SOURCE_VIEW) uniform sampler2DArray sourceTop;  // the source's top mip (1 x 1 a face), as layers
layout(binding = PRISM_BIND_TARGET, rgba32f) uniform writeonly image2DArray residual;
// The prefiltered cube's mirror level, written here when it has the source's size (pc.writeMirror = 1):
// the texel itself, clamped to the fp16 range, so that no pass of its own reads the source again.
layout(binding = PRISM_BIND_MIRROR, rgba16f) uniform writeonly image2DArray mirror;
layout(std430, binding = PRISM_BIND_BRIGHT) buffer BrightBlock {
  BrightHeader header;
  GpuBright entries[];
};
// counts[g * PRISM_BRIGHT_LEVELS + k]: group g's blocks in bin k; then counts[G * LEVELS + g]:
// group g's first entry.
layout(std430, binding = PRISM_BIND_BRIGHT_COUNTS) buffer CountBlock { uint counts[]; };
layout(push_constant) uniform PushBlock { BrightPush pc; };

shared uint binCounts[PRISM_BRIGHT_LEVELS];
shared uint offsets[PRISM_BRIGHT_GROUP];
shared uint chosen;

const uint kPerGroup = PRISM_BRIGHT_GROUP * PRISM_BRIGHT_TEXELS_PER_LANE;
#if PRISM_BRIGHT_TEXELS_PER_LANE > 32
#error "the write phase marks a lane's listed texels in the bits of one uint"
#endif

float largest(vec3 c) { return max(c.r, max(c.g, c.b)); }

// A source texel, NaN as 0 (sources are finite: the probe render and the loaders make them so;
// this keeps a stray NaN out of the list, the residual and the mirror level all the same).
vec4 sourceTexel(ivec3 p) {
  vec4 v = texelFetch(source, p, 0);
  return mix(v, vec4(0.0), isnan(v));
}

// Texel t of the scan order: face, then block of b x b (row order), then texel in the block (row
// order); b is 1, 2 or 4. A cursor walks a lane's run a texel at a time (integer division is
// scalar on llvmpipe: it is done once per run, not per texel).
struct Cursor {
  uint face, bx, by, w;  // the face, the block's column and row, the texel in the block
};

Cursor cursorAt(uint t, uint n, uint b) {
  const uint r = t % (n * n), blk = r / (b * b), perRow = n / b;
  return Cursor(t / (n * n), blk % perRow, blk / perRow, r % (b * b));
}

uint sideShift(uint b) { return b == 4u ? 2u : b == 2u ? 1u : 0u; }  // log2 b

ivec3 texelOf(Cursor c, uint b) {
  const uint shift = sideShift(b);
  return ivec3(int(c.bx * b + (c.w & (b - 1u))), int(c.by * b + (c.w >> shift)), int(c.face));
}

void advance(inout Cursor c, uint perRow, uint b) {
  if (++c.w < b * b) return;
  c.w = 0u;
  if (++c.bx < perRow) return;
  c.bx = 0u;
  if (++c.by < perRow) return;
  c.by = 0u;
  ++c.face;
}

// The largest channel of the mean radiance, from the top mip (1 x 1 per face: each face's box average).
float meanRadiance() {
  // (Fetched: six cube lookups a lane cost 0.7 ms of a 256^2 split on llvmpipe.)
  vec3 sum = vec3(0.0);
  for (int f = 0; f < 6; ++f) sum += texelFetch(sourceTop, ivec3(0, 0, f), 0).rgb;
  return largest(sum / 6.0);
}

// The bin of value v: -1 at or below base, else k with t_k < v <= t_k+1 (the last bin open above).
// From the float's bits (no log2/exp2): x = v / base > 1 has exponent e and the top two mantissa
// bits q, so 4 e + q is its quarter octave; a value exactly on a candidate (the lower mantissa bits
// zero) belongs to the bin below.
int binOf(float v, float base) {
  if (!(v > base)) return -1;
  uint bits = floatBitsToUint(v / base);
  int k = int(bits >> 21u) - (127 << 2);
  if ((bits & 0x1fffffu) == 0u) --k;
  return clamp(k, 0, PRISM_BRIGHT_LEVELS - 1);
}

float candidate(int k, float base) { return base * exp2(float(k >> 2)) * (1.0 + 0.25 * float(k & 3)); }

void main() {
  const uint n = pc.sourceSize, allowed = pc.allowed, groups = pc.groups, b = pc.block, bb = b * b;
  const uint perRow = n >> sideShift(b);  // blocks a face side
  const uint total = 6u * n * n;
  const uint lane = gl_LocalInvocationIndex, group = gl_WorkGroupID.x;
  const uint first = min(total, group * kPerGroup + lane * PRISM_BRIGHT_TEXELS_PER_LANE);
  const uint last = min(total, first + PRISM_BRIGHT_TEXELS_PER_LANE);

  if (pc.phase == PRISM_BRIGHT_COUNT) {
    const float base = 4.0 * meanRadiance();
    if (lane < PRISM_BRIGHT_LEVELS) binCounts[lane] = 0u;
    barrier();
    int brightest = -1;  // the block's bin so far
    Cursor at = cursorAt(first, n, b);
    for (uint t = first; t < last; ++t) {
      brightest = max(brightest, binOf(largest(sourceTexel(texelOf(at, b)).rgb), base));
      advance(at, perRow, b);
      if (at.w != 0u) continue;  // the block's last texel: count it
      if (brightest >= 0) atomicAdd(binCounts[brightest], 1u);  // integer sums: the order does not matter
      brightest = -1;
    }
    barrier();
    if (lane < PRISM_BRIGHT_LEVELS) counts[group * PRISM_BRIGHT_LEVELS + lane] = binCounts[lane];
    return;
  }

  if (pc.phase == PRISM_BRIGHT_SELECT) {
    const float mean = meanRadiance(), base = 4.0 * mean;
    if (lane < PRISM_BRIGHT_LEVELS) {
      uint sum = 0u;
      for (uint g = 0u; g < groups; ++g) sum += counts[g * PRISM_BRIGHT_LEVELS + lane];
      binCounts[lane] = sum;
    }
    barrier();
    if (lane == 0u) {  // the smallest candidate with at most `allowed` texels above it
      uint above = 0u;
      chosen = uint(PRISM_BRIGHT_LEVELS);
      for (int k = PRISM_BRIGHT_LEVELS - 1; k >= 0 && base > 0.0; --k) {
        above += binCounts[k];
        if (above > allowed) break;
        chosen = uint(k);
      }
    }
    barrier();
    const uint c = chosen;
    for (uint g = lane; g < groups; g += PRISM_BRIGHT_GROUP) {  // each group's entries
      uint m = 0u;
      for (uint k = c; k < PRISM_BRIGHT_LEVELS; ++k) m += counts[g * PRISM_BRIGHT_LEVELS + k];
      counts[groups * PRISM_BRIGHT_LEVELS + g] = m;
    }
    memoryBarrierBuffer();
    barrier();
    if (lane == 0u) {  // exclusive prefix, in group order
      uint running = 0u;
      for (uint g = 0u; g < groups; ++g) {
        uint m = counts[groups * PRISM_BRIGHT_LEVELS + g];
        counts[groups * PRISM_BRIGHT_LEVELS + g] = running;
        running += m;
      }
      const float T = c < uint(PRISM_BRIGHT_LEVELS) ? candidate(int(c), base) : 3.0e38;
      header.info = uvec4(running, allowed, c, total);
      header.params = vec4(T, mean, base, 0.0);
    }
    return;
  }

  // PRISM_BRIGHT_WRITE: the residual and the mirror level of every texel, and which of the lane's
  // blocks are listed (bit j: the block of texels first + j b^2 ...); then the entries, in scan
  // order, in a loop over those bits alone (llvmpipe would make an entry for every texel, masked,
  // in the texels' loop).
  const int c = int(header.info.z);
  const float T = header.params.x, base = header.params.z;
  uint listed = 0u;
  Cursor cursor = cursorAt(first, n, b);
  for (uint t = first; t < last; ++t) {
    const ivec3 p = texelOf(cursor, b);
    advance(cursor, perRow, b);
    const vec4 v = sourceTexel(p);
    if (c < PRISM_BRIGHT_LEVELS && binOf(largest(v.rgb), base) >= c) listed |= 1u << ((t - first) >> (2u * sideShift(b)));
    imageStore(residual, p, vec4(min(v.rgb, vec3(T)), 1.0));
    if (pc.writeMirror != 0u) imageStore(mirror, p, vec4(clamp(v.rgb, vec3(0.0), vec3(PRISM_HALF_MAX)), 1.0));
  }
  offsets[lane] = bitCount(listed);
  barrier();
  if (lane == 0u) {  // exclusive prefix, in lane order, from the group's first entry
    uint running = counts[groups * PRISM_BRIGHT_LEVELS + group];
    for (uint l = 0u; l < PRISM_BRIGHT_GROUP; ++l) {
      uint m = offsets[l];
      offsets[l] = running;
      running += m;
    }
  }
  barrier();
  uint at = offsets[lane];
  while (listed != 0u && at < allowed) {
    const uint t0 = first + uint(findLSB(listed)) * bb;
    listed &= listed - 1u;
    if (b == 1u) {  // the texel, as a point of its solid angle
      const ivec3 p = texelOf(cursorAt(t0, n, 1u), 1u);
      const vec3 d = normalize(cubeDirection(uint(p.z), (vec2(p.xy) + 0.5) / float(n)));
      entries[at] = GpuBright(vec4(d, cubeTexelSolidAngle(uint(p.x), uint(p.y), n)), vec4(max(sourceTexel(p).rgb - vec3(T), vec3(0.0)), 0.0));
    } else {  // the block: its power above T, at its centroid (weights: each texel's largest channel of it)
      vec3 power = vec3(0.0), middle = vec3(0.0);
      float omega = 0.0, weight = 0.0;
      vec3 dirs[PRISM_BRIGHT_TEXELS_PER_LANE];
      float weights[PRISM_BRIGHT_TEXELS_PER_LANE];
      const Cursor block = cursorAt(t0, n, b);
      Cursor cur = block;
      for (uint k = 0u; k < bb; ++k, ++cur.w) {
        const ivec3 p = texelOf(cur, b);
        const float w = cubeTexelSolidAngle(uint(p.x), uint(p.y), n);
        const vec3 excess = max(sourceTexel(p).rgb - vec3(T), vec3(0.0)) * w;
        dirs[k] = normalize(cubeDirection(uint(p.z), (vec2(p.xy) + 0.5) / float(n)));
        weights[k] = largest(excess);
        power += excess;
        omega += w;
        weight += weights[k];
        middle += weights[k] * dirs[k];
      }
      // (A texel listed right at T has no excess: a block of such texels alone sits at its centre.)
      const vec3 mid = weight > 0.0 ? normalize(middle)
                                    : normalize(cubeDirection(block.face, (vec2(block.bx, block.by) + 0.5) / float(perRow)));
      // E|l - mid|^2 over the block's power, of the texels' centres: the reference takes a texel as a
      // point at its centre, as the single-texel list does (with each texel's own area's spread
      // added, w / 6, the sun's level 1 in blocks of 2 at 128^2 came out 1.6 % off instead of 0.9).
      float spread = 0.0;
      for (uint k = 0u; k < bb; ++k) spread += weights[k] * dot(dirs[k] - mid, dirs[k] - mid);
      entries[at] = GpuBright(vec4(mid, omega), vec4(power / omega, weight > 0.0 ? spread / weight : 0.0));
    }
    ++at;
  }
}
