// gemv_kernels.cpp — gemvN / gemvT (gemv_kernels.h): one template body over W float lanes (GCC vector
// extensions), instantiated for the build's baseline and, on x86-64, for AVX2+FMA (W = 8) and AVX-512 (W = 16)
// inside functions with those target attributes, so the vectorized code of each is that ISA's.
#include "core/gemv_kernels.h"

#include <algorithm>
#include <cstring>
#include <string>

#include "core/error.h"

// The helpers below pass vectors by value but are always inlined: no call ABI is involved.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wpsabi"
#endif

namespace fplay::core {
namespace {

#define FPLAY_KERNEL_INLINE inline __attribute__((always_inline))

template <int W>
struct Lanes {
  typedef float V __attribute__((vector_size(4 * W)));
};

template <class V>
FPLAY_KERNEL_INLINE V load(const float* p) {
  V v;
  std::memcpy(&v, p, sizeof(V));
  return v;
}
template <class V>
FPLAY_KERNEL_INLINE void store(float* p, V v) {
  std::memcpy(p, &v, sizeof(V));
}
template <int W, class V>
FPLAY_KERNEL_INLINE float laneSum(V v) {  // lanes in order
  float s = v[0];
  for (int l = 1; l < W; ++l) s += v[l];
  return s;
}

/// y(rows) op= Σ_{j in panel} A(:, j) x_j over the P columns j0..j0+P-1, every row as the same chain of
/// multiply-adds in column order (first: y = 0 + a·x when !accumulate and j0 == 0). Rows past the last full vector
/// run the same chain in scalar code (GCC contracts a scalar a·x + y exactly where it contracts the lanes).
template <int W, int P>
FPLAY_KERNEL_INLINE void panelN(int m, const float* A, std::size_t lda, const float* x, float* y, bool start) {
  using V = typename Lanes<W>::V;
  const float* a[P];
  V s[P];
  for (int p = 0; p < P; ++p) {
    a[p] = A + static_cast<std::size_t>(p) * lda;
    s[p] = V{} + x[p];
  }
  int i = 0;
  for (; i + W <= m; i += W) {
    V yv = start ? V{} : load<V>(y + i);
    for (int p = 0; p < P; ++p) yv += load<V>(a[p] + i) * s[p];
    store(y + i, yv);
  }
  for (; i < m; ++i) {
    float yv = start ? 0.0f : y[i];
    for (int p = 0; p < P; ++p) yv += a[p][i] * x[p];
    y[i] = yv;
  }
}

template <int W>
FPLAY_KERNEL_INLINE void gemvNBody(int m, int n, const float* A, std::size_t lda, const float* x, float* y,
                                   bool accumulate) {
  if (m <= 0) return;
  if (n <= 0) {
    if (!accumulate) std::fill(y, y + m, 0.0f);
    return;
  }
  int j = 0;
  bool start = !accumulate;
  for (; j + 4 <= n; j += 4, start = false)
    panelN<W, 4>(m, A + static_cast<std::size_t>(j) * lda, lda, x + j, y, start);
  for (; j < n; ++j, start = false) panelN<W, 1>(m, A + static_cast<std::size_t>(j) * lda, lda, x + j, y, start);
}

/// y_j op= A(:, j)·x for the P columns j0.., each with one W-lane accumulator in row order, then its lanes in
/// order, then the rows past the last full vector in order.
template <int W, int P>
FPLAY_KERNEL_INLINE void panelT(int m, const float* A, std::size_t lda, const float* x, float* y, bool accumulate) {
  using V = typename Lanes<W>::V;
  V acc[P];
  for (int p = 0; p < P; ++p) acc[p] = V{};
  int i = 0;
  for (; i + W <= m; i += W) {
    const V xv = load<V>(x + i);
    for (int p = 0; p < P; ++p) acc[p] += load<V>(A + static_cast<std::size_t>(p) * lda + i) * xv;
  }
  const int base = i;
  for (int p = 0; p < P; ++p) {
    float d = laneSum<W>(acc[p]);
    const float* a = A + static_cast<std::size_t>(p) * lda;
    for (int t = base; t < m; ++t) d += a[t] * x[t];  // the rows past the last full vector, in order
    y[p] = accumulate ? y[p] + d : d;
  }
}

template <int W>
FPLAY_KERNEL_INLINE void gemvTBody(int m, int n, const float* A, std::size_t lda, const float* x, float* y,
                                   bool accumulate) {
  if (n <= 0) return;
  if (m <= 0) {
    if (!accumulate) std::fill(y, y + n, 0.0f);
    return;
  }
  int j = 0;
  for (; j + 4 <= n; j += 4) panelT<W, 4>(m, A + static_cast<std::size_t>(j) * lda, lda, x, y + j, accumulate);
  for (; j < n; ++j) panelT<W, 1>(m, A + static_cast<std::size_t>(j) * lda, lda, x, y + j, accumulate);
}

using GemvFn = void (*)(int, int, const float*, std::size_t, const float*, float*, bool);

// Portable: the build's own flags, as many lanes as its widest vector register (baseline x86-64: 4, SSE2).
#if defined(__AVX512F__)
constexpr int kPortableLanes = 16;
#elif defined(__AVX__)
constexpr int kPortableLanes = 8;
#else
constexpr int kPortableLanes = 4;
#endif
void gemvNPortable(int m, int n, const float* A, std::size_t lda, const float* x, float* y, bool acc) {
  gemvNBody<kPortableLanes>(m, n, A, lda, x, y, acc);
}
void gemvTPortable(int m, int n, const float* A, std::size_t lda, const float* x, float* y, bool acc) {
  gemvTBody<kPortableLanes>(m, n, A, lda, x, y, acc);
}

#if defined(__x86_64__)
#define FPLAY_TARGET_AVX2 __attribute__((target("avx2,fma,f16c")))
#define FPLAY_TARGET_AVX512 __attribute__((target("avx512f,avx512bw,avx512dq,avx512vl,avx2,fma,f16c")))
FPLAY_TARGET_AVX2 void gemvNAvx2(int m, int n, const float* A, std::size_t lda, const float* x, float* y, bool acc) {
  gemvNBody<8>(m, n, A, lda, x, y, acc);
}
FPLAY_TARGET_AVX2 void gemvTAvx2(int m, int n, const float* A, std::size_t lda, const float* x, float* y, bool acc) {
  gemvTBody<8>(m, n, A, lda, x, y, acc);
}
FPLAY_TARGET_AVX512 void gemvNAvx512(int m, int n, const float* A, std::size_t lda, const float* x, float* y,
                                     bool acc) {
  gemvNBody<16>(m, n, A, lda, x, y, acc);
}
FPLAY_TARGET_AVX512 void gemvTAvx512(int m, int n, const float* A, std::size_t lda, const float* x, float* y,
                                     bool acc) {
  gemvTBody<16>(m, n, A, lda, x, y, acc);
}
#endif

GemvFn pick(SimdLevel l, bool transposed) {
#if defined(__x86_64__)
  if (l == SimdLevel::Avx512) return transposed ? gemvTAvx512 : gemvNAvx512;
  if (l == SimdLevel::Avx2) return transposed ? gemvTAvx2 : gemvNAvx2;
#endif
  (void)l;
  return transposed ? gemvTPortable : gemvNPortable;
}


}  // namespace

void gemvN(int m, int n, const float* A, std::size_t lda, const float* x, float* y, bool accumulate) {
  pick(simdLevel(), false)(m, n, A, lda, x, y, accumulate);
}
void gemvT(int m, int n, const float* A, std::size_t lda, const float* x, float* y, bool accumulate) {
  pick(simdLevel(), true)(m, n, A, lda, x, y, accumulate);
}
void gemvN(SimdLevel level, int m, int n, const float* A, std::size_t lda, const float* x, float* y,
           bool accumulate) {
  requireSimd(level, "gemv");
  pick(level, false)(m, n, A, lda, x, y, accumulate);
}
void gemvT(SimdLevel level, int m, int n, const float* A, std::size_t lda, const float* x, float* y,
           bool accumulate) {
  requireSimd(level, "gemv");
  pick(level, true)(m, n, A, lda, x, y, accumulate);
}

}  // namespace fplay::core
