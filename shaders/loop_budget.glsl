// llvmpipe (lavapipe, Mesa 22.3) gives each invocation of a shader (a SIMD block of its lanes) one
// budget of 65 535 loop iterations, shared by all its loops, in a row or nested; once it is spent,
// every loop that follows ends after one iteration, for every lane of the block, and the shader
// goes on with wrong values (no error: a guard against endless loops). Measured in
// docs/BENCHMARKS.md; GpuTest.ALoopBudgetCheckSeesTheBudgetSpent checks this file.
// loopBudgetSpent(two), at the end of a shader: whether the budget ran out on the way, as a loop of
// `two` iterations (2, given at run time so that no compiler unrolls it) that did not run twice.
// Conservative: a budget that ran out exactly at the end reads as spent.
#ifndef PRISM_LOOP_BUDGET_GLSL
#define PRISM_LOOP_BUDGET_GLSL

bool loopBudgetSpent(uint two) {
  uint ran = 0u;
  for (uint i = 0u; i < two; ++i) ++ran;
  return ran < two;
}

#endif
