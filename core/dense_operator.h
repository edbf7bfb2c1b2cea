// dense_operator.h — the dense reference BlendshapeOperator: d = B w with Eigen's GEMV over the full 3V x T matrix.
// Every other representation (sparse, PCA, HSS, GPU) is compared against this one.
//
//   apply:       d = B w            O(3V·T) flops, reads all 3V·T floats of B
//   applyBatch:  D = B W            Eigen GEMM, O(3V·T·k)
//   vertexRows:  rows 3v..3v+2 of B gathered directly (no unit-vector applies), O(|vertices|·T)
//   storage:     3V·T·4 bytes
// apply / applyBatch / vertexRows are const and keep no scratch state: safe to call concurrently.
// apply splits the rows into OpenMP blocks of 12,288 rows (each one GEMV on B.middleRows) when 3V is large; the
// GEMV of a block is one of three (DenseGemv), so benchmarks compare HSS with the fastest dense product available:
//   eigen     Eigen's GEMV, compiled for this build's ISA (baseline x86-64: SSE2)
//   openblas  OpenBLAS's cblas_sgemv, single-threaded per block (its own run-time CPU dispatch; builds with
//             FPLAY_HAVE_OPENBLAS only — CMake finds the Debian libopenblas-dev)
//   kernels   FacePlay's gemvN (gemv_kernels.h: SSE2 / AVX2+FMA / AVX-512 chosen at run time)
// The row blocks do not depend on the thread count, so 1 and 2 threads give bit-identical d.
#pragma once
#include <Eigen/Core>
#include <memory>
#include <vector>

#include "core/blendshape_operator.h"
#include "core/enum_names.h"

namespace fplay::core {

enum class DenseGemv { Eigen, OpenBlas, Kernels };
inline constexpr EnumName<DenseGemv> kDenseGemvNames[] = {
    {DenseGemv::Eigen, "eigen"}, {DenseGemv::OpenBlas, "openblas"}, {DenseGemv::Kernels, "kernels"}};
/// False for OpenBlas in a build without OpenBLAS.
bool denseGemvAvailable(DenseGemv g);
/// The available GEMVs, in kDenseGemvNames order.
std::vector<DenseGemv> availableDenseGemvs();
/// What DenseOperator uses unless told: kernels (in every build, AVX2 / AVX-512 where the CPU has them; about as
/// fast as OpenBLAS on the development VM and 2-10x faster than the SSE2 Eigen build: docs/benchmarks.md, "CPU matvec").
inline constexpr DenseGemv kDefaultDenseGemv = DenseGemv::Kernels;

class DenseOperator final : public BlendshapeOperator {
 public:
  /// Shares B (no copy). B: 3V x T, finite (checked); nullptr, or a GEMV this build lacks → InvalidInput.
  explicit DenseOperator(std::shared_ptr<const Eigen::MatrixXf> B, DenseGemv gemv = kDefaultDenseGemv);

  std::string name() const override { return "dense"; }
  Eigen::Index nRows() const override { return B_->rows(); }
  Eigen::Index nCols() const override { return B_->cols(); }
  std::size_t storageBytes() const override { return static_cast<std::size_t>(B_->size()) * sizeof(float); }
  void apply(const float* w, float* d) const override;
  void applyBatch(const float* W, int k, float* D) const override;
  Eigen::MatrixXf vertexRows(const std::vector<int>& vertices) const override;

  const Eigen::MatrixXf& matrix() const { return *B_; }
  DenseGemv gemv() const { return gemv_; }

 private:
  std::shared_ptr<const Eigen::MatrixXf> B_;
  DenseGemv gemv_;
};

/// COPIES B (3V x T) into the operator, so the caller's matrix may go away. Throws InvalidInput when B's row count
/// is not a multiple of 3 or B holds non-finite values (naming row and column).
std::unique_ptr<BlendshapeOperator> makeDenseOperator(const Eigen::MatrixXf& B);

/// Shares B with the caller instead of copying (for large rigs held elsewhere).
std::unique_ptr<BlendshapeOperator> makeDenseOperator(std::shared_ptr<const Eigen::MatrixXf> B,
                                                      DenseGemv gemv = kDefaultDenseGemv);

}  // namespace fplay::core
