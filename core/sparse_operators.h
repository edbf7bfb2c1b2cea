// sparse_operators.h — sparse and column-skipping representations of the delta blendshape matrix B (3V x T),
// the "Sparse" column of the paper's Table 1 and the baselines HSS is compared against (docs/baselines.md).
//
//   d = M w,  M = B with its zeros dropped (CSR, vertex-block), B rounded to fp16 (vertex-block fp16), or B dense
//   but touching only the columns with w_j != 0 (active columns).
//
// Conventions: B is 3V x T column-major, rows xyz-interleaved per vertex (rig.h). An entry / 3-vector block is
// dropped when |value| <= eps (CSR) or ‖block‖_∞ <= eps (vertex-block); eps = 0 keeps every nonzero, so the
// product equals dense B·w up to float summation order.
//
// Storage (storageBytes(), what Table 1 counts; 4-byte floats and ints unless noted):
//   csr           nnz·(4 value + 4 column) + (3V+1)·4 row pointers
//   vblock        nb·(12 values + 4 column) + (V+1)·4 block-row pointers          nb = nonzero 3x1 blocks
//   vblock-fp16   nb·(6 half values + 2 uint16 column) + (V+1)·4 + T·4 column scales   (requires T <= 65535)
//   active-dense  3V·T·4 (the dense matrix; only the work is sparse)
//
// fp16 encoding: per column j a scale s_j = max_i |B_ij|; each value is stored as half(B_ij / s_j) rounded to
// nearest even; scaled magnitudes below 2^-14 (half subnormals) are flushed to zero. Per entry the decoded value
// b̂ satisfies |b̂ - b| <= 2^-11·|b| + 2^-14·s_j, hence |(B̂ - B)w|_i <= Σ_j |w_j| (2^-11 |B_ij| + 2^-14 s_j).
//
// Cost of apply(): csr O(nnz), vblock O(3 nb), fp16 O(3 nb) (+ T), active-dense O(3V · #{j : w_j != 0}).
// vertexRows(vs): O(Σ_v nnz of v's rows) for the sparse forms, O(3|vs| T) for active-dense.
// apply() and applyBatch() are thread-safe (no mutable state) and parallel over rows with OpenMP.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <memory>

#include "core/blendshape_operator.h"
#include "core/half_float.h"  // floatToHalf / halfToFloat (the fp16 encoding below)

namespace fplay::core {

/// Compressed sparse rows of B: name() "csr". B: 3V x T finite (else InvalidInput). eps >= 0.
std::unique_ptr<BlendshapeOperator> makeCsrOperator(const Eigen::MatrixXf& B, float eps = 0.0f);

/// 3x1 vertex blocks with one column index per block, rows grouped by vertex: name() "vblock".
std::unique_ptr<BlendshapeOperator> makeVertexBlockOperator(const Eigen::MatrixXf& B, float eps = 0.0f);

/// Vertex blocks with half-precision values, uint16 column indices and per-column scales: name() "vblock-fp16".
/// Throws InvalidInput when T > 65535.
std::unique_ptr<BlendshapeOperator> makeVertexBlockFp16Operator(const Eigen::MatrixXf& B, float eps = 0.0f);

/// Dense B, but apply() touches only columns with w_j != 0: name() "active-dense".
std::unique_ptr<BlendshapeOperator> makeActiveDenseOperator(const Eigen::MatrixXf& B);

}  // namespace fplay::core
