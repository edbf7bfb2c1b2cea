// blendshape_operator.h — one interface for every representation of the delta blendshape matrix B (3V x T).
//
//   d = M w        M ≈ B (dense, CSR, vertex-block sparse, fp16, PCA, local PCA, active columns, HSS = P·H·Q)
//   o = n + d      (the caller adds the neutral; rig_eval.h does it together with LBS and normals)
//
// Implementations: dense_operator.h, sparse_operators.h, pca_operators.h, hss_operator.h. The player switches
// between them live; benchmarks and `facepack table` iterate over them; gpu/ mirrors several of them.
#pragma once
#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

namespace fplay::core {

class BlendshapeOperator {
 public:
  virtual ~BlendshapeOperator() = default;

  /// Short stable identifier ("dense", "csr", "vblock", "vblock-fp16", "pca", "local-pca", "active-dense", "hss",
  /// "hss-banded").
  virtual std::string name() const = 0;
  virtual Eigen::Index nRows() const = 0;  ///< 3V
  virtual Eigen::Index nCols() const = 0;  ///< T
  /// Bytes of the representation's payload (values + indices + bases), what the paper's Table 1 reports.
  virtual std::size_t storageBytes() const = 0;

  /// d = M w. w: nCols() floats, d: nRows() floats (overwritten). Thread-safe for concurrent calls only if
  /// the implementation says so; uses OpenMP internally.
  virtual void apply(const float* w, float* d) const = 0;

  /// D = M W for k weight vectors at once (crowds). W: nCols x k column-major, D: nRows x k column-major.
  /// Default: k calls of apply().
  virtual void applyBatch(const float* W, int k, float* D) const;

  /// Rows of M for the given vertices, without densifying M: (3·|vertices|) x nCols, rows 3i..3i+2 = vertex i.
  /// Direct manipulation needs the handle's rows (B̄ in the paper's 4.2). Default: apply() on unit vectors.
  virtual Eigen::MatrixXf vertexRows(const std::vector<int>& vertices) const;
};

}  // namespace fplay::core
