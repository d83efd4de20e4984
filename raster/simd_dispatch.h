// Run-time choice of instruction set for the hot loops: SL_SIMD_CLONES before
// a function has the compiler build it four times, for x86-64-v4 (AVX-512, in
// 512-bit vectors: CMakeLists.txt), x86-64-v3 (AVX2), x86-64-v2 (SSE4.2) and
// the baseline (SSE2), and pick one when the program loads, by the CPU it
// runs on (GCC's target_clones). The loops are written plainly and
// vectorised by the compiler at each width.
//
// The clones compute the same bits: each lane does the scalar code's IEEE
// operations in the scalar code's order (no FMA, -ffp-contract=off; no
// reassociation; floor, conversions, min and max are exact), so results do
// not depend on the machine, as the determinism tests require.
#pragma once

// GCC only: Clang (the fuzzers' and clang-tidy's compiler) cannot clone
// function templates, and builds the baseline alone. Not under
// ThreadSanitizer either: its runtime is not ready when the loader runs the
// clones' resolvers, and the program crashes before main (tools/tsan.sh).
#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__) && !defined(__SANITIZE_THREAD__)
#define SL_SIMD_CLONES __attribute__((target_clones("arch=x86-64-v4", "arch=x86-64-v3", "arch=x86-64-v2", "default")))
#else
#define SL_SIMD_CLONES
#endif
