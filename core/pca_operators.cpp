// pca_operators.cpp — truncated PCA via a double-precision Gram matrix, and the PCA / local-PCA operators
// (pca_operators.h).
#include "core/pca_operators.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace fplay::core {
namespace {

constexpr Eigen::Index kBlock = 2048;  // rows (or columns) per double-precision panel

void checkFinite(const Eigen::MatrixXf& A, const char* who) {
  for (Eigen::Index j = 0; j < A.cols(); ++j)
    for (Eigen::Index i = 0; i < A.rows(); ++i)
      if (!std::isfinite(A(i, j)))
        throw InvalidInput(std::string(who) + ": B: expected finite values, got " + std::to_string(A(i, j)) +
                           " at row " + std::to_string(i) + ", column " + std::to_string(j));
}

void checkTau(float tau, const char* who) {
  if (!(tau >= 0.0f && tau < 1.0f))
    throw InvalidInput(std::string(who) + ": tau: expected a value in [0, 1), got " + std::to_string(tau));
}

/// One task of a row-chunked apply: rows [r0, r0+n) of region `region`'s basis.
struct RowTask {
  int region;
  Eigen::Index r0, n;
};

}  // namespace

namespace {

/// The Gram eigen-decomposition of A and the rank choice shared by truncatedPca and pcaTruncationRank.
struct GramSpectrum {
  bool tall = true;
  Eigen::Index p = 0, k = 0;
  std::vector<double> lambda;  ///< descending, clamped >= 0
  double relativeError = 0.0;
  Eigen::MatrixXd vectors;     ///< p x p eigenvectors, ascending order (Eigen's)
};

GramSpectrum gramSpectrum(const Eigen::MatrixXf& A, float tau) {
  const Eigen::Index m = A.rows(), n = A.cols();
  GramSpectrum g;
  g.tall = m >= n;
  g.p = g.tall ? n : m;
  const Eigen::Index p = g.p;
  if (m == 0 || n == 0) return g;
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(p, p);
  if (g.tall) {
    for (Eigen::Index r0 = 0; r0 < m; r0 += kBlock) {
      const Eigen::MatrixXd Ad = A.middleRows(r0, std::min(kBlock, m - r0)).cast<double>();
      G.selfadjointView<Eigen::Lower>().rankUpdate(Ad.transpose());  // G += Adᵀ Ad
    }
  } else {
    for (Eigen::Index c0 = 0; c0 < n; c0 += kBlock) {
      const Eigen::MatrixXd Ad = A.middleCols(c0, std::min(kBlock, n - c0)).cast<double>();
      G.selfadjointView<Eigen::Lower>().rankUpdate(Ad);  // G += Ad Adᵀ
    }
  }
  G = G.selfadjointView<Eigen::Lower>();
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(G);
  if (es.info() != Eigen::Success) throw InvalidInput("truncatedPca: eigensolver did not converge");
  // Eigen sorts ascending; index descending.
  g.lambda.resize(static_cast<std::size_t>(p));
  for (Eigen::Index i = 0; i < p; ++i) g.lambda[i] = std::max(0.0, es.eigenvalues()[p - 1 - i]);
  std::vector<double> tail(static_cast<std::size_t>(p) + 1, 0.0);  // tail[k] = Σ_{i>=k} λ_i
  for (Eigen::Index i = p - 1; i >= 0; --i) tail[i] = tail[i + 1] + g.lambda[i];
  const double total = tail[0];
  if (total <= 0.0) return g;
  Eigen::Index k = 0;
  while (k < p && std::sqrt(tail[k] / total) > static_cast<double>(tau)) ++k;
  while (k > 0 && g.lambda[k - 1] <= 0.0) --k;  // never keep a zero component (its 1/σ is undefined)
  g.k = k;
  g.relativeError = std::sqrt(tail[k] / total);
  g.vectors = es.eigenvectors();
  return g;
}

}  // namespace

int pcaTruncationRank(const Eigen::MatrixXf& A, float tau, double* relativeError) {
  checkTau(tau, "pcaTruncationRank");
  checkFinite(A, "pcaTruncationRank");
  const GramSpectrum g = gramSpectrum(A, tau);
  if (relativeError) *relativeError = g.relativeError;
  return static_cast<int>(g.k);
}

PcaFactor truncatedPca(const Eigen::MatrixXf& A, float tau) {
  checkTau(tau, "truncatedPca");
  checkFinite(A, "truncatedPca");
  const Eigen::Index m = A.rows(), n = A.cols();
  PcaFactor f;
  f.U.resize(m, 0);
  f.C.resize(0, n);
  const GramSpectrum g = gramSpectrum(A, tau);
  const bool tall = g.tall;
  const Eigen::Index p = g.p, k = g.k;
  const std::vector<double>& lambda = g.lambda;
  f.relativeError = g.relativeError;
  if (k == 0) return f;
  Eigen::MatrixXd Vk(p, k);
  Eigen::VectorXd sigma(k);
  for (Eigen::Index i = 0; i < k; ++i) {
    Vk.col(i) = g.vectors.col(p - 1 - i);
    sigma[i] = std::sqrt(lambda[i]);
  }
  if (tall) {  // U = A V_k Σ⁻¹,  C = Σ V_kᵀ
    const Eigen::MatrixXd W = Vk * sigma.cwiseInverse().asDiagonal();
    f.U.resize(m, k);
    for (Eigen::Index r0 = 0; r0 < m; r0 += kBlock) {
      const Eigen::Index nb = std::min(kBlock, m - r0);
      f.U.middleRows(r0, nb) = (A.middleRows(r0, nb).cast<double>() * W).cast<float>();
    }
    f.C = (sigma.asDiagonal() * Vk.transpose()).cast<float>();
  } else {  // U = U_k (eigenvectors of AAᵀ),  C = U_kᵀ A
    f.U = Vk.cast<float>();
    f.C.resize(k, n);
    for (Eigen::Index c0 = 0; c0 < n; c0 += kBlock) {
      const Eigen::Index nb = std::min(kBlock, n - c0);
      f.C.middleCols(c0, nb) = (Vk.transpose() * A.middleCols(c0, nb).cast<double>()).cast<float>();
    }
  }
  return f;
}

namespace {

/// Σ_r U_r C_r scattered to the region's rows; PCA is the one-region case with the identity row map.
class RegionPcaOperator final : public BlendshapeOperator {
 public:
  RegionPcaOperator(std::string name, Eigen::Index rows, Eigen::Index cols, std::vector<std::vector<int>> vertices,
                    std::vector<PcaFactor> factors, bool identityMap)
      : name_(std::move(name)), rows_(rows), cols_(cols), vertices_(std::move(vertices)), factors_(std::move(factors)),
        identityMap_(identityMap) {
    constexpr Eigen::Index chunk = 3 * 1024;
    for (int r = 0; r < static_cast<int>(factors_.size()); ++r) {
      const Eigen::Index m = factors_[r].U.rows();
      if (factors_[r].rank() == 0) continue;
      for (Eigen::Index r0 = 0; r0 < m; r0 += chunk) tasks_.push_back({r, r0, std::min(chunk, m - r0)});
    }
    slot_.assign(static_cast<std::size_t>(rows_ / 3), {-1, -1});
    for (int r = 0; r < static_cast<int>(vertices_.size()); ++r)
      for (int i = 0; i < static_cast<int>(vertices_[r].size()); ++i) slot_[vertices_[r][i]] = {r, i};
  }
  std::string name() const override { return name_; }
  Eigen::Index nRows() const override { return rows_; }
  Eigen::Index nCols() const override { return cols_; }
  std::size_t storageBytes() const override {
    std::size_t floats = 0;
    for (const auto& f : factors_) floats += static_cast<std::size_t>(f.U.size() + f.C.size());
    return floats * sizeof(float) + (identityMap_ ? 0 : static_cast<std::size_t>(rows_ / 3) * sizeof(int));
  }
  void apply(const float* w, float* d) const override {
    const Eigen::Map<const Eigen::VectorXf> wv(w, cols_);
    std::vector<Eigen::VectorXf> c(factors_.size());
    for (std::size_t r = 0; r < factors_.size(); ++r) c[r] = factors_[r].C * wv;
    if (!identityMap_) std::fill(d, d + rows_, 0.0f);  // vertices in no region (none when built from a partition)
#pragma omp parallel for schedule(static)
    for (std::size_t t = 0; t < tasks_.size(); ++t) {
      const RowTask& task = tasks_[t];
      const Eigen::MatrixXf& U = factors_[task.region].U;
      if (identityMap_) {
        Eigen::Map<Eigen::VectorXf>(d + task.r0, task.n).noalias() = U.middleRows(task.r0, task.n) * c[task.region];
      } else {
        const Eigen::VectorXf y = U.middleRows(task.r0, task.n) * c[task.region];
        const std::vector<int>& vs = vertices_[task.region];
        for (Eigen::Index i = 0; i < task.n; ++i) {
          const Eigen::Index row = task.r0 + i;
          d[3 * static_cast<Eigen::Index>(vs[row / 3]) + row % 3] = y[i];
        }
      }
    }
    if (identityMap_ && tasks_.empty()) std::fill(d, d + rows_, 0.0f);
  }
  Eigen::MatrixXf vertexRows(const std::vector<int>& vertices) const override {
    const Eigen::Index nv = rows_ / 3;
    for (int v : vertices)
      if (v < 0 || v >= nv)
        throw InvalidInput(name_ + ": vertexRows: vertex index: expected 0.." + std::to_string(nv - 1) + ", got " +
                           std::to_string(v));
    Eigen::MatrixXf out = Eigen::MatrixXf::Zero(3 * static_cast<Eigen::Index>(vertices.size()), cols_);
    for (std::size_t i = 0; i < vertices.size(); ++i) {
      const auto [r, s] = slot_[vertices[i]];
      if (r < 0 || factors_[r].rank() == 0) continue;
      out.middleRows(3 * i, 3) = factors_[r].U.middleRows(3 * s, 3) * factors_[r].C;
    }
    return out;
  }

  const std::vector<PcaFactor>& factors() const { return factors_; }

 private:
  std::string name_;
  Eigen::Index rows_, cols_;
  std::vector<std::vector<int>> vertices_;  ///< per region: its vertices (region row 3i+c = vertex vertices[i], c)
  std::vector<PcaFactor> factors_;          ///< per region
  bool identityMap_;                        ///< one region holding all vertices in order (plain PCA)
  std::vector<RowTask> tasks_;
  std::vector<std::pair<int, int>> slot_;   ///< per vertex: (region, index in region)
};

}  // namespace

std::unique_ptr<BlendshapeOperator> makePcaOperator(const Eigen::MatrixXf& B, float tau) {
  checkTau(tau, "makePcaOperator");
  if (B.rows() % 3 != 0)
    throw InvalidInput("makePcaOperator: B: expected 3V rows (xyz per vertex), got " + std::to_string(B.rows()));
  checkFinite(B, "makePcaOperator");
  std::vector<int> all(static_cast<std::size_t>(B.rows() / 3));
  for (std::size_t v = 0; v < all.size(); ++v) all[v] = static_cast<int>(v);
  std::vector<PcaFactor> f;
  f.push_back(truncatedPca(B, tau));
  return std::make_unique<RegionPcaOperator>("pca", B.rows(), B.cols(), std::vector<std::vector<int>>{std::move(all)},
                                             std::move(f), true);
}

std::unique_ptr<BlendshapeOperator> makeLocalPcaOperator(const Eigen::MatrixXf& B, const std::vector<int>& vertexRegion,
                                                         int nRegions, float tau) {
  checkTau(tau, "makeLocalPcaOperator");
  if (B.rows() % 3 != 0)
    throw InvalidInput("makeLocalPcaOperator: B: expected 3V rows (xyz per vertex), got " + std::to_string(B.rows()));
  const Eigen::Index nv = B.rows() / 3;
  if (static_cast<Eigen::Index>(vertexRegion.size()) != nv)
    throw InvalidInput("makeLocalPcaOperator: vertexRegion: expected " + std::to_string(nv) + " entries (one per vertex), got " +
                       std::to_string(vertexRegion.size()));
  if (nRegions < 1) throw InvalidInput("makeLocalPcaOperator: nRegions: expected >= 1, got " + std::to_string(nRegions));
  std::vector<std::vector<int>> vertices(static_cast<std::size_t>(nRegions));
  for (Eigen::Index v = 0; v < nv; ++v) {
    const int r = vertexRegion[v];
    if (r < 0 || r >= nRegions)
      throw InvalidInput("makeLocalPcaOperator: vertexRegion[" + std::to_string(v) + "]: expected 0.." +
                         std::to_string(nRegions - 1) + ", got " + std::to_string(r));
    vertices[r].push_back(static_cast<int>(v));
  }
  checkFinite(B, "makeLocalPcaOperator");
  std::vector<PcaFactor> factors;
  for (int r = 0; r < nRegions; ++r) {
    Eigen::MatrixXf Ar(3 * static_cast<Eigen::Index>(vertices[r].size()), B.cols());
    for (std::size_t i = 0; i < vertices[r].size(); ++i) Ar.middleRows(3 * i, 3) = B.middleRows(3 * vertices[r][i], 3);
    factors.push_back(truncatedPca(Ar, tau));
  }
  return std::make_unique<RegionPcaOperator>("local-pca", B.rows(), B.cols(), std::move(vertices), std::move(factors),
                                             false);
}

std::vector<int> localPcaRanks(const BlendshapeOperator& op) {
  std::vector<int> ranks;
  if (const auto* p = dynamic_cast<const RegionPcaOperator*>(&op); p && op.name() == "local-pca")
    for (const auto& f : p->factors()) ranks.push_back(f.rank());
  return ranks;
}

int pcaRank(const BlendshapeOperator& op) {
  if (const auto* p = dynamic_cast<const RegionPcaOperator*>(&op); p && op.name() == "pca") return p->factors()[0].rank();
  return -1;
}

}  // namespace fplay::core
