#version 460
#extension GL_GOOGLE_include_directive : require
#extension GL_KHR_shader_subgroup_basic : require
#extension GL_KHR_shader_subgroup_ballot : require
#extension GL_KHR_shader_subgroup_shuffle : require
// One level of the prefiltered probe, all six faces or a slice of them (z = face - pc.firstFace): the GGX lobe of the level's
// roughness around R, with N = V = R (split sum, Karis 2013), read from the source radiance cube
// and its box mip chain. Method (specialization constant): mirror (level 0), importance sampling with
// per-sample LOD, a fixed kernel of precomputed taps, or a hierarchical quadrature over the source's
// mip pyramid with its luminance moments.
#include "cube_map.h"
#include "ggx.h"
#include "loop_budget.glsl"
#include "shared.h"

layout(local_size_x = PRISM_PREFILTER_GROUP, local_size_y = PRISM_PREFILTER_GROUP, local_size_z = 1) in;
layout(binding = PRISM_BIND_SOURCE) uniform samplerCube source;
// The source level of the output's size as layers (mirror); quadrature: the source's cells' power
// and horizon half-height, every mip as layers (CubeMoments).
layout(binding = PRISM_BIND_SOURCE_VIEW) uniform sampler2DArray sameSize;
layout(binding = PRISM_BIND_MOMENTS) uniform sampler2DArray cells;  // quadrature: the cells' centroids and spreads
layout(binding = PRISM_BIND_TARGET, rgba16f) uniform writeonly image2DArray target;
layout(std430, binding = PRISM_BIND_KERNEL) readonly buffer KernelBlock { GpuTap taps[]; };
layout(std430, binding = PRISM_BIND_BRIGHT) readonly buffer BrightBlock {
  BrightHeader brightHeader;
  GpuBright bright[];
};
layout(push_constant) uniform PushBlock { PrefilterPush pc; };
// The invocations whose loops ran out of the device's budget (the quadrature's walk at a small
// kappa can; LoopBudgetCount): PrefilterPass::invocationsOutOfBudget, which bake and capture refuse.
layout(std430, binding = PRISM_BIND_LOOP_BUDGET) buffer BudgetBlock { uvec4 outOfBudget; };
// The method (PRISM_PREFILTER_*): a pipeline of its own per method, so that
// none carries another's code (lavapipe runs masked branches' code too).
layout(constant_id = 0) const uint kMethod = PRISM_PREFILTER_IMPORTANCE;
// Importance, a lane per texel: the level's samples as a table made once (PrefilterPass), their
// count a constant (0: each sample made where it is taken). Every lane takes the same sample at the
// same step, so each is read once from a uniform block at a known place for all lanes, where
// making it costs a sample's arithmetic per lane (hammersley, sampleGgx, sampleLod).
layout(constant_id = 2) const uint kTableSamples = 0u;
const uint kTableSize = kTableSamples > 0u ? kTableSamples : 1u;
layout(std140, binding = PRISM_BIND_SAMPLE_TABLE) uniform SampleTableBlock { vec4 sampleTable[kTableSize]; };

vec3 finiteHalf(vec3 c) {
  c = mix(c, vec3(0.0), isnan(c));
  return clamp(c, vec3(0.0), vec3(PRISM_HALF_MAX));
}

const uint kLanes = PRISM_PREFILTER_GROUP * PRISM_PREFILTER_GROUP;
shared vec4 partial[kLanes];
shared vec3 partialBright[kLanes];

// Importance sample i of `count` around R (its frame; ggx.h's prefilterSample), added to `sum`.
void addImportanceSample(uint i, uint count, mat3 frame, float a, float maxLod, inout vec4 sum) {
  const vec4 s = prefilterSample(i, count, a, float(pc.sourceSize), pc.lodBias, maxLod);
  if (s.z <= 0.0) return;
  sum += vec4(textureLod(source, frame * s.xyz, s.w).rgb * s.z, s.z);
}

// Importance samples first, first + stride, ... of `count` around R: (sum of L n.l, sum of n.l),
// in order. Four a step: llvmpipe ends an invocation's loops after 65 535 iterations in all, and
// what follows then runs for no lane (a level of 65 000-65 536 samples a lane lost part or all of
// its bright share: docs/BENCHMARKS.md); counts are at most 65 536 (PrefilterPass), 16 384 steps.
vec4 importanceSum(vec3 R, uint first, uint stride, uint count) {
  float a = max(pc.roughness * pc.roughness, 1e-4);
  float maxLod = float(pc.sourceLevels) - 1.0;
  mat3 frame = basisAround(R);
  vec4 sum = vec4(0.0);
  for (uint i = first; i < count; i += 4u * stride) {
    addImportanceSample(i, count, frame, a, maxLod, sum);
    if (i + stride < count) addImportanceSample(i + stride, count, frame, a, maxLod, sum);
    if (i + 2u * stride < count) addImportanceSample(i + 2u * stride, count, frame, a, maxLod, sum);
    if (i + 3u * stride < count) addImportanceSample(i + 3u * stride, count, frame, a, maxLod, sum);
  }
  return sum;
}

// The same from the level's table: (sum of L n.l, sum of n.l) over the samples above the horizon.
vec4 tableSum(vec3 R) {
  mat3 frame = basisAround(R);
  vec4 sum = vec4(0.0);
  for (uint i = 0u; i < kTableSamples; ++i) {
    const vec4 s = sampleTable[i];
    sum += vec4(textureLod(source, frame * s.xyz, s.w).rgb * s.z, s.z);
  }
  return sum;
}

// The list's entries are blocks of texels with their spread (BrightPush.block > 1; specialization
// constant 4, PrefilterPass from the split's BrightSplit::block): each weighed by the lobe's mean
// over the block's spread (ggx.h's ggxSpreadWeight, as the quadrature weighs a cell); false: points.
layout(constant_id = 4) const bool kBrightSpread = false;

// One entry's term of the bright texels' share (brightSum, below): max(L - T, 0) w(l), e = |R - l|^2
// (L.w: the entry's spread s^2, with kBrightSpread).
vec3 brightTerm(vec3 R, vec4 dirSolidAngle, vec4 L, float a2, float k) {
  const vec3 diff = R - dirSolidAngle.xyz;
  const float e = dot(diff, diff);
  if (kBrightSpread) return ggxSpreadWeight(e, a2, L.w) * dirSolidAngle.w * L.rgb;
  const float nl = 1.0 - 0.5 * e;
  const float q = a2 / (a2 + k * e);
  return (nl > 0.0 ? q * q * nl * dirSolidAngle.w : 0.0) * L.rgb;
}

// The bright texels' share, exactly: sum of max(L - T, 0) w(l) over the list, with the reference's
// weight w = (a^2 / d)^2 (n.l) omega, d = |n x l|^2 / (2 (1 + n.l)) + a^2 (1 + n.l) / 2 (GGX with
// N = V = R), divided by W, w's integral over the sphere. With e = |n - l|^2 = 2 (1 - n.l) (no
// cancelling: it is taken from the difference), |n x l|^2 = (1 - n.l)(1 + n.l) gives
// d = e / 4 + a^2 (1 - e / 4) = a^2 + e (1 - a^2) / 4 and n.l = 1 - e / 2: one difference, one
// square and one division per entry.
// Entries first, first + stride, ... of the list.
vec3 brightSum(vec3 R, uint first, uint stride) {
  if (pc.inverseLobeWeight == 0.0) return vec3(0.0);
  float alpha = max(pc.roughness * pc.roughness, 1e-4);
  float a2 = alpha * alpha, k = 0.25 * (1.0 - a2);
  vec3 sum = vec3(0.0);
  uint count = brightHeader.info.x;
  for (uint i = first; i < count; i += stride) sum += brightTerm(R, bright[i].dirSolidAngle, bright[i].radiance, a2, k);
  return sum * pc.inverseLobeWeight;
}

// The device's usual subgroup size (PrefilterPass, from Context::subgroupSize; 0: none). Where a
// subgroup is full and of this size, brightSumShared goes through each run in a loop of this
// constant length, so every shuffle reads a lane known when the shader is compiled: llvmpipe then
// unrolls it into one extract a lane, where a lane chosen at run time costs a search over the
// lanes (level 1 of a 256^2 probe, 512 entries: 56 -> 40 ms). Entries past the list's end read as
// a solid angle of 0: their terms are exactly 0.
layout(constant_id = 3) const uint kSubgroupLanes = 0u;

// The same for lanes that each have their own R (every lane of the group calls it, in uniform
// control flow): each active lane of the subgroup loads one entry of a run, then all lanes go
// through the run by shuffles from the lane that loaded it, so an entry is read from memory once
// per subgroup, not once per lane (its cost: docs/BENCHMARKS.md). A partial subgroup takes its lanes
// from the ballot, lowest first.
vec3 brightSumShared(vec3 R) {
  if (pc.inverseLobeWeight == 0.0) return vec3(0.0);
  float alpha = max(pc.roughness * pc.roughness, 1e-4);
  float a2 = alpha * alpha, k = 0.25 * (1.0 - a2);
  vec3 sum = vec3(0.0);
  const uint count = brightHeader.info.x;
  const uvec4 present = subgroupBallot(true);
  const uint lanes = subgroupBallotBitCount(present), rank = subgroupBallotExclusiveBitCount(present);
  const bool full = lanes == gl_SubgroupSize;  // then lane i has rank i
  if (full && kSubgroupLanes > 0u && gl_SubgroupSize == kSubgroupLanes) {
    for (uint first = 0u; first < count; first += kSubgroupLanes) {
      const uint mine = first + rank;
      const vec4 myDir = mine < count ? bright[mine].dirSolidAngle : vec4(0.0, 0.0, 1.0, 0.0);
      const vec4 myRadiance = mine < count ? bright[mine].radiance : vec4(0.0);
      for (uint i = 0u; i < kSubgroupLanes; ++i)
        sum += brightTerm(R, subgroupShuffle(myDir, i), subgroupShuffle(myRadiance, i), a2, k);
    }
    return sum * pc.inverseLobeWeight;
  }
  for (uint first = 0u; first < count; first += lanes) {
    const uint mine = first + rank;
    const vec4 myDir = mine < count ? bright[mine].dirSolidAngle : vec4(0.0, 0.0, 1.0, 0.0);
    const vec4 myRadiance = mine < count ? bright[mine].radiance : vec4(0.0);
    const uint m = min(lanes, count - first);
    if (full) {
      for (uint i = 0u; i < m; ++i)
        sum += brightTerm(R, subgroupShuffle(myDir, i), subgroupShuffle(myRadiance, i), a2, k);
    } else {
      uvec4 left = present;  // the lanes whose entries are still to be used
      for (uint i = 0u; i < m; ++i) {
        const uint from = subgroupBallotFindLSB(left);
        left[from >> 5u] &= ~(1u << (from & 31u));
        sum += brightTerm(R, subgroupShuffle(myDir, from), subgroupShuffle(myRadiance, from), a2, k);
      }
    }
  }
  return sum * pc.inverseLobeWeight;
}

// The lobe by hierarchical quadrature (Barnes-Hut over the source's mip pyramid): from the six
// faces down, a cell is refined into its four children until its angular radius r is at most
// kappa times its distance from R (less r), or than the lobe's width where it is nearer (farther
// than three widths, a larger kappa). A cell used whole counts as its power (mean radiance x exact
// solid angle) at its luminance centroid c, weighted by the lobe's mean over the cell's spread
// (ggxCellWeight, ggx.h); the cells come precomputed (CubeMoments). A sun inside a coarse cell is
// where it is; the far field costs a few cells; cells wholly below the horizon are skipped.
// Divided by W, like the bright list.
// The walk needs no stack: the cells of a face form a complete quadtree, so the next cell after
// one that is done is its next sibling, or its parent's next sibling, and so on up to the face.
// A lane filters a block of kBlock x kBlock neighbouring texels in one walk (specialization
// constant 1; quadrature only): the cells are refined as the nearest of the block's texels needs
// (the distance taken from the block's bounding cone), so every texel gets at least its own cells,
// and each cell is fetched once for all of them.
layout(constant_id = 1) const uint kBlock = 1u;
const uint kBlockTexels = kBlock * kBlock;

void quadratureSum(vec3 R[kBlockTexels], out vec3 sum[kBlockTexels]) {
  const float alpha = max(pc.roughness * pc.roughness, 1e-4);
  const float a2 = alpha * alpha;
  const float width = ggxLobeWidth(alpha);
  const uint coarsest = pc.sourceLevels - 1u;
  // Past three widths the lobe is a smooth tail that the second-order term follows: a larger kappa
  // there (pc.farKappa; measured: docs/BENCHMARKS.md).
  const float kFar = 3.0, farKappa = pc.farKappa;
  // The block's cone: its centre and the largest chord from it to a texel's R.
  vec3 centre = vec3(0.0);
  for (uint i = 0u; i < kBlockTexels; ++i) {
    centre += R[i];
    sum[i] = vec3(0.0);
  }
  centre = normalize(centre);
  float spread = 0.0;
  for (uint i = 0u; i < kBlockTexels; ++i) spread = max(spread, length(R[i] - centre));
  uint face = 0u, mip = coarsest, x = 0u, y = 0u;
  while (face < 6u) {
    const uint n = max(pc.sourceSize >> mip, 1u);
    const vec3 p = cubeDirection(face, (vec2(x, y) + 0.5) / float(n));
    const float il = inversesqrt(dot(p, p));
    const float r = cubeTexelRadius(il, n);
    const vec3 c = p * il;
    const float gap = length(centre - c) - r - spread;       // to the block's nearest texel, at least
    const bool below = dot(centre, c) < -r - spread;         // wholly below every texel's horizon
    if (!below && mip > pc.finestMip && r > (gap < kFar * width ? pc.kappa : farKappa) * max(gap, width)) {
      --mip;  // its first child
      x *= 2u;
      y *= 2u;
      continue;
    }
    if (!below) {
      const vec4 cell = texelFetch(cells, ivec3(x, y, face), int(mip));     // centroid, spread
      const vec4 power = texelFetch(sameSize, ivec3(x, y, face), int(mip));  // power, rho
      for (uint i = 0u; i < kBlockTexels; ++i) {
        const vec3 diff = R[i] - cell.xyz;
        sum[i] += power.rgb * ggxCellWeight(dot(diff, diff), a2, cell.w, power.w);
      }
    }
    // The next cell: up past every last child (x and y odd), then the next sibling, or the next face.
    while (mip < coarsest && (x & y & 1u) != 0u) {
      x >>= 1u;
      y >>= 1u;
      ++mip;
    }
    if (mip == coarsest) {
      ++face;
      x = y = 0u;
    } else if ((x & 1u) == 0u) {
      ++x;
    } else {
      --x;
      ++y;
    }
  }
  for (uint i = 0u; i < kBlockTexels; ++i) sum[i] *= pc.inverseLobeWeight;
}

// The quadrature's main: this lane's block of texels (those past the face's edge are not written).
void quadratureMain() {
  const uint n = pc.size, face = pc.firstFace + gl_GlobalInvocationID.z;
  const uvec2 base = gl_GlobalInvocationID.xy * kBlock;
  if (base.x >= n || base.y >= n) return;
  vec3 R[kBlockTexels], sum[kBlockTexels];
  for (uint i = 0u; i < kBlockTexels; ++i) {
    const uvec2 texel = min(base + uvec2(i % kBlock, i / kBlock), uvec2(n - 1u));
    R[i] = normalize(cubeDirection(face, gridST(texel, n, pc.grid)));
  }
  quadratureSum(R, sum);
  for (uint i = 0u; i < kBlockTexels; ++i) {
    const uvec2 texel = base + uvec2(i % kBlock, i / kBlock);
    if (texel.x < n && texel.y < n) imageStore(target, ivec3(texel, face), vec4(finiteHalf(sum[i]), 1.0));
  }
}

void filterMain() {
  if (kMethod == PRISM_PREFILTER_QUADRATURE) {
    quadratureMain();
    return;
  }
  uint n = pc.size;
  bool perGroup = pc.perGroup != 0u;
  uvec2 texel = perGroup ? gl_WorkGroupID.xy : gl_GlobalInvocationID.xy;
  uint face = pc.firstFace + gl_GlobalInvocationID.z;
  if (perGroup && kMethod == PRISM_PREFILTER_IMPORTANCE) {
    // Small levels: few texels, many samples each. One group per texel, the samples and the
    // bright entries split over its lanes and summed in a fixed tree (deterministic), so the level
    // is not latency-bound.
    vec3 R = normalize(cubeDirection(face, gridST(texel, n, pc.grid)));
    uint lane = gl_LocalInvocationIndex;
    partial[lane] = importanceSum(R, lane, kLanes, pc.count);
    partialBright[lane] = brightSum(R, lane, kLanes);
    barrier();
    for (uint stride = kLanes / 2u; stride > 0u; stride /= 2u) {
      if (lane < stride) {
        partial[lane] += partial[lane + stride];
        partialBright[lane] += partialBright[lane + stride];
      }
      barrier();
    }
    if (lane == 0u)
      imageStore(target, ivec3(texel, face), vec4(finiteHalf(partial[0].rgb / max(partial[0].a, 1e-20) + partialBright[0]), 1.0));
    return;
  }
  // No early return for texels past the edge: the bright list is shared by the subgroup's lanes.
  const bool inside = texel.x < n && texel.y < n;
  vec3 R = normalize(cubeDirection(face, gridST(min(texel, uvec2(n - 1u)), n, pc.grid)));
  float sourceSize = float(pc.sourceSize);
  float maxLod = float(pc.sourceLevels) - 1.0;
  vec3 sum = vec3(0.0);
  float weight = 0.0;

  if (!inside) {
  } else if (kMethod == PRISM_PREFILTER_MIRROR) {
    // The source level whose texels match the output's: that texel (pc.mirrorFetch = 1), else filtered.
    sum = pc.mirrorFetch != 0u ? texelFetch(sameSize, ivec3(texel, face), 0).rgb
                             : textureLod(source, R, max(0.0, log2(sourceSize / float(n)))).rgb;
    weight = 1.0;
  } else if (kMethod == PRISM_PREFILTER_IMPORTANCE) {
    vec4 s = kTableSamples > 0u ? tableSum(R) : importanceSum(R, 0u, 1u, pc.count);
    sum = s.rgb;
    weight = s.a;
  } else {
    mat3 frame = basisAround(R);
    float baseLod = log2(sourceSize);
    for (uint k = 0u; k < pc.count; ++k) {
      GpuTap tap = taps[pc.firstTap + k];
      float lod = clamp(tap.dirLod.w + baseLod, 0.0, maxLod);
      sum += tap.weight.x * textureLod(source, frame * tap.dirLod.xyz, lod).rgb;
    }
    weight = 1.0;
  }
  const bool listed = kMethod == PRISM_PREFILTER_IMPORTANCE || kMethod == PRISM_PREFILTER_KERNEL;
  const vec3 b = listed ? brightSumShared(R) : vec3(0.0);  // (a constant condition: uniform control flow)
  if (inside) imageStore(target, ivec3(texel, face), vec4(finiteHalf(sum / max(weight, 1e-20) + b), 1.0));
}

void main() {
  filterMain();
  if (loopBudgetSpent(pc.two)) atomicAdd(outOfBudget.x, 1u);
}
