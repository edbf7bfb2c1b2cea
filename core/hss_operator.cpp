// hss_operator.cpp — BlendshapeOperator over an HssMatrix: d = P·H·Q·w with the up/down sweeps of hss_matvec.h.
#include "core/hss_operator.h"

#include <string>
#include <vector>

#include "core/error.h"
#include "core/hss_matvec.h"

namespace fplay::core {

namespace {
class HssOperator final : public BlendshapeOperator {
 public:
  explicit HssOperator(const HssMatrix& H) : H_(H), plan_(makeSweepPlan(H)) {
    H_.validate();
    banded_ = H_.anyBanded();
    pinv_.resize(H_.p.size());
    for (std::size_t i = 0; i < H_.p.size(); ++i) pinv_[static_cast<std::size_t>(H_.p[i])] = static_cast<int>(i);
  }

  std::string name() const override { return banded_ ? "hss-banded" : "hss"; }
  Eigen::Index nRows() const override { return H_.nRows; }
  Eigen::Index nCols() const override { return H_.nCols; }
  std::size_t storageBytes() const override { return H_.storageBytes(); }

  void apply(const float* w, float* d) const override { applyBatch(w, 1, d); }

  void applyBatch(const float* W, int k, float* D) const override {
    if (k < 0) throw InvalidInput("hss applyBatch: k: expected >= 0, got " + std::to_string(k));
    if (k == 0) return;
    // per calling thread scratch: apply() stays thread-safe and allocation-free after the first call
    thread_local std::vector<float> x, g, f;
    const std::size_t T = static_cast<std::size_t>(H_.nCols), kk = static_cast<std::size_t>(k);
    x.resize(T * kk);
    g.resize(static_cast<std::size_t>(plan_.gSize) * kk);
    f.resize(static_cast<std::size_t>(plan_.fSize) * kk);
    for (std::size_t c = 0; c < kk; ++c)
      for (std::size_t j = 0; j < T; ++j) x[c * T + j] = W[c * T + static_cast<std::size_t>(H_.q[j])];
    upSweep(H_, plan_, x.data(), k, g.data());
    downSweep(H_, plan_, x.data(), g.data(), k, f.data(), D, H_.p.data());
  }

  Eigen::MatrixXf vertexRows(const std::vector<int>& vertices) const override {
    const int nv = H_.nRows / 3;
    std::vector<int> perm(vertices.size());
    for (std::size_t i = 0; i < vertices.size(); ++i) {
      if (vertices[i] < 0 || vertices[i] >= nv)
        throw InvalidInput("vertexRows: vertex index: expected 0.." + std::to_string(nv - 1) + ", got " +
                           std::to_string(vertices[i]));
      perm[i] = pinv_[static_cast<std::size_t>(vertices[i])];
    }
    const Eigen::MatrixXf R = hssRows(H_, perm);
    Eigen::MatrixXf out(R.rows(), R.cols());
    for (int j = 0; j < H_.nCols; ++j) out.col(H_.q[static_cast<std::size_t>(j)]) = R.col(j);
    return out;
  }

 private:
  HssMatrix H_;
  HssSweepPlan plan_;
  std::vector<int> pinv_;
  bool banded_ = false;
};
}  // namespace

std::unique_ptr<BlendshapeOperator> makeHssOperator(const HssMatrix& H) { return std::make_unique<HssOperator>(H); }

}  // namespace fplay::core
