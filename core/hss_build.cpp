// hss_build.cpp — dense B → HSS with nested bases (paper 3.2; Xia et al. 2010 "compress block rows, then the
// block columns of what the row bases see"), then the optional banded Householder form (Irving 2011).
// Index: [options] [truncated bases] [tree] [compression] [banded] [arena]
//
// Per level l = L..1 (all nodes of a level in parallel):
//   U side  leaf k:  U_k = left basis of A(r_k, ~c_k);                Ũ_k = U_kᵀ A(r_k, :)          (ku_k x T)
//           inner p: U_p = left basis of [Ũ_a; Ũ_b](:, ~c_p);          Ũ_p = U_pᵀ [Ũ_a; Ũ_b]
//   V side  leaf k:  V_k = right basis of A(~r_k, c_k)                (exact: |c_k| is small)
//           inner p: V_p = right basis of [Ũ_j(:, c_p) for the other nodes j of level l] · diag(V̂_a, V̂_b)
//   couplings at inner p: B01 = Ũ_a(:, c_b) V̂_b, B10 = Ũ_b(:, c_a) V̂_a   (so H(r_a,c_b) = Π_a A(r_a,c_b) Ψ_b)
// Every basis keeps σ_i > τ_eff σ_1 of its block, τ_eff = max(τ, 2^-23). Bases come from a double-precision Gram
// matrix on the smaller side (SelfAdjointEigenSolver), made orthonormal by a QR when taken from the wide side.
#include "core/hss_build.h"

#include <omp.h>

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "core/banded_householder.h"
#include "core/error.h"

namespace fplay::core {

// ---- [options] ------------------------------------------------------------------------------------------------

int hssLeafVertices(BandedMode banded) { return banded == BandedMode::All ? 16 : 256; }

int hssLevels(int nVertices, int nTargets, BandedMode banded) {
  if (nVertices < 2 || nTargets < 2) return 0;
  const int leaf = hssLeafVertices(banded);
  int L = 0;
  while (L < 30 && (static_cast<long long>(leaf) << (L + 1)) <= nVertices) ++L;  // floor(log2(V / leaf))
  return std::max(L, 1);
}

BandedMode parseBandedMode(const std::string& name) {
  if (name == "none") return BandedMode::None;
  if (name == "all") return BandedMode::All;
  if (name == "transfer") return BandedMode::TransferOnly;
  throw InvalidInput("banded mode: expected one of none, all, transfer; got '" + name + "'");
}

std::string toString(BandedMode m) {
  switch (m) {
    case BandedMode::None: return "none";
    case BandedMode::All: return "all";
    case BandedMode::TransferOnly: return "transfer";
  }
  return "none";
}

namespace {
using Clock = std::chrono::steady_clock;
double secondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

constexpr double kTauFloor = 1.0 / 8388608.0;  // 2^-23: below float resolution of σ_1

/// What one truncated compression discarded.
struct Discard {
  double energy = 0;  ///< Σ dropped σ_i²
  int count = 0;      ///< number of dropped σ_i (> 0)
};

// ---- [truncated bases] ----------------------------------------------------------------------------------------

/// Eigenvectors of the symmetric n x n Gram G whose eigenvalues λ satisfy sqrt(λ) > tau·sqrt(λ_max), largest
/// first. Adds the dropped positive eigenvalues to d.
Eigen::MatrixXd keptEigenvectors(const Eigen::MatrixXd& G, double tau, Discard& d) {
  const Eigen::Index n = G.rows();
  if (n == 0) return Eigen::MatrixXd(0, 0);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(G);
  if (es.info() != Eigen::Success) throw AssertionError("hss_build: eigen-decomposition of a Gram matrix failed");
  const Eigen::VectorXd& lam = es.eigenvalues();  // ascending
  const double lmax = lam[n - 1];
  if (!(lmax > 0)) return Eigen::MatrixXd(n, 0);
  const double cut = tau * tau * lmax;
  Eigen::Index keep = 0;
  while (keep < n && lam[n - 1 - keep] > cut) ++keep;
  for (Eigen::Index i = 0; i < n - keep; ++i)
    if (lam[i] > 0) d.energy += lam[i], d.count += 1;
  Eigen::MatrixXd out(n, keep);
  for (Eigen::Index i = 0; i < keep; ++i) out.col(i) = es.eigenvectors().col(n - 1 - i);
  return out;
}

Eigen::MatrixXd gram(const Eigen::MatrixXd& X) {  // Xᵀ X
  Eigen::MatrixXd G = Eigen::MatrixXd::Zero(X.cols(), X.cols());
  if (X.size() == 0) return G;  // leaves without columns (trees deeper than log2 T); Eigen's rankUpdate needs data
  G.selfadjointView<Eigen::Lower>().rankUpdate(X.transpose());
  return G.selfadjointView<Eigen::Lower>();
}

/// Orthonormal basis (m x k) of the dominant left singular subspace of X (m x n), σ_i > tau σ_1 kept.
Eigen::MatrixXd leftBasis(const Eigen::MatrixXd& X, double tau, Discard& d) {
  const Eigen::Index m = X.rows(), n = X.cols();
  if (m == 0 || n == 0) return Eigen::MatrixXd::Zero(m, 0);
  if (m <= n) return keptEigenvectors(gram(X.transpose()), tau, d);
  const Eigen::MatrixXd Vk = keptEigenvectors(gram(X), tau, d);
  if (Vk.cols() == 0) return Eigen::MatrixXd::Zero(m, 0);
  const Eigen::MatrixXd Y = X * Vk;
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(Y);
  return qr.householderQ() * Eigen::MatrixXd::Identity(m, Vk.cols());
}

/// Left basis of X computed on its nonzero rows only; the zero rows of X stay exact zeros in the basis.
Eigen::MatrixXd leftBasisSparseRows(const Eigen::MatrixXd& X, double tau, Discard& d) {
  std::vector<Eigen::Index> nz;
  nz.reserve(static_cast<std::size_t>(X.rows()));
  for (Eigen::Index i = 0; i < X.rows(); ++i)
    if ((X.row(i).array() != 0.0).any()) nz.push_back(i);
  if (static_cast<Eigen::Index>(nz.size()) == X.rows()) return leftBasis(X, tau, d);
  Eigen::MatrixXd Xc(static_cast<Eigen::Index>(nz.size()), X.cols());
  for (std::size_t i = 0; i < nz.size(); ++i) Xc.row(static_cast<Eigen::Index>(i)) = X.row(nz[i]);
  const Eigen::MatrixXd Uc = leftBasis(Xc, tau, d);
  Eigen::MatrixXd U = Eigen::MatrixXd::Zero(X.rows(), Uc.cols());
  for (std::size_t i = 0; i < nz.size(); ++i) U.row(nz[i]) = Uc.row(static_cast<Eigen::Index>(i));
  return U;
}

// ---- [tree] ---------------------------------------------------------------------------------------------------

/// Balanced tree in breadth-first order (levels contiguous, siblings adjacent), splits by splitPoint().
void makeTree(HssMatrix& H, int L) {
  H.nodes.clear();
  H.levels.assign(static_cast<std::size_t>(L) + 1, {});
  HssNode root;
  root.row0 = 0;
  root.nRows = H.nRows;
  root.col0 = 0;
  root.nCols = H.nCols;
  H.nodes.push_back(root);
  H.levels[0].push_back(0);
  for (int l = 0; l < L; ++l) {
    for (int id : H.levels[static_cast<std::size_t>(l)]) {
      const HssNode n = H.nodes[static_cast<std::size_t>(id)];
      const int nv0 = splitPoint(n.nRows / 3), nc0 = splitPoint(n.nCols);
      HssNode a, b;
      a.parent = b.parent = id;
      a.level = b.level = l + 1;
      a.row0 = n.row0;
      a.nRows = 3 * nv0;
      b.row0 = n.row0 + a.nRows;
      b.nRows = n.nRows - a.nRows;
      a.col0 = n.col0;
      a.nCols = nc0;
      b.col0 = n.col0 + nc0;
      b.nCols = n.nCols - nc0;
      const int ia = static_cast<int>(H.nodes.size());
      H.nodes[static_cast<std::size_t>(id)].child[0] = ia;
      H.nodes[static_cast<std::size_t>(id)].child[1] = ia + 1;
      H.nodes.push_back(a);
      H.nodes.push_back(b);
      H.levels[static_cast<std::size_t>(l) + 1].push_back(ia);
      H.levels[static_cast<std::size_t>(l) + 1].push_back(ia + 1);
    }
  }
}

/// Generators of one node while building (double precision; written to the arena at the end).
struct Work {
  Eigen::MatrixXf D;
  Eigen::MatrixXd U, V, B01, B10;
  Eigen::MatrixXd Ut;    ///< Ũ_k = Û_kᵀ A(r_k, :): ku x T (freed once the parent is done)
  Eigen::MatrixXd Vhat;  ///< V̂_k: |c_k| x kv (freed once the parent is done)
  BandedFactor Uf, Vf;   ///< banded forms (when used)
  bool uBanded = false, vBanded = false;
  Discard du, dv;
};

/// A(rows r0..r0+m, all columns except c0..c0+nc) as double.
Eigen::MatrixXd rowBlockOutside(const Eigen::MatrixXf& A, int r0, int m, int c0, int nc) {
  const int T = static_cast<int>(A.cols());
  Eigen::MatrixXd X(m, T - nc);
  X.leftCols(c0) = A.block(r0, 0, m, c0).cast<double>();
  X.rightCols(T - c0 - nc) = A.block(r0, c0 + nc, m, T - c0 - nc).cast<double>();
  return X;
}

Eigen::MatrixXd colsOutside(const Eigen::MatrixXd& X, int c0, int nc) {
  const Eigen::Index T = X.cols();
  Eigen::MatrixXd Y(X.rows(), T - nc);
  Y.leftCols(c0) = X.leftCols(c0);
  Y.rightCols(T - c0 - nc) = X.rightCols(T - c0 - nc);
  return Y;
}

/// fn(i) for i in [0, n) over the OpenMP team, one item at a time (dynamic schedule). Once `cancel` is set the
/// remaining items are skipped; nothing throws for it inside the region: the caller polls throwIfCancelled after.
template <class F>
void parallelItems(int n, const CancelToken* cancel, F&& fn) {
#pragma omp parallel for schedule(dynamic, 1)
  for (int i = 0; i < n; ++i) {
    if (cancel && cancel->cancelled()) continue;
    fn(i);
  }
}

int floorLog2(int n) {
  int L = 0;
  while (L < 30 && (2 << L) <= n) ++L;
  return L;
}

void checkInput(const Eigen::MatrixXf& B, const HssOptions& o) {
  if (B.rows() == 0 || B.rows() % 3 != 0)
    throw InvalidInput("buildHss: B: expected 3V rows with V >= 1, got " + std::to_string(B.rows()) + " rows");
  if (B.cols() == 0) throw InvalidInput("buildHss: B: expected T >= 1 columns, got 0");
  if (!std::isfinite(o.tau) || o.tau < 0)
    throw InvalidInput("buildHss: options.tau: expected a finite value >= 0, got " + std::to_string(o.tau));
  for (Eigen::Index j = 0; j < B.cols(); ++j)
    for (Eigen::Index i = 0; i < B.rows(); ++i)
      if (!std::isfinite(B(i, j)))
        throw InvalidInput("buildHss: B: expected finite values, got " + std::to_string(B(i, j)) + " at row " +
                           std::to_string(i) + ", column " + std::to_string(j));
  const int V = static_cast<int>(B.rows() / 3);
  if (o.levels < -1 || o.levels > 30 || (o.levels >= 0 && ((1 << o.levels) > V)))
    throw InvalidInput("buildHss: options.levels: expected -1 or 0.." +
                       std::to_string(floorLog2(V)) + " (2^L <= V = " + std::to_string(V) + "), got " + std::to_string(o.levels));
}
}  // namespace

// ---- [compression] --------------------------------------------------------------------------------------------

HssMatrix buildHss(const Eigen::MatrixXf& B, const HssOptions& options, const Progress& progress,
                   HssBuildTimings* timings, const CancelToken* cancel) {
  checkInput(B, options);
  HssBuildTimings tm;
  const int V = static_cast<int>(B.rows() / 3), T = static_cast<int>(B.cols());
  const int L = options.levels >= 0 ? options.levels : hssLevels(V, T, options.banded);
  const double tau = std::max(static_cast<double>(options.tau), kTauFloor);

  HssMatrix H;
  H.nRows = 3 * V;
  H.nCols = T;
  H.tau = options.tau;

  // reorder
  auto t0 = Clock::now();
  if (options.reorder.method != ReorderMethod::None) {
    ReorderOptions ro = options.reorder;
    if (ro.levels < 0) ro.levels = L;
    Reordering r = reorder(blockNorms(B), ro, progress, cancel);
    H.p = std::move(r.p);
    H.q = std::move(r.q);
  } else {
    H.p.resize(static_cast<std::size_t>(V));
    H.q.resize(static_cast<std::size_t>(T));
    for (int i = 0; i < V; ++i) H.p[static_cast<std::size_t>(i)] = i;
    for (int j = 0; j < T; ++j) H.q[static_cast<std::size_t>(j)] = j;
  }
  if (static_cast<int>(H.p.size()) != V || static_cast<int>(H.q.size()) != T)
    throw AssertionError("buildHss: reorder returned permutations of the wrong size");
  tm.reorderSeconds = secondsSince(t0);

  // HSS
  throwIfCancelled(cancel, "hss");
  t0 = Clock::now();
  report(progress, "hss", 0.0);
  Eigen::MatrixXf A(3 * V, T);  // permuted B
#pragma omp parallel for schedule(static)
  for (int j = 0; j < T; ++j)
    for (int i = 0; i < V; ++i)
      A.block<3, 1>(3 * i, j) = B.block<3, 1>(3 * H.p[static_cast<std::size_t>(i)], H.q[static_cast<std::size_t>(j)]);
  tm.normFrobenius = static_cast<double>(A.cast<double>().norm());

  makeTree(H, L);
  const int nn = static_cast<int>(H.nodes.size());
  std::vector<Work> W(static_cast<std::size_t>(nn));
  auto node = [&](int id) -> const HssNode& { return H.nodes[static_cast<std::size_t>(id)]; };
  auto work = [&](int id) -> Work& { return W[static_cast<std::size_t>(id)]; };

  for (int id : H.levels[static_cast<std::size_t>(L)]) {  // leaf D blocks
    const HssNode& n = node(id);
    work(id).D = A.block(n.row0, n.col0, n.nRows, n.nCols);
  }

  for (int l = L; l >= 1; --l) {
    throwIfCancelled(cancel, "hss");
    const std::vector<int>& lev = H.levels[static_cast<std::size_t>(l)];
    const int nl = static_cast<int>(lev.size());
    // U side
    parallelItems(nl, cancel, [&](int i) {
      const int id = lev[static_cast<std::size_t>(i)];
      const HssNode& n = node(id);
      Work& w = work(id);
      if (n.isLeaf()) {
        w.U = leftBasisSparseRows(rowBlockOutside(A, n.row0, n.nRows, n.col0, n.nCols), tau, w.du);
        w.Ut = w.U.transpose() * A.middleRows(n.row0, n.nRows).cast<double>();
      } else {
        const Work& a = work(n.child[0]);
        const Work& b = work(n.child[1]);
        Eigen::MatrixXd S(a.Ut.rows() + b.Ut.rows(), T);
        S.topRows(a.Ut.rows()) = a.Ut;
        S.bottomRows(b.Ut.rows()) = b.Ut;
        w.U = leftBasis(colsOutside(S, n.col0, n.nCols), tau, w.du);
        w.Ut = w.U.transpose() * S;
      }
    });
    throwIfCancelled(cancel, "hss");
    // V side
    parallelItems(nl, cancel, [&](int i) {
      const int id = lev[static_cast<std::size_t>(i)];
      const HssNode& n = node(id);
      Work& w = work(id);
      if (n.isLeaf()) {
        Eigen::MatrixXd X(3 * V - n.nRows, n.nCols);
        X.topRows(n.row0) = A.block(0, n.col0, n.row0, n.nCols).cast<double>();
        X.bottomRows(3 * V - n.row0 - n.nRows) =
            A.block(n.row0 + n.nRows, n.col0, 3 * V - n.row0 - n.nRows, n.nCols).cast<double>();
        w.V = keptEigenvectors(gram(X), tau, w.dv);
        w.Vhat = w.V;
      } else {
        const Work& a = work(n.child[0]);
        const Work& b = work(n.child[1]);
        const HssNode& na = node(n.child[0]);
        const Eigen::Index ka = a.Vhat.cols(), kb = b.Vhat.cols();
        // C = diag(V̂_a, V̂_b); Z = [Ũ_j(:, c_p) for j ≠ p] C
        Eigen::Index rowsZ = 0;
        for (int j : lev)
          if (j != id) rowsZ += work(j).Ut.rows();
        Eigen::MatrixXd Z(rowsZ, ka + kb);
        Eigen::Index r = 0;
        for (int j : lev) {
          if (j == id) continue;
          const Eigen::MatrixXd& Uj = work(j).Ut;
          const Eigen::Index kj = Uj.rows();
          if (kj == 0) continue;
          Z.block(r, 0, kj, ka).noalias() = Uj.middleCols(na.col0, na.nCols) * a.Vhat;
          Z.block(r, ka, kj, kb).noalias() = Uj.middleCols(na.col0 + na.nCols, n.nCols - na.nCols) * b.Vhat;
          r += kj;
        }
        w.V = keptEigenvectors(gram(Z), tau, w.dv);
        w.Vhat.resize(n.nCols, w.V.cols());
        w.Vhat.topRows(na.nCols).noalias() = a.Vhat * w.V.topRows(ka);
        w.Vhat.bottomRows(n.nCols - na.nCols).noalias() = b.Vhat * w.V.bottomRows(kb);
      }
    });
    throwIfCancelled(cancel, "hss");
    // couplings of the parents (level l-1): B01 = Ũ_a(:, c_b) V̂_b, B10 = Ũ_b(:, c_a) V̂_a
    const std::vector<int>& up = H.levels[static_cast<std::size_t>(l) - 1];
    const int nu = static_cast<int>(up.size());
    parallelItems(nu, cancel, [&](int i) {
      const int id = up[static_cast<std::size_t>(i)];
      const HssNode& n = node(id);
      if (n.isLeaf()) return;
      const HssNode& na = node(n.child[0]);
      const HssNode& nb = node(n.child[1]);
      Work& w = work(id);
      const Work& a = work(n.child[0]);
      const Work& b = work(n.child[1]);
      w.B01 = a.Ut.middleCols(nb.col0, nb.nCols) * b.Vhat;
      w.B10 = b.Ut.middleCols(na.col0, na.nCols) * a.Vhat;
    });
    throwIfCancelled(cancel, "hss");
    // children of level l are done: free their projections
    if (l < L)
      for (int id : H.levels[static_cast<std::size_t>(l) + 1]) {
        work(id).Ut.resize(0, 0);
        work(id).Vhat.resize(0, 0);
      }
    report(progress, "hss", static_cast<double>(L - l + 1) / static_cast<double>(L + 1));
  }
  if (L == 0) work(0).D = A;
  A.resize(0, 0);
  for (Work& w : W) {
    w.Ut.resize(0, 0);
    w.Vhat.resize(0, 0);
  }
  double disc = 0;
  for (const Work& w : W) {
    disc += w.du.energy + w.dv.energy;
    tm.maxDropped = std::max({tm.maxDropped, w.du.count, w.dv.count});
  }
  tm.discardedFrobenius = std::sqrt(disc);
  report(progress, "hss", 1.0);
  tm.hssSeconds = secondsSince(t0);

  // ---- [banded] -----------------------------------------------------------------------------------------------
  // U_k = G_k C_k: the matvec uses G_k where it used U_k, so C_k moves into what multiplies U_k's coefficients:
  //   the parent's transfer rows for k (R_k ← C_k R_k) and the coupling rows (B01 ← C_a B01 / B10 ← C_b B10).
  // V_k = G_k C_k: g_k = C_kᵀ G_kᵀ x, so W_k ← C_k W_k and the coupling columns (B01 ← B01 C_bᵀ, B10 ← B10 C_aᵀ).
  // Children are converted before their parent, so the parent factors its already-updated transfer matrix.
  t0 = Clock::now();
  if (options.banded != BandedMode::None) {
    report(progress, "banded", 0.0);
    for (int l = L; l >= 1; --l) {
      throwIfCancelled(cancel, "banded");
      const std::vector<int>& lev = H.levels[static_cast<std::size_t>(l)];
      const int nl = static_cast<int>(lev.size());
      parallelItems(nl, cancel, [&](int i) {
        const int id = lev[static_cast<std::size_t>(i)];
        const HssNode& n = node(id);
        if (options.banded == BandedMode::TransferOnly && n.isLeaf()) return;
        Work& w = work(id);
        if (w.U.cols() > 0) {
          w.Uf = bandedHouseholder(w.U.cast<float>());
          w.uBanded = true;
        }
        if (w.V.cols() > 0) {
          w.Vf = bandedHouseholder(w.V.cast<float>());
          w.vBanded = true;
        }
      });
      throwIfCancelled(cancel, "banded");
      // absorb C into the parents (sequential per parent: two children share one parent)
      const std::vector<int>& up = H.levels[static_cast<std::size_t>(l) - 1];
      const int nu = static_cast<int>(up.size());
      parallelItems(nu, cancel, [&](int i) {
        const int pid = up[static_cast<std::size_t>(i)];
        const HssNode& pn = node(pid);
        if (pn.isLeaf()) return;
        Work& p = work(pid);
        const Work& a = work(pn.child[0]);
        const Work& b = work(pn.child[1]);
        const Eigen::Index kua = a.U.cols(), kva = a.V.cols();
        if (a.uBanded) {
          const Eigen::MatrixXd C = a.Uf.C.cast<double>();
          p.B01 = C * p.B01;
          if (p.U.size()) p.U.topRows(kua) = C * p.U.topRows(kua);
        }
        if (b.uBanded) {
          const Eigen::MatrixXd C = b.Uf.C.cast<double>();
          p.B10 = C * p.B10;
          if (p.U.size()) p.U.bottomRows(b.U.cols()) = C * p.U.bottomRows(b.U.cols());
        }
        if (a.vBanded) {
          const Eigen::MatrixXd C = a.Vf.C.cast<double>();
          p.B10 = p.B10 * C.transpose();
          if (p.V.size()) p.V.topRows(kva) = C * p.V.topRows(kva);
        }
        if (b.vBanded) {
          const Eigen::MatrixXd C = b.Vf.C.cast<double>();
          p.B01 = p.B01 * C.transpose();
          if (p.V.size()) p.V.bottomRows(b.V.cols()) = C * p.V.bottomRows(b.V.cols());
        }
      });
      throwIfCancelled(cancel, "banded");
      report(progress, "banded", static_cast<double>(L - l + 1) / static_cast<double>(L));
    }
  }
  tm.bandedSeconds = secondsSince(t0);

  // ---- [arena] ------------------------------------------------------------------------------------------------
  // Node order (breadth-first); within a node D, U, V, B01, B10, so a leaf's D and U are adjacent.
  std::size_t total = 0;
  for (const Work& w : W) {
    total += static_cast<std::size_t>(w.D.size() + w.B01.size() + w.B10.size());
    total += w.uBanded ? static_cast<std::size_t>(w.Uf.v.size() + w.Uf.tau.size()) : static_cast<std::size_t>(w.U.size());
    total += w.vBanded ? static_cast<std::size_t>(w.Vf.v.size() + w.Vf.tau.size()) : static_cast<std::size_t>(w.V.size());
  }
  H.reserveArena(total);
  for (int id = 0; id < nn; ++id) {
    Work& w = work(id);
    HssNode& n = H.nodes[static_cast<std::size_t>(id)];
    const bool isRoot = id == 0;
    if (n.isLeaf()) n.D = H.append(w.D);
    if (!isRoot) {
      if (w.uBanded) {
        n.Ub = appendBanded(H, w.Uf);
        n.uBanded = true;
      } else {
        n.U = H.append(w.U.cast<float>());
      }
      if (w.vBanded) {
        n.Vb = appendBanded(H, w.Vf);
        n.vBanded = true;
      } else {
        n.V = H.append(w.V.cast<float>());
      }
    }
    if (!n.isLeaf()) {
      n.B01 = H.append(w.B01.cast<float>());
      n.B10 = H.append(w.B10.cast<float>());
    }
    w = Work();
  }
  H.validate();
  if (timings) *timings = tm;
  return H;
}

}  // namespace fplay::core
