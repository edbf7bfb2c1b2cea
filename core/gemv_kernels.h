// gemv_kernels.h — the dense matrix–vector products inside the CPU matvecs (the HSS sweeps' generator products,
// the flat form's F x and leaves), in one portable and two run-time-dispatched ISA builds (simd_level.h).
//
//   gemvN:  y = A x   or  y += A x     A: m x n column-major, leading dimension lda >= m; x: n, y: m
//   gemvT:  y = Aᵀ x  or  y += Aᵀ x                                                    x: m, y: n
//
// Cost: 2·m·n flops, one pass over A (memory bound for the large generators). gemvN sweeps A in panels of 4
// columns (4 sequential streams; y stays in L1); gemvT takes 4 columns at a time, one vector accumulator each.
// Determinism: every output element is computed by the same sequence of operations wherever it lies in y and
// however the caller splits the outputs (gemvN: rows r0..r1 = the same call on A + r0 with lda unchanged; gemvT:
// columns r0..r1 = the call on A + r0·lda), so splitting work across threads never changes a bit of the result.
// Levels differ from one another by float rounding only (FMA; gemvT's lane count sets the summation order).
// A, x, y must not overlap. m, n >= 0; nothing is read when m or n is 0 (gemvN with n = 0 and !accumulate zeroes y).
#pragma once
#include <cstddef>

#include "core/simd_level.h"

namespace fplay::core {

void gemvN(int m, int n, const float* A, std::size_t lda, const float* x, float* y, bool accumulate = false);
void gemvT(int m, int n, const float* A, std::size_t lda, const float* x, float* y, bool accumulate = false);

/// The same at a chosen level (tests, benchmarks); InvalidInput when this CPU does not support it.
void gemvN(SimdLevel level, int m, int n, const float* A, std::size_t lda, const float* x, float* y,
           bool accumulate = false);
void gemvT(SimdLevel level, int m, int n, const float* A, std::size_t lda, const float* x, float* y,
           bool accumulate = false);

}  // namespace fplay::core
