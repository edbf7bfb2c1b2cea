// hss_precision.h — an HssMatrix with its generators and D blocks stored in fp16 or bf16 (issue 11 item 4,
// issue 14 item 3): half the bytes of every block that the matvec streams, with float32 accumulation.
//
//   Ĥ = withPrecision(H, p):  every D, dense U / V, B01, B10 and banded reflector tail v of H rounded to p (round
//   to nearest even, half_float.h), a block at a time; banded taus stay float32 and are recomputed from the rounded
//   tails, tau_i = 2 / (1 + ‖v̂_i‖²) (0 stays 0), so every stored reflector is exactly orthogonal and a banded basis
//   stays an orthonormal basis (of a span within ~2^-11 of the original). A block that p cannot hold stays float32:
//   fp16 when some |value| > 65504 (its largest finite value); bf16 has float32's range.
//
// Error: each stored value b̂ of a half block satisfies |b̂ − b| <= u·|b| (+ 2^-25 absolute for fp16 values below
// 2^-14, its subnormal range), u = 2^-11 (fp16) or 2^-8 (bf16). The product Ĥ then differs from H by about u·‖H‖
// in relative Frobenius norm (the errors of the factors of each block add, not multiply): measured on ICT-FaceKit
// and the paper-scale synthetic rig in docs/benchmarks.md ("Mixed precision"). fp16 adds ~1e-4 to a relative error
// of ~1e-3 at τ = 1e-3; bf16 adds ~1e-3 and rarely meets a budget that fp16 meets with less storage (same bytes).
//
// Every consumer of an HssMatrix reads half blocks: the CPU sweeps decode them on the fly (hss_matvec.h),
// hss_to_dense / flattenHss decode them, the GPU evaluators upload decodedToFp32(Ĥ) (the same values in float32).
// Blob: format version 3 records each block's precision (docs/hss-blob.md); fp32 matrices keep versions 1 / 2.
#pragma once
#include <string>

#include "core/hss_matrix.h"

namespace fplay::core {

/// H with every eligible block in precision p (see above); p = F32 returns a float32 copy (decodedToFp32).
/// The structure (tree, ranks, p, q, τ) is H's; the arena is new, in the builder's order (hss_build.cpp).
HssMatrix withPrecision(const HssMatrix& H, Precision p);

/// H with every block in float32: the exact values of its half blocks (for consumers without a half path).
HssMatrix decodedToFp32(const HssMatrix& H);

/// F32 when every block is float32, else the half precision its blocks use (F16 before BF16 if mixed).
Precision storedPrecision(const HssMatrix& H);

/// "fp32" | "fp16" | "bf16" (kPrecisionNames); else InvalidInput listing them.
Precision parsePrecision(const std::string& name);
std::string toString(Precision p);

}  // namespace fplay::core
