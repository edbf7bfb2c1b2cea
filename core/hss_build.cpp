// hss_build.cpp — dense B → HSS with nested bases (paper 3.2; Xia et al. 2010 "compress block rows, then the
// block columns of what the row bases see"), then the optional banded Householder form (Irving 2011).
// Index: [options] [truncated bases] [tree] [steps] [buildHss]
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

#include <Eigen/Eigenvalues>
#include <Eigen/QR>
#include <algorithm>
#include <cmath>
#include <string>

#include "core/banded_householder.h"
#include "core/error.h"
#include "core/hss_precision.h"
#include "core/stopwatch.h"
#include "core/text.h"

namespace fplay::core {

// ---- [options] ------------------------------------------------------------------------------------------------

int hssLeafVertices(BandedMode banded) { return banded == BandedMode::All ? kBandedLeafVertices : kDenseLeafVertices; }

int hssLevels(int nVertices, int nTargets, BandedMode banded) {
  return defaultTreeLevels(nVertices, nTargets, hssLeafVertices(banded));
}

BandedMode parseBandedMode(const std::string& name) { return parseEnum(kBandedModeNames, name, "banded mode"); }
std::string toString(BandedMode m) { return enumName(kBandedModeNames, m); }

namespace {
constexpr double kTauFloor = 1.0 / 8388608.0;  // 2^-23: below float resolution of σ_1

/// When a compression drops σ_i: σ_i <= tau·σ_1 of its block (the paper's relative rule) or σ_i <= absolute
/// (HssOptions::globalTau·‖A‖_F, the same bar for every block; 0 = off).
struct Truncation {
  double tau = 0;
  double absolute = 0;
};

/// What one truncated compression discarded.
struct Discard {
  double energy = 0;  ///< Σ dropped σ_i²
  int count = 0;      ///< number of dropped σ_i (> 0)
};

// ---- [truncated bases] ----------------------------------------------------------------------------------------

/// Eigenvectors of the symmetric n x n Gram G whose eigenvalues λ satisfy sqrt(λ) > tau·sqrt(λ_max) and
/// sqrt(λ) > absolute, largest first. Adds the dropped positive eigenvalues to d.
Eigen::MatrixXd keptEigenvectors(const Eigen::MatrixXd& G, const Truncation& tr, Discard& d) {
  const Eigen::Index n = G.rows();
  if (n == 0) return Eigen::MatrixXd(0, 0);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(G);
  if (es.info() != Eigen::Success) throw AssertionError("hss_build: eigen-decomposition of a Gram matrix failed");
  const Eigen::VectorXd& lam = es.eigenvalues();  // ascending
  const double lmax = lam[n - 1];
  if (!(lmax > 0)) return Eigen::MatrixXd(n, 0);
  const double cut = std::max(tr.tau * tr.tau * lmax, tr.absolute * tr.absolute);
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
Eigen::MatrixXd leftBasis(const Eigen::MatrixXd& X, const Truncation& tau, Discard& d) {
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
Eigen::MatrixXd leftBasisSparseRows(const Eigen::MatrixXd& X, const Truncation& tau, Discard& d) {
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

/// H's nodes and levels from the balanced cluster tree of its 3V x T rows and columns (whole vertices).
void makeTree(HssMatrix& H, int L) {
  const ClusterTree tree = ClusterTree::balanced(H.nRows, H.nCols, L, 3);
  H.nodes.assign(static_cast<std::size_t>(tree.nNodes()), HssNode());
  for (int id = 0; id < tree.nNodes(); ++id) static_cast<ClusterNode&>(H.node(id)) = tree.node(id);
  H.levels = tree.levels();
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

/// The permuted matrix A = Pᵀ B Qᵀ without storing it (B is 3V x T; at 100,000 x 2,000 a copy is 2.4 GB): row
/// block i of A is vertex p[i] of B, column j is column q[j]. Blocks are gathered on demand with the values a stored
/// A would hold, so the build is the same as with the copy. Node rows are whole vertices (row0, nRows multiples of 3).
struct PermutedView {
  const Eigen::MatrixXf& B;
  const std::vector<int>& p;
  const std::vector<int>& q;

  int rows() const { return static_cast<int>(B.rows()); }
  int cols() const { return static_cast<int>(B.cols()); }

  /// X(0.., x0..x0+nc) = A(r0..r0+m, c0..c0+nc), as X's scalar type; m and r0 multiples of 3. Cost: m·nc reads.
  template <class Matrix>
  void gather(int r0, int m, int c0, int nc, Matrix& X, int x0) const {
    for (int j = 0; j < nc; ++j) {
      const float* src = B.col(q[static_cast<std::size_t>(c0 + j)]).data();
      auto dst = X.col(x0 + j);
      for (int i = 0; i < m; i += 3) {
        const float* s = src + 3 * static_cast<Eigen::Index>(p[static_cast<std::size_t>((r0 + i) / 3)]);
        dst[i] = s[0];
        dst[i + 1] = s[1];
        dst[i + 2] = s[2];
      }
    }
  }
  Eigen::MatrixXf block(int r0, int c0, int m, int nc) const {
    Eigen::MatrixXf X(m, nc);
    gather(r0, m, c0, nc, X, 0);
    return X;
  }
  /// A(rows r0..r0+m, all columns except c0..c0+nc) as double.
  Eigen::MatrixXd rowBlockOutside(int r0, int m, int c0, int nc) const {
    const int T = cols();
    Eigen::MatrixXd X(m, T - nc);
    gather(r0, m, 0, c0, X, 0);
    gather(r0, m, c0 + nc, T - c0 - nc, X, c0);
    return X;
  }
  /// A(all rows except r0..r0+m, c0..c0+nc) as double.
  Eigen::MatrixXd colBlockOutside(int r0, int m, int c0, int nc) const {
    const int R = rows();
    Eigen::MatrixXd X(R - m, nc);
    auto top = X.topRows(r0);
    auto bottom = X.bottomRows(R - r0 - m);
    for (int j = 0; j < nc; ++j) {  // as gather(), rows split around the node's own
      const float* src = B.col(q[static_cast<std::size_t>(c0 + j)]).data();
      for (int i = 0; i < R; i += 3) {
        if (i >= r0 && i < r0 + m) continue;
        const float* s = src + 3 * static_cast<Eigen::Index>(p[static_cast<std::size_t>(i / 3)]);
        double* d = i < r0 ? &top(i, j) : &bottom(i - r0 - m, j);
        d[0] = s[0];
        d[1] = s[1];
        d[2] = s[2];
      }
    }
    return X;
  }
};

Eigen::MatrixXd colsOutside(const Eigen::MatrixXd& X, int c0, int nc) {
  const Eigen::Index T = X.cols();
  Eigen::MatrixXd Y(X.rows(), T - nc);
  Y.leftCols(c0) = X.leftCols(c0);
  Y.rightCols(T - c0 - nc) = X.rightCols(T - c0 - nc);
  return Y;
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
  if (!std::isfinite(o.globalTau) || o.globalTau < 0 || o.globalTau >= 1)
    throw InvalidInput("buildHss: options.globalTau: expected a finite value in [0, 1), got " + describe(o.globalTau));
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

// ---- [steps] --------------------------------------------------------------------------------------------------
// buildHss = reorderedPermutations → makeTree (A a PermutedView of B) → per level L..1 {rowBasis, columnBasis,
// couplings} → (bandedForm per level: bandedBases, absorbRotations) → writeArena. The per-node steps read the
// children's Work and write their own node's, so every level is one forEachNode (cluster_tree.h).

/// The build state: the permuted matrix A (3V x T, a view of B), the tree (in H) and one Work per node.
struct Builder {
  const PermutedView A;
  HssMatrix& H;
  Truncation tau;
  std::vector<Work> W;

  Builder(const PermutedView& a, HssMatrix& h, Truncation t) : A(a), H(h), tau(t), W(h.nodes.size()) {}
  Work& work(int id) { return W[static_cast<std::size_t>(id)]; }

  /// Leaf D_k = A(r_k, c_k).
  void diagonalBlock(int id) {
    const HssNode& n = H.node(id);
    work(id).D = A.block(n.row0, n.col0, n.nRows, n.nCols);
  }

  /// U side. Leaf k: U_k = left basis of A(r_k, ~c_k), Ũ_k = U_kᵀ A(r_k, :); inner p: U_p = left basis of
  /// [Ũ_a; Ũ_b](:, ~c_p), Ũ_p = U_pᵀ [Ũ_a; Ũ_b].
  void rowBasis(int id) {
    const HssNode& n = H.node(id);
    Work& w = work(id);
    if (n.isLeaf()) {
      w.U = leftBasisSparseRows(A.rowBlockOutside(n.row0, n.nRows, n.col0, n.nCols), tau, w.du);
      // the float block cast in the product, as with a stored A: Eigen evaluates Uᵀ·(float → double) differently
      // from Uᵀ·(a double matrix) in the last bits, and the blobs stay byte-identical this way
      w.Ut = w.U.transpose() * A.block(n.row0, 0, n.nRows, A.cols()).cast<double>();
      return;
    }
    const Work& a = work(n.child[0]);
    const Work& b = work(n.child[1]);
    Eigen::MatrixXd S(a.Ut.rows() + b.Ut.rows(), H.nCols);
    S.topRows(a.Ut.rows()) = a.Ut;
    S.bottomRows(b.Ut.rows()) = b.Ut;
    w.U = leftBasis(colsOutside(S, n.col0, n.nCols), tau, w.du);
    w.Ut = w.U.transpose() * S;
    // Ũ of the children has no other use left (their parent's couplings were made one level earlier; their V̂ stays
    // for this level's column bases): freeing it here keeps one level of Ũ alive instead of two.
    work(n.child[0]).Ut.resize(0, 0);
    work(n.child[1]).Ut.resize(0, 0);
  }

  /// V side. Leaf k: V_k = right basis of A(~r_k, c_k) (exact: |c_k| is small); inner p of level l: V_p = right basis
  /// of Z = [Ũ_j(:, c_p) for the other nodes j of level l] · diag(V̂_a, V̂_b), V̂_p = diag(V̂_a, V̂_b) V_p.
  void columnBasis(int id, const std::vector<int>& level) {
    const HssNode& n = H.node(id);
    Work& w = work(id);
    if (n.isLeaf()) {
      const Eigen::MatrixXd X = A.colBlockOutside(n.row0, n.nRows, n.col0, n.nCols);
      w.V = keptEigenvectors(gram(X), tau, w.dv);
      w.Vhat = w.V;
      return;
    }
    const Work& a = work(n.child[0]);
    const Work& b = work(n.child[1]);
    const HssNode& na = H.child(id, 0);
    const Eigen::Index ka = a.Vhat.cols(), kb = b.Vhat.cols();
    Eigen::Index rowsZ = 0;
    for (int j : level)
      if (j != id) rowsZ += work(j).Ut.rows();
    Eigen::MatrixXd Z(rowsZ, ka + kb);
    Eigen::Index r = 0;
    for (int j : level) {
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

  /// Inner p: B01 = Ũ_a(:, c_b) V̂_b, B10 = Ũ_b(:, c_a) V̂_a.
  void couplings(int id) {
    const HssNode& n = H.node(id);
    if (n.isLeaf()) return;
    const HssNode& na = H.child(id, 0);
    const HssNode& nb = H.child(id, 1);
    Work& w = work(id);
    const Work& a = work(n.child[0]);
    const Work& b = work(n.child[1]);
    w.B01 = a.Ut.middleCols(nb.col0, nb.nCols) * b.Vhat;
    w.B10 = b.Ut.middleCols(na.col0, na.nCols) * a.Vhat;
  }

  /// The projections Ũ, V̂ of the nodes of `level` (no longer needed once their parents are done).
  void freeProjections(const std::vector<int>& level) {
    for (int id : level) {
      work(id).Ut.resize(0, 0);
      work(id).Vhat.resize(0, 0);
    }
  }

  /// Σ dropped σ² and the largest number dropped by one compression, over all nodes.
  void discarded(HssBuildTimings& tm) const {
    double disc = 0;
    for (const Work& w : W) {
      disc += w.du.energy + w.dv.energy;
      tm.maxDropped = std::max({tm.maxDropped, w.du.count, w.dv.count});
    }
    tm.discardedFrobenius = std::sqrt(disc);
  }

  /// Node id's U_k = G C and V_k = G C in banded Householder form (non-empty bases only).
  void bandedBases(int id) {
    Work& w = work(id);
    if (w.U.cols() > 0) {
      w.Uf = bandedHouseholder(w.U.cast<float>());
      w.uBanded = true;
    }
    if (w.V.cols() > 0) {
      w.Vf = bandedHouseholder(w.V.cast<float>());
      w.vBanded = true;
    }
  }

  /// The children's rotations C move into inner node pid: a banded U_k = G_k C_k puts C_k on the rows of what
  /// multiplies U_k's coefficients (the parent's transfer rows R_k ← C_k R_k and the coupling rows B01 ← C_a B01,
  /// B10 ← C_b B10); a banded V_k = G_k C_k gives g_k = C_kᵀ G_kᵀ x, so W_k ← C_k W_k and the coupling columns
  /// B01 ← B01 C_bᵀ, B10 ← B10 C_aᵀ. Children are converted before their parent, so the parent factors its
  /// already-updated transfer matrix.
  void absorbRotations(int pid) {
    const HssNode& pn = H.node(pid);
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
  }

  /// The generators in float into H's arena: node order (breadth first); within a node D, U, V, B01, B10, so a
  /// leaf's D and U are adjacent. Frees each Work once written.
  void writeArena() {
    std::size_t total = 0;
    for (const Work& w : W) {
      total += static_cast<std::size_t>(w.D.size() + w.B01.size() + w.B10.size());
      total += w.uBanded ? static_cast<std::size_t>(w.Uf.v.size() + w.Uf.tau.size()) : static_cast<std::size_t>(w.U.size());
      total += w.vBanded ? static_cast<std::size_t>(w.Vf.v.size() + w.Vf.tau.size()) : static_cast<std::size_t>(w.V.size());
    }
    H.reserveArena(total);
    for (int id = 0; id < static_cast<int>(W.size()); ++id) {
      Work& w = work(id);
      HssNode& n = H.node(id);
      if (n.isLeaf()) n.D = H.append(w.D);
      if (n.parent >= 0) {  // the root has no bases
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
  }
};

/// p, q of the reordering of B's block norms (ReorderOptions.levels -1 → the tree depth L), or the identity.
void reorderedPermutations(const Eigen::MatrixXf& B, const HssOptions& options, int L, HssMatrix& H,
                           const Progress& progress, const CancelToken* cancel) {
  const int V = H.nRows / 3, T = H.nCols;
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
}

/// Progress within one level of the HSS pass: the row and column sides report after each node, so the bar moves
/// during the leaf level (most of the build's time) instead of jumping once per level.
/// fraction = (levels done + items done / (2 · nodes of the level)) / (L + 1).
struct LevelProgress {
  const Progress& progress;
  int levelsDone, levels, items;
  int done = 0;
  void itemDone() {
    if (!progress) return;
#pragma omp critical(fplay_hss_progress)
    {
      ++done;
      report(progress, "hss",
             (levelsDone + static_cast<double>(done) / (2.0 * std::max(items, 1))) / static_cast<double>(levels));
    }
  }
};

/// Per level l = L..1 (all nodes of a level in parallel): the row bases, the column bases, then the couplings of
/// the parents (level l-1); the children's projections are freed once their parents are done.
void compressLevels(Builder& b, const Progress& progress, const CancelToken* cancel) {
  const HssMatrix& H = b.H;
  const int L = H.nLevels() - 1;
  for (int id : H.levels[static_cast<std::size_t>(L)]) b.diagonalBlock(id);
  for (int l = L; l >= 1; --l) {
    const std::vector<int>& level = H.levels[static_cast<std::size_t>(l)];
    LevelProgress levelProgress{progress, L - l, L + 1, static_cast<int>(level.size())};
    forEachNode(level, cancel, [&](int id) {
      b.rowBasis(id);
      levelProgress.itemDone();
    });
    throwIfCancelled(cancel, "hss");
    forEachNode(level, cancel, [&](int id) {
      b.columnBasis(id, level);
      levelProgress.itemDone();
    });
    throwIfCancelled(cancel, "hss");
    forEachNode(H.levels[static_cast<std::size_t>(l) - 1], cancel, [&](int id) { b.couplings(id); });
    throwIfCancelled(cancel, "hss");
    if (l < L) b.freeProjections(H.levels[static_cast<std::size_t>(l) + 1]);
    report(progress, "hss", static_cast<double>(L - l + 1) / static_cast<double>(L + 1));
  }
  if (L == 0) b.work(0).D = b.A.block(0, 0, b.A.rows(), b.A.cols());
  for (int l = 0; l <= L; ++l) b.freeProjections(H.levels[static_cast<std::size_t>(l)]);
}

/// Per level l = L..1: the banded forms of the level's bases (leaves skipped for TransferOnly), then their
/// rotations absorbed into the parents.
void bandedForm(Builder& b, BandedMode mode, const Progress& progress, const CancelToken* cancel) {
  const HssMatrix& H = b.H;
  const int L = H.nLevels() - 1;
  report(progress, "banded", 0.0);
  for (int l = L; l >= 1; --l) {
    throwIfCancelled(cancel, "banded");
    forEachNode(H.levels[static_cast<std::size_t>(l)], cancel, [&](int id) {
      if (mode == BandedMode::TransferOnly && H.node(id).isLeaf()) return;
      b.bandedBases(id);
    });
    throwIfCancelled(cancel, "banded");
    forEachNode(H.levels[static_cast<std::size_t>(l) - 1], cancel, [&](int id) { b.absorbRotations(id); });
    throwIfCancelled(cancel, "banded");
    report(progress, "banded", static_cast<double>(L - l + 1) / static_cast<double>(L));
  }
}

}  // namespace

// ---- [buildHss] -----------------------------------------------------------------------------------------------

HssMatrix buildHss(const Eigen::MatrixXf& B, const HssOptions& options, const Progress& progress,
                   HssBuildTimings* timings, const CancelToken* cancel) {
  checkInput(B, options);
  HssBuildTimings tm;
  const int V = static_cast<int>(B.rows() / 3), T = static_cast<int>(B.cols());
  const int L = options.levels >= 0 ? options.levels : hssLevels(V, T, options.banded);

  HssMatrix H;
  H.nRows = 3 * V;
  H.nCols = T;
  H.tau = options.tau;

  Stopwatch stage;
  reorderedPermutations(B, options, L, H, progress, cancel);
  tm.reorderSeconds = stage.lap() * 1e-3;

  throwIfCancelled(cancel, "hss");
  report(progress, "hss", 0.0);
  tm.normFrobenius = static_cast<double>(B.cast<double>().norm());  // = ‖A‖_F (a permutation), no copy
  makeTree(H, L);
  Builder b(PermutedView{B, H.p, H.q}, H, Truncation{std::max(static_cast<double>(options.tau), kTauFloor),
                              static_cast<double>(options.globalTau) * tm.normFrobenius});
  compressLevels(b, progress, cancel);
  b.discarded(tm);
  report(progress, "hss", 1.0);
  tm.hssSeconds = stage.lap() * 1e-3;

  if (options.banded != BandedMode::None) bandedForm(b, options.banded, progress, cancel);
  tm.bandedSeconds = stage.lap() * 1e-3;

  b.writeArena();
  H.validate();
  if (options.precision != Precision::F32) H = withPrecision(H, options.precision);
  if (timings) *timings = tm;
  return H;
}

}  // namespace fplay::core
