// sparse_operators.cpp — CSR, vertex-block, fp16 vertex-block and active-column operators (sparse_operators.h).
//
// [SECTION] validation helpers   [SECTION] CSR   [SECTION] vertex blocks
// [SECTION] fp16 vertex blocks   [SECTION] active columns
#include "core/sparse_operators.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/half_float.h"

namespace fplay::core {
namespace {

// ---- [SECTION] validation helpers --------------------------------------------------------------------------------

void checkInput(const Eigen::MatrixXf& B, float eps, const char* who) {
  if (B.rows() % 3 != 0)
    throw InvalidInput(std::string(who) + ": B: expected 3V rows (xyz per vertex), got " + std::to_string(B.rows()));
  if (!(eps >= 0.0f) || !std::isfinite(eps))
    throw InvalidInput(std::string(who) + ": eps: expected a finite value >= 0, got " + std::to_string(eps));
  for (Eigen::Index j = 0; j < B.cols(); ++j)
    for (Eigen::Index i = 0; i < B.rows(); ++i)
      if (!std::isfinite(B(i, j)))
        throw InvalidInput(std::string(who) + ": B: expected finite values, got " + std::to_string(B(i, j)) +
                           " at row " + std::to_string(i) + ", column " + std::to_string(j));
}

void checkVertices(const std::vector<int>& vertices, Eigen::Index nv, const std::string& who) {
  for (int v : vertices)
    if (v < 0 || v >= nv)
      throw InvalidInput(who + ": vertexRows: vertex index: expected 0.." + std::to_string(nv - 1) + ", got " +
                         std::to_string(v));
}

void checkBatch(int k, const std::string& who) {
  if (k < 0) throw InvalidInput(who + ": applyBatch: k: expected >= 0, got " + std::to_string(k));
}

}  // namespace

namespace {

// ---- [SECTION] CSR -----------------------------------------------------------------------------------------------

class CsrOperator final : public BlendshapeOperator {
 public:
  CsrOperator(const Eigen::MatrixXf& B, float eps) : rows_(B.rows()), cols_(B.cols()) {
    rowPtr_.assign(static_cast<std::size_t>(rows_) + 1, 0);
    std::vector<int> count(static_cast<std::size_t>(rows_), 0);
    for (Eigen::Index j = 0; j < cols_; ++j)
      for (Eigen::Index i = 0; i < rows_; ++i)
        if (std::fabs(B(i, j)) > eps && B(i, j) != 0.0f) ++count[i];
    for (Eigen::Index i = 0; i < rows_; ++i) rowPtr_[i + 1] = rowPtr_[i] + count[i];
    col_.resize(static_cast<std::size_t>(rowPtr_.back()));
    val_.resize(col_.size());
    std::vector<int> fill(rowPtr_.begin(), rowPtr_.end() - 1);
    for (Eigen::Index j = 0; j < cols_; ++j)  // column-major sweep: entries of each row come in column order
      for (Eigen::Index i = 0; i < rows_; ++i)
        if (std::fabs(B(i, j)) > eps && B(i, j) != 0.0f) {
          col_[fill[i]] = static_cast<int>(j);
          val_[fill[i]++] = B(i, j);
        }
  }
  std::string name() const override { return "csr"; }
  Eigen::Index nRows() const override { return rows_; }
  Eigen::Index nCols() const override { return cols_; }
  std::size_t storageBytes() const override {
    return val_.size() * (sizeof(float) + sizeof(int)) + rowPtr_.size() * sizeof(int);
  }
  void apply(const float* w, float* d) const override {
#pragma omp parallel for schedule(static)
    for (Eigen::Index i = 0; i < rows_; ++i) {
      float acc = 0.0f;
      for (int e = rowPtr_[i]; e < rowPtr_[i + 1]; ++e) acc += val_[e] * w[col_[e]];
      d[i] = acc;
    }
  }
  void applyBatch(const float* W, int k, float* D) const override {
    checkBatch(k, name());
#pragma omp parallel for schedule(static)
    for (Eigen::Index i = 0; i < rows_; ++i)
      for (int b = 0; b < k; ++b) {
        const float* w = W + static_cast<std::size_t>(b) * cols_;
        float acc = 0.0f;
        for (int e = rowPtr_[i]; e < rowPtr_[i + 1]; ++e) acc += val_[e] * w[col_[e]];
        D[static_cast<std::size_t>(b) * rows_ + i] = acc;
      }
  }
  Eigen::MatrixXf vertexRows(const std::vector<int>& vertices) const override {
    checkVertices(vertices, rows_ / 3, name());
    Eigen::MatrixXf out = Eigen::MatrixXf::Zero(3 * static_cast<Eigen::Index>(vertices.size()), cols_);
    for (std::size_t n = 0; n < vertices.size(); ++n)
      for (int c = 0; c < 3; ++c) {
        const Eigen::Index i = 3 * static_cast<Eigen::Index>(vertices[n]) + c;
        for (int e = rowPtr_[i]; e < rowPtr_[i + 1]; ++e) out(3 * n + c, col_[e]) = val_[e];
      }
    return out;
  }

 private:
  Eigen::Index rows_, cols_;
  std::vector<int> rowPtr_;  ///< 3V+1
  std::vector<int> col_;     ///< nnz
  std::vector<float> val_;   ///< nnz
};

// ---- [SECTION] vertex blocks -------------------------------------------------------------------------------------

/// Block-row structure shared by the fp32 and fp16 forms: for vertex v, blocks ptr[v] .. ptr[v+1]-1.
struct BlockPattern {
  std::vector<int> ptr;   ///< V+1
  std::vector<int> col;   ///< nb, column of each block, increasing within a vertex
};

BlockPattern blockPattern(const Eigen::MatrixXf& B, float eps) {
  const Eigen::Index nv = B.rows() / 3;
  BlockPattern p;
  p.ptr.assign(static_cast<std::size_t>(nv) + 1, 0);
  std::vector<std::vector<int>> cols(static_cast<std::size_t>(nv));
  for (Eigen::Index j = 0; j < B.cols(); ++j)
    for (Eigen::Index v = 0; v < nv; ++v) {
      const float a = std::max({std::fabs(B(3 * v, j)), std::fabs(B(3 * v + 1, j)), std::fabs(B(3 * v + 2, j))});
      if (a > eps && a != 0.0f) cols[v].push_back(static_cast<int>(j));
    }
  for (Eigen::Index v = 0; v < nv; ++v) p.ptr[v + 1] = p.ptr[v] + static_cast<int>(cols[v].size());
  p.col.reserve(static_cast<std::size_t>(p.ptr.back()));
  for (auto& c : cols) p.col.insert(p.col.end(), c.begin(), c.end());
  return p;
}

/// d(v) = Σ_e w[col[e]] · b_e over vertex v's blocks e = e0 .. e1-1, b_e = the 3 floats at vals + 3 (e − e0)
/// (vblock's values, or the fp16 form's decoded scratch). One accumulation order for every form and batch.
template <class Col>
inline void blockRowProduct(int e0, int e1, const Col* col, const float* vals, const float* w, float* d) {
  float x = 0, y = 0, z = 0;
  for (int e = e0; e < e1; ++e) {
    const float s = w[col[e]];
    const float* b = vals + 3 * static_cast<std::size_t>(e - e0);
    x += s * b[0];
    y += s * b[1];
    z += s * b[2];
  }
  d[0] = x;
  d[1] = y;
  d[2] = z;
}

class VertexBlockOperator final : public BlendshapeOperator {
 public:
  VertexBlockOperator(const Eigen::MatrixXf& B, float eps) : rows_(B.rows()), cols_(B.cols()) {
    BlockPattern p = blockPattern(B, eps);
    ptr_ = std::move(p.ptr);
    col_ = std::move(p.col);
    val_.resize(3 * col_.size());
    const Eigen::Index nv = rows_ / 3;
    for (Eigen::Index v = 0; v < nv; ++v)
      for (int e = ptr_[v]; e < ptr_[v + 1]; ++e)
        for (int c = 0; c < 3; ++c) val_[3 * static_cast<std::size_t>(e) + c] = B(3 * v + c, col_[e]);
  }
  std::string name() const override { return "vblock"; }
  Eigen::Index nRows() const override { return rows_; }
  Eigen::Index nCols() const override { return cols_; }
  std::size_t storageBytes() const override {
    return col_.size() * (3 * sizeof(float) + sizeof(int)) + ptr_.size() * sizeof(int);
  }
  void apply(const float* w, float* d) const override {
    const Eigen::Index nv = rows_ / 3;
#pragma omp parallel for schedule(static)
    for (Eigen::Index v = 0; v < nv; ++v)
      blockRowProduct(ptr_[v], ptr_[v + 1], col_.data(), val_.data() + 3 * static_cast<std::size_t>(ptr_[v]), w,
                      d + 3 * v);
  }
  void applyBatch(const float* W, int k, float* D) const override {
    checkBatch(k, name());
    const Eigen::Index nv = rows_ / 3;
#pragma omp parallel for schedule(static)
    for (Eigen::Index v = 0; v < nv; ++v)
      for (int b = 0; b < k; ++b)
        blockRowProduct(ptr_[v], ptr_[v + 1], col_.data(), val_.data() + 3 * static_cast<std::size_t>(ptr_[v]),
                        W + static_cast<std::size_t>(b) * cols_, D + static_cast<std::size_t>(b) * rows_ + 3 * v);
  }
  Eigen::MatrixXf vertexRows(const std::vector<int>& vertices) const override {
    checkVertices(vertices, rows_ / 3, name());
    Eigen::MatrixXf out = Eigen::MatrixXf::Zero(3 * static_cast<Eigen::Index>(vertices.size()), cols_);
    for (std::size_t n = 0; n < vertices.size(); ++n)
      for (int e = ptr_[vertices[n]]; e < ptr_[vertices[n] + 1]; ++e)
        for (int c = 0; c < 3; ++c) out(3 * n + c, col_[e]) = val_[3 * static_cast<std::size_t>(e) + c];
    return out;
  }

 private:
  Eigen::Index rows_, cols_;
  std::vector<int> ptr_;    ///< V+1
  std::vector<int> col_;    ///< nb
  std::vector<float> val_;  ///< 3 nb, block e at 3e..3e+2 (x, y, z)
};

// ---- [SECTION] fp16 vertex blocks --------------------------------------------------------------------------------

class VertexBlockFp16Operator final : public BlendshapeOperator {
 public:
  VertexBlockFp16Operator(const Eigen::MatrixXf& B, float eps) : rows_(B.rows()), cols_(B.cols()) {
    BlockPattern p = blockPattern(B, eps);
    ptr_ = std::move(p.ptr);
    col_.assign(p.col.begin(), p.col.end());
    scale_.resize(static_cast<std::size_t>(cols_));
    for (Eigen::Index j = 0; j < cols_; ++j) {
      const float m = B.col(j).cwiseAbs().maxCoeff();
      scale_[j] = m > 0.0f ? m : 1.0f;
    }
    val_.resize(3 * col_.size());
    const Eigen::Index nv = rows_ / 3;
    for (Eigen::Index v = 0; v < nv; ++v)
      for (int e = ptr_[v]; e < ptr_[v + 1]; ++e)
        for (int c = 0; c < 3; ++c) {
          const float y = B(3 * v + c, col_[e]) / scale_[col_[e]];
          val_[3 * static_cast<std::size_t>(e) + c] = std::fabs(y) < 6.103515625e-05f ? std::uint16_t(0) : floatToHalf(y);
        }
  }
  std::string name() const override { return "vblock-fp16"; }
  Eigen::Index nRows() const override { return rows_; }
  Eigen::Index nCols() const override { return cols_; }
  std::size_t storageBytes() const override {
    return col_.size() * (3 * sizeof(std::uint16_t) + sizeof(std::uint16_t)) + ptr_.size() * sizeof(int) +
           scale_.size() * sizeof(float);
  }
  void apply(const float* w, float* d) const override { applyScaled(scaled(w, 1), 1, d); }
  void applyBatch(const float* W, int k, float* D) const override {
    checkBatch(k, name());
    if (k > 0) applyScaled(scaled(W, k), k, D);
  }
  Eigen::MatrixXf vertexRows(const std::vector<int>& vertices) const override {
    checkVertices(vertices, rows_ / 3, name());
    Eigen::MatrixXf out = Eigen::MatrixXf::Zero(3 * static_cast<Eigen::Index>(vertices.size()), cols_);
    for (std::size_t n = 0; n < vertices.size(); ++n)
      for (int e = ptr_[vertices[n]]; e < ptr_[vertices[n] + 1]; ++e)
        for (int c = 0; c < 3; ++c)
          out(3 * n + c, col_[e]) = halfToFloat(val_[3 * static_cast<std::size_t>(e) + c]) * scale_[col_[e]];
    return out;
  }

 private:
  /// WS = diag(s) W for k columns of W, in this thread's scratch (valid until its next call on this thread).
  const float* scaled(const float* W, int k) const {
    thread_local std::vector<float> ws;
    const std::size_t T = static_cast<std::size_t>(cols_);
    ws.resize(T * static_cast<std::size_t>(k));
    for (std::size_t b = 0; b < static_cast<std::size_t>(k); ++b)
      for (std::size_t j = 0; j < T; ++j) ws[b * T + j] = W[b * T + j] * scale_[j];
    return ws.data();
  }
  /// D = B̂ WS for k columns of WS = diag(s) W: the values of kChunk vertices at a time decoded in bulk once per
  /// batch (decodeHalf: F16C / AVX-512 where the CPU has them) into per-thread scratch that lives as long as the
  /// thread (no allocation once grown), then the same 3-vector loop as vblock for each of the k columns.
  void applyScaled(const float* WS, int k, float* D) const {
    constexpr Eigen::Index kChunk = 32;
    const Eigen::Index nv = rows_ / 3, nChunks = (nv + kChunk - 1) / kChunk;
#pragma omp parallel
    {
      thread_local std::vector<float> buf;
#pragma omp for schedule(static)
      for (Eigen::Index c = 0; c < nChunks; ++c) {
        const Eigen::Index v0 = c * kChunk, v1 = std::min(nv, v0 + kChunk);
        const std::size_t e0 = static_cast<std::size_t>(ptr_[v0]), e1 = static_cast<std::size_t>(ptr_[v1]);
        if (buf.size() < 3 * (e1 - e0)) buf.resize(3 * (e1 - e0));
        decodeHalf(val_.data() + 3 * e0, buf.data(), 3 * (e1 - e0));
        for (int b = 0; b < k; ++b) {
          const float* ws = WS + static_cast<std::size_t>(b) * static_cast<std::size_t>(cols_);
          float* d = D + static_cast<std::size_t>(b) * static_cast<std::size_t>(rows_);
          for (Eigen::Index v = v0; v < v1; ++v)
            blockRowProduct(ptr_[v], ptr_[v + 1], col_.data(),
                            buf.data() + 3 * (static_cast<std::size_t>(ptr_[v]) - e0), ws, d + 3 * v);
        }
      }
    }
  }

  Eigen::Index rows_, cols_;
  std::vector<int> ptr_;             ///< V+1
  std::vector<std::uint16_t> col_;   ///< nb
  std::vector<std::uint16_t> val_;   ///< 3 nb halves of B_ij / s_j
  std::vector<float> scale_;         ///< T column scales s_j
};

// ---- [SECTION] active columns ------------------------------------------------------------------------------------

class ActiveDenseOperator final : public BlendshapeOperator {
 public:
  explicit ActiveDenseOperator(const Eigen::MatrixXf& B) : B_(B) {}
  std::string name() const override { return "active-dense"; }
  Eigen::Index nRows() const override { return B_.rows(); }
  Eigen::Index nCols() const override { return B_.cols(); }
  std::size_t storageBytes() const override { return static_cast<std::size_t>(B_.size()) * sizeof(float); }
  void apply(const float* w, float* d) const override {
    std::vector<int> active;
    for (Eigen::Index j = 0; j < B_.cols(); ++j)
      if (w[j] != 0.0f) active.push_back(static_cast<int>(j));
    const Eigen::Index m = B_.rows();
    constexpr Eigen::Index chunk = 4096;  // rows per task: the chunk of d stays in L1/L2 while columns stream by
    const Eigen::Index nChunks = (m + chunk - 1) / chunk;
#pragma omp parallel for schedule(static)
    for (Eigen::Index c = 0; c < nChunks; ++c) {
      const Eigen::Index r0 = c * chunk, n = std::min(chunk, m - r0);
      Eigen::Map<Eigen::VectorXf> dc(d + r0, n);
      dc.setZero();
      for (int j : active) dc.noalias() += w[j] * B_.col(j).segment(r0, n);
    }
  }
  Eigen::MatrixXf vertexRows(const std::vector<int>& vertices) const override {
    checkVertices(vertices, B_.rows() / 3, name());
    Eigen::MatrixXf out(3 * static_cast<Eigen::Index>(vertices.size()), B_.cols());
    for (std::size_t n = 0; n < vertices.size(); ++n) out.middleRows(3 * n, 3) = B_.middleRows(3 * vertices[n], 3);
    return out;
  }

 private:
  Eigen::MatrixXf B_;
};

}  // namespace

std::unique_ptr<BlendshapeOperator> makeCsrOperator(const Eigen::MatrixXf& B, float eps) {
  checkInput(B, eps, "makeCsrOperator");
  if (B.size() > 0 && (B.array() != 0.0f).count() > 0x7fffffff)
    throw InvalidInput("makeCsrOperator: B: expected < 2^31 nonzeros");
  return std::make_unique<CsrOperator>(B, eps);
}

std::unique_ptr<BlendshapeOperator> makeVertexBlockOperator(const Eigen::MatrixXf& B, float eps) {
  checkInput(B, eps, "makeVertexBlockOperator");
  return std::make_unique<VertexBlockOperator>(B, eps);
}

std::unique_ptr<BlendshapeOperator> makeVertexBlockFp16Operator(const Eigen::MatrixXf& B, float eps) {
  checkInput(B, eps, "makeVertexBlockFp16Operator");
  if (B.cols() > 65535)
    throw InvalidInput("makeVertexBlockFp16Operator: B: expected <= 65535 columns (uint16 indices), got " +
                       std::to_string(B.cols()));
  return std::make_unique<VertexBlockFp16Operator>(B, eps);
}

std::unique_ptr<BlendshapeOperator> makeActiveDenseOperator(const Eigen::MatrixXf& B) {
  checkInput(B, 0.0f, "makeActiveDenseOperator");
  return std::make_unique<ActiveDenseOperator>(B);
}

}  // namespace fplay::core
