// banded_householder.cpp — U = G C with banded reflectors (Irving 2011, arXiv:1108.5822); see the header for the
// derivation. Factorization runs in double and rounds the reflectors to float once; the apply kernels are the
// allocation-free float versions the HSS matvec calls.
#include "core/banded_householder.h"

#include <Eigen/Householder>
#include <Eigen/QR>
#include <cmath>
#include <string>
#include <vector>

#include "core/error.h"

namespace fplay::core {

namespace {

// x = Gᵀ y in double for an m x n banded G (v float, tau float); `z` is a working copy of y (m entries).
void applyTDouble(int m, int n, const Eigen::MatrixXf& v, const Eigen::VectorXf& tau, Eigen::VectorXd& z) {
  const int w = m - n;
  for (int i = 0; i < n; ++i) {
    const double t = tau[i];
    if (t == 0.0) continue;
    double s = z[i];
    for (int r = 0; r < w; ++r) s += static_cast<double>(v(r, i)) * z[i + 1 + r];
    s *= t;
    z[i] -= s;
    for (int r = 0; r < w; ++r) z[i + 1 + r] -= s * static_cast<double>(v(r, i));
  }
}

}  // namespace

BandedFactor bandedHouseholder(const Eigen::MatrixXf& U) {
  const int m = static_cast<int>(U.rows()), n = static_cast<int>(U.cols());
  if (m < n)
    throw InvalidInput("bandedHouseholder: U: expected m >= n (a basis), got " + std::to_string(m) + "x" +
                       std::to_string(n));
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < m; ++i)
      if (!std::isfinite(U(i, j)))
        throw InvalidInput("bandedHouseholder: U: expected finite values, got " + std::to_string(U(i, j)) +
                           " at (" + std::to_string(i) + ", " + std::to_string(j) + ")");
  const int w = m - n;  // band tail length
  BandedFactor f;
  f.v.setZero(w, n);
  f.tau.setZero(n);
  if (n == 0) {
    f.C.resize(0, 0);
    return f;
  }

  // 1-2. Rotate by 180° and make the top n x n block lower triangular by an orthogonal column transform:
  // Ũ(0:n,:)ᵀ = Q1 R1 (Householder QR)  =>  W̃ = Ũ Q1 has top block R1ᵀ (lower triangular).
  const Eigen::MatrixXd Ut = U.cast<double>().reverse();
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(Ut.topRows(n).transpose());
  Eigen::MatrixXd WtT = Ut.transpose();  // n x m
  WtT.applyOnTheLeft(qr.householderQ().adjoint());
  Eigen::MatrixXd Wt = WtT.transpose();  // m x n
  Wt.topRows(n).triangularView<Eigen::StrictlyUpper>().setZero();
  // 3. Rotate back: W(r, j) = 0 for r > j + w. Banded Householder QR of W.
  Eigen::MatrixXd W = Wt.reverse();
  for (int i = 0; i < n; ++i) {
    const double alpha = W(i, i);
    double sigma = 0.0;
    for (int r = 1; r <= w; ++r) sigma += W(i + r, i) * W(i + r, i);
    if (sigma == 0.0) continue;  // already reduced: H_i = I (tau_i = 0, tail 0)
    const double beta = -std::copysign(std::sqrt(alpha * alpha + sigma), alpha);
    double vv = 1.0;
    for (int r = 1; r <= w; ++r) {
      const float e = static_cast<float>(W(i + r, i) / (alpha - beta));
      f.v(r - 1, i) = e;
      vv += static_cast<double>(e) * e;
    }
    // tau from the rounded tail, so that each stored H_i is orthogonal to float precision.
    const double t = 2.0 / vv;
    f.tau[i] = static_cast<float>(t);
    for (int j = i + 1; j < n; ++j) {
      double s = W(i, j);
      for (int r = 1; r <= w; ++r) s += static_cast<double>(f.v(r - 1, i)) * W(i + r, j);
      s *= static_cast<double>(f.tau[i]);
      W(i, j) -= s;
      for (int r = 1; r <= w; ++r) W(i + r, j) -= s * static_cast<double>(f.v(r - 1, i));
    }
  }
  // 4. C = Gᵀ U.
  f.C.resize(n, n);
  Eigen::VectorXd z(m);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < m; ++i) z[i] = U(i, j);  // (element loop: GCC 12 -Wuse-after-free false positive on resize)
    applyTDouble(m, n, f.v, f.tau, z);
    f.C.col(j) = z.head(n).cast<float>();
  }
  return f;
}

// ---- hot path --------------------------------------------------------------------------------------------------

void bandedApply(int m, int n, const float* v, const float* tau, const float* x, float* y) {
  const int w = m - n;
  for (int i = 0; i < n; ++i) y[i] = x[i];
  for (int i = n; i < m; ++i) y[i] = 0.0f;
  using CMap = Eigen::Map<const Eigen::VectorXf>;
  using Map = Eigen::Map<Eigen::VectorXf>;
  for (int i = n - 1; i >= 0; --i) {
    const float t = tau[i];
    if (t == 0.0f) continue;
    const CMap vi(v + static_cast<std::ptrdiff_t>(i) * w, w);
    Map yi(y + i + 1, w);
    const float s = t * (y[i] + vi.dot(yi));
    y[i] -= s;
    yi -= s * vi;
  }
}

void bandedApplyT(int m, int n, const float* v, const float* tau, const float* y, float* x, float* work) {
  const int w = m - n;
  if (work != y)
    for (int i = 0; i < m; ++i) work[i] = y[i];
  using CMap = Eigen::Map<const Eigen::VectorXf>;
  using Map = Eigen::Map<Eigen::VectorXf>;
  for (int i = 0; i < n; ++i) {
    const float t = tau[i];
    if (t != 0.0f) {
      const CMap vi(v + static_cast<std::ptrdiff_t>(i) * w, w);
      Map zi(work + i + 1, w);
      const float s = t * (work[i] + vi.dot(zi));
      work[i] -= s;
      zi -= s * vi;
    }
    x[i] = work[i];
  }
}

void bandedApplyT(int m, int n, const float* v, const float* tau, const float* y, float* x) {
  thread_local std::vector<float> work;
  if (work.size() < static_cast<std::size_t>(m)) work.resize(static_cast<std::size_t>(m));
  bandedApplyT(m, n, v, tau, y, x, work.data());
}

// ---- Eigen wrappers --------------------------------------------------------------------------------------------

namespace {
void checkRows(const char* fn, const char* arg, Eigen::Index got, int expected) {
  if (got != expected)
    throw InvalidInput(std::string(fn) + ": " + arg + ": expected " + std::to_string(expected) + " rows, got " +
                       std::to_string(got));
}
}  // namespace

Eigen::MatrixXf bandedApply(const BandedFactor& f, const Eigen::MatrixXf& X) {
  checkRows("bandedApply", "X", X.rows(), f.n());
  Eigen::MatrixXf Y(f.m(), X.cols());
  for (Eigen::Index j = 0; j < X.cols(); ++j)
    bandedApply(f.m(), f.n(), f.v.data(), f.tau.data(), X.col(j).data(), Y.col(j).data());
  return Y;
}

Eigen::MatrixXf bandedApplyT(const BandedFactor& f, const Eigen::MatrixXf& Y) {
  checkRows("bandedApplyT", "Y", Y.rows(), f.m());
  Eigen::MatrixXf X(f.n(), Y.cols());
  std::vector<float> work(static_cast<std::size_t>(f.m()));
  for (Eigen::Index j = 0; j < Y.cols(); ++j)
    bandedApplyT(f.m(), f.n(), f.v.data(), f.tau.data(), Y.col(j).data(), X.col(j).data(), work.data());
  return X;
}

Eigen::MatrixXf bandedDense(const BandedFactor& f) {
  return bandedApply(f, Eigen::MatrixXf::Identity(f.n(), f.n()));
}

Eigen::MatrixXf bandedDense(const HssMatrix& H, const BandedBlock& b) {
  Eigen::MatrixXf G(b.m, b.n);
  Eigen::VectorXf e = Eigen::VectorXf::Zero(b.n);
  for (int j = 0; j < b.n; ++j) {
    e.setZero();
    e[j] = 1.0f;
    bandedApply(H, b, e.data(), G.col(j).data());
  }
  return G;
}

void bandedApply(const HssMatrix& H, const BandedBlock& b, const float* x, float* y) {
  if (b.v.precision != Precision::F32) {  // a half tail (hss_precision.h): decoded, the taus are float32
    const Eigen::MatrixXf v = H.decode(b.v);
    bandedApply(b.m, b.n, v.data(), H.arena() + b.tau.offset, x, y);
    return;
  }
  bandedApply(b.m, b.n, H.arena() + b.v.offset, H.arena() + b.tau.offset, x, y);
}

void bandedApplyT(const HssMatrix& H, const BandedBlock& b, const float* y, float* x, float* work) {
  if (b.v.precision != Precision::F32) {
    const Eigen::MatrixXf v = H.decode(b.v);
    bandedApplyT(b.m, b.n, v.data(), H.arena() + b.tau.offset, y, x, work);
    return;
  }
  bandedApplyT(b.m, b.n, H.arena() + b.v.offset, H.arena() + b.tau.offset, y, x, work);
}

BandedBlock appendBanded(HssMatrix& H, const BandedFactor& f) {
  BandedBlock b;
  b.m = f.m();
  b.n = f.n();
  b.v = H.append(f.v);
  b.tau = H.append(f.tau);
  return b;
}

}  // namespace fplay::core
