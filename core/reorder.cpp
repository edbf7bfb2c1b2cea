// reorder.cpp — recursive simultaneous row–column bisection of the V x T block-norm matrix (paper 3.1):
// Kernighan–Lin on one set holding rows and columns, or METIS (reorder_metis.cpp). docs/hss-reorder.md.
//
// [SECTION] validation and crossing weight
// [SECTION] KL bisection (gain tracker, pass, refinement loop)
// [SECTION] recursion driver
#include "core/reorder.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numeric>
#include <string>
#include <vector>

#include "core/error.h"
#include "core/hss_build.h"
#include "core/reorder_metis.h"

namespace fplay::core {

using MapCM = Eigen::Ref<const Eigen::MatrixXf>;

// =================================================================================================================
// [SECTION] validation and crossing weight
// =================================================================================================================

Eigen::MatrixXf blockNorms(const Eigen::MatrixXf& B) {
  if (B.rows() % 3 != 0)
    throw InvalidInput("blockNorms: B: expected 3V rows (a multiple of 3), got " + std::to_string(B.rows()));
  const Eigen::Index V = B.rows() / 3, T = B.cols();
  Eigen::MatrixXf A(V, T);
  for (Eigen::Index j = 0; j < T; ++j)
    for (Eigen::Index v = 0; v < V; ++v) A(v, j) = B.block<3, 1>(3 * v, j).norm();
  return A;
}

namespace {

void checkPermutation(const std::vector<int>& p, Eigen::Index n, const char* fn, const char* name) {
  if (static_cast<Eigen::Index>(p.size()) != n)
    throw InvalidInput(std::string(fn) + ": " + name + ": expected " + std::to_string(n) + " entries, got " +
                       std::to_string(p.size()));
  std::vector<char> seen(p.size(), 0);
  for (std::size_t i = 0; i < p.size(); ++i) {
    const int x = p[i];
    if (x < 0 || x >= static_cast<int>(p.size()) || seen[static_cast<std::size_t>(x)])
      throw InvalidInput(std::string(fn) + ": " + name + ": expected a permutation of 0.." + std::to_string(n - 1) +
                         ", got entry " + std::to_string(i) + " = " + std::to_string(x));
    seen[static_cast<std::size_t>(x)] = 1;
  }
}

void checkWeights(const Eigen::MatrixXf& A, const char* fn) {
  for (Eigen::Index j = 0; j < A.cols(); ++j)
    for (Eigen::Index i = 0; i < A.rows(); ++i) {
      const float a = A(i, j);
      if (!std::isfinite(a) || a < 0.0f)
        throw InvalidInput(std::string(fn) + ": A: expected finite non-negative block norms, got " +
                           std::to_string(a) + " at (" + std::to_string(i) + ", " + std::to_string(j) + ")");
    }
}

void checkLevels(int levels, const char* fn, bool allowDefault) {
  if (levels < (allowDefault ? -1 : 0) || levels > 30)
    throw InvalidInput(std::string(fn) + ": levels: expected " + (allowDefault ? "-1 (default) or " : "") +
                       "0..30, got " + std::to_string(levels));
}

double crossingRec(const Eigen::MatrixXf& A, const std::vector<int>& p, const std::vector<int>& q, int r0, int nr,
                   int c0, int nc, int depth, int levels) {
  if (depth >= levels || (nr <= 1 && nc <= 1)) return 0.0;
  const int h = splitPoint(nr), w = splitPoint(nc);
  double e = 0.0;
  for (int c = c0 + w; c < c0 + nc; ++c) {  // A(R1, C2)
    const float* col = A.data() + static_cast<Eigen::Index>(q[static_cast<std::size_t>(c)]) * A.rows();
    for (int r = r0; r < r0 + h; ++r) e += std::fabs(col[p[static_cast<std::size_t>(r)]]);
  }
  for (int c = c0; c < c0 + w; ++c) {  // A(R2, C1)
    const float* col = A.data() + static_cast<Eigen::Index>(q[static_cast<std::size_t>(c)]) * A.rows();
    for (int r = r0 + h; r < r0 + nr; ++r) e += std::fabs(col[p[static_cast<std::size_t>(r)]]);
  }
  return e + crossingRec(A, p, q, r0, h, c0, w, depth + 1, levels) +
         crossingRec(A, p, q, r0 + h, nr - h, c0 + w, nc - w, depth + 1, levels);
}

}  // namespace

double crossingWeight(const Eigen::MatrixXf& A, const std::vector<int>& p, const std::vector<int>& q, int levels) {
  checkPermutation(p, A.rows(), "crossingWeight", "p");
  checkPermutation(q, A.cols(), "crossingWeight", "q");
  checkLevels(levels, "crossingWeight", false);
  return crossingRec(A, p, q, 0, static_cast<int>(A.rows()), 0, static_cast<int>(A.cols()), 0, levels);
}

ReorderMethod parseReorderMethod(const std::string& name) {
  if (name == "none") return ReorderMethod::None;
  if (name == "kl") return ReorderMethod::KernighanLin;
  if (name == "metis") return ReorderMethod::Metis;
  throw InvalidInput("reorder method: expected one of none, kl, metis, got '" + name + "'");
}

std::string toString(ReorderMethod m) {
  switch (m) {
    case ReorderMethod::None: return "none";
    case ReorderMethod::KernighanLin: return "kl";
    case ReorderMethod::Metis: return "metis";
  }
  return "?";
}

// =================================================================================================================
// [SECTION] KL bisection
// =================================================================================================================
//
// Rows and columns form one vertex set of the bipartite graph (edge weight a_rc). σ = +1 on side 0, −1 on side 1.
// Move gain (decrease of E when the vertex alone changes side):
//   g_r = Σ_c a_rc [σ_c ≠ σ_r] − Σ_c a_rc [σ_c = σ_r] = −σ_r (A σ_col)_r,   g_c = −σ_c (Aᵀ σ_row)_c.
// Rows are adjacent only to columns, so swapping rows r0 (side 0) and r1 (side 1) gains exactly g_r0 + g_r1: the
// best row–row swap is the pair of per-side maxima (no pair search). Moving a row changes only column gains and
// vice versa:  row r leaves side σ_r:  g_c += 2 σ_r σ_c a_rc;   column c leaves σ_c:  g_r += 2 σ_c σ_r a_rc.
// Ordering: a sqrt-decomposition max structure (chunks of 64) per vertex type; after a column swap every row key
// changes and the row chunk maxima are rebuilt in O(n_r); a row swap touches two row chunks and rebuilds the n_c
// column maxima. A pass (n_r/2 + n_c/2 swaps) therefore costs O(n_r n_c) = O(dense size of the block), which is
// O(nnz(A)) at the paper's ~30% density, with no sorting and exact maxima (this replaces KL's sort; the paper's
// lazy sort plays the same role).

namespace {

constexpr float kNegInf = -std::numeric_limits<float>::infinity();

// Argmax of gain[i] over the unlocked items i on each side (ties → lowest index).
class MaxTracker {
 public:
  static constexpr int kChunk = 64;
  MaxTracker(int n, const float* gain, const std::uint8_t* side, const std::uint8_t* locked)
      : n_(n), gain_(gain), side_(side), locked_(locked) {
    const int nc = (n + kChunk - 1) / kChunk;
    for (int s = 0; s < 2; ++s) {
      cmax_[s].assign(static_cast<std::size_t>(nc), kNegInf);
      carg_[s].assign(static_cast<std::size_t>(nc), -1);
    }
  }
  void rebuildChunk(int k) {
    float m[2] = {kNegInf, kNegInf};
    int a[2] = {-1, -1};
    const int e = std::min(n_, (k + 1) * kChunk);
    for (int i = k * kChunk; i < e; ++i) {
      if (locked_[i]) continue;
      const int s = side_[i];
      if (a[s] < 0 || gain_[i] > m[s]) m[s] = gain_[i], a[s] = i;
    }
    for (int s = 0; s < 2; ++s) cmax_[s][static_cast<std::size_t>(k)] = m[s], carg_[s][static_cast<std::size_t>(k)] = a[s];
  }
  void rebuildAll() {
    for (int k = 0; k < static_cast<int>(cmax_[0].size()); ++k) rebuildChunk(k);
  }
  void rebuildItem(int i) { rebuildChunk(i / kChunk); }
  int argmax(int s) const {
    int best = -1;
    float bv = kNegInf;
    const std::vector<int>& ca = carg_[s];
    const std::vector<float>& cm = cmax_[s];
    for (std::size_t k = 0; k < ca.size(); ++k)
      if (ca[k] >= 0 && (best < 0 || cm[k] > bv)) bv = cm[k], best = ca[k];
    return best;
  }

 private:
  int n_;
  const float* gain_;
  const std::uint8_t* side_;
  const std::uint8_t* locked_;
  std::vector<float> cmax_[2];
  std::vector<int> carg_[2];
};

// Crossing weight of one bisection: Σ_{σ_r ≠ σ_c} a_rc (double accumulation).
double bisectionCut(const MapCM& Ab, const std::vector<std::uint8_t>& rs, const std::vector<std::uint8_t>& cs) {
  double e = 0.0;
  const Eigen::Index nr = Ab.rows();
  for (Eigen::Index c = 0; c < Ab.cols(); ++c) {
    const float* col = Ab.data() + c * Ab.outerStride();
    const std::uint8_t s = cs[static_cast<std::size_t>(c)];
    float acc = 0.0f;
    for (Eigen::Index r = 0; r < nr; ++r) acc += rs[static_cast<std::size_t>(r)] != s ? col[r] : 0.0f;
    e += acc;
  }
  return e;
}

struct Swap {
  bool row;
  int a, b;  // a was on side 0, b on side 1
};

// One KL pass from the sides in rs/cs. Leaves rs/cs at the best prefix of the greedy swap sequence. Returns the
// predicted gain of that prefix (0 when no prefix helps: sides unchanged).
double klPass(const MapCM& Ab, const Eigen::MatrixXf& At, std::vector<std::uint8_t>& rs, std::vector<std::uint8_t>& cs) {
  const int nr = static_cast<int>(Ab.rows()), nc = static_cast<int>(Ab.cols());
  Eigen::VectorXf sr(nr), sc(nc);  // σ
  for (int r = 0; r < nr; ++r) sr[r] = rs[static_cast<std::size_t>(r)] ? -1.0f : 1.0f;
  for (int c = 0; c < nc; ++c) sc[c] = cs[static_cast<std::size_t>(c)] ? -1.0f : 1.0f;
  Eigen::VectorXf gr = -(sr.array() * (Ab * sc).array()).matrix();
  Eigen::VectorXf gc = -(sc.array() * (At * sr).array()).matrix();
  std::vector<std::uint8_t> lr(static_cast<std::size_t>(nr), 0), lc(static_cast<std::size_t>(nc), 0);
  MaxTracker tr(nr, gr.data(), rs.data(), lr.data()), tc(nc, gc.data(), cs.data(), lc.data());
  tr.rebuildAll();
  tc.rebuildAll();

  std::vector<Swap> seq;
  seq.reserve(static_cast<std::size_t>(nr / 2 + nc / 2 + 2));
  double cum = 0.0, best = 0.0;
  std::size_t bestLen = 0;
  for (;;) {
    const int r0 = tr.argmax(0), r1 = tr.argmax(1), c0 = tc.argmax(0), c1 = tc.argmax(1);
    const bool haveRow = r0 >= 0 && r1 >= 0, haveCol = c0 >= 0 && c1 >= 0;
    if (!haveRow && !haveCol) break;
    const double rowGain = haveRow ? static_cast<double>(gr[r0]) + gr[r1] : -1e300;
    const double colGain = haveCol ? static_cast<double>(gc[c0]) + gc[c1] : -1e300;
    if (rowGain >= colGain) {
      // rows r0 (σ=+1) and r1 (σ=−1) change sides: g_c += 2 σ_c (a_r0c − a_r1c)
      gc.array() += 2.0f * sc.array() * (At.col(r0) - At.col(r1)).array();
      lr[static_cast<std::size_t>(r0)] = lr[static_cast<std::size_t>(r1)] = 1;
      rs[static_cast<std::size_t>(r0)] = 1, rs[static_cast<std::size_t>(r1)] = 0;
      sr[r0] = -1.0f, sr[r1] = 1.0f;
      tr.rebuildItem(r0);
      tr.rebuildItem(r1);
      tc.rebuildAll();
      seq.push_back({true, r0, r1});
      cum += rowGain;
    } else {
      gr.array() += 2.0f * sr.array() * (Ab.col(c0) - Ab.col(c1)).array();
      lc[static_cast<std::size_t>(c0)] = lc[static_cast<std::size_t>(c1)] = 1;
      cs[static_cast<std::size_t>(c0)] = 1, cs[static_cast<std::size_t>(c1)] = 0;
      sc[c0] = -1.0f, sc[c1] = 1.0f;
      tc.rebuildItem(c0);
      tc.rebuildItem(c1);
      tr.rebuildAll();
      seq.push_back({false, c0, c1});
      cum += colGain;
    }
    if (cum > best) best = cum, bestLen = seq.size();
  }
  // Best-prefix rule: undo the swaps after the best prefix.
  for (std::size_t k = seq.size(); k > bestLen; --k) {
    const Swap& s = seq[k - 1];
    std::vector<std::uint8_t>& side = s.row ? rs : cs;
    side[static_cast<std::size_t>(s.a)] = 0;
    side[static_cast<std::size_t>(s.b)] = 1;
  }
  return best;
}

// KL refinement of the input-order split (side 0 = the first splitPoint(n) items), up to maxPasses passes; a pass
// is kept only when the exact cut decreases. Stops between passes once `cancel` is set (runs inside OpenMP tasks:
// never throws for it; the caller does, after the parallel region).
void klBisect(const MapCM& Ab, int maxPasses, const CancelToken* cancel, std::vector<std::uint8_t>& rs,
              std::vector<std::uint8_t>& cs) {
  const int nr = static_cast<int>(Ab.rows()), nc = static_cast<int>(Ab.cols());
  rs.assign(static_cast<std::size_t>(nr), 1);
  cs.assign(static_cast<std::size_t>(nc), 1);
  std::fill(rs.begin(), rs.begin() + splitPoint(nr), 0);
  std::fill(cs.begin(), cs.begin() + splitPoint(nc), 0);
  if (maxPasses <= 0 || nr == 0 || nc == 0) return;
  const Eigen::MatrixXf At = Ab.transpose();
  double cut = bisectionCut(Ab, rs, cs);
  for (int pass = 0; pass < maxPasses && cut > 0.0; ++pass) {
    if (cancel && cancel->cancelled()) break;
    const std::vector<std::uint8_t> rs0 = rs, cs0 = cs;
    if (klPass(Ab, At, rs, cs) <= 0.0) break;
    const double after = bisectionCut(Ab, rs, cs);
    if (!(after < cut * (1.0 - 1e-7))) {  // float gain drift predicted a gain that is not real: keep the old split
      if (after >= cut) rs = rs0, cs = cs0;
      break;
    }
    cut = after;
  }
}

// =================================================================================================================
// [SECTION] recursion driver
// =================================================================================================================

struct Driver {
  const ReorderOptions& opt;
  int levels;
  std::vector<int>& p;
  std::vector<int>& q;
  const Progress& progress;
  const CancelToken* cancel;
  double totalWork, doneWork = 0.0;

  // Ab: the block of rows p[r0 .. r0+nr) and columns q[c0 .. c0+nc) (already in that local order). Runs inside the
  // OpenMP region: a cancelled run returns early (reorder() throws after the region).
  void run(const MapCM& Ab, int r0, int c0, int depth) {
    const int nr = static_cast<int>(Ab.rows()), nc = static_cast<int>(Ab.cols());
    if (depth >= levels || (nr <= 1 && nc <= 1)) return;
    if (cancel && cancel->cancelled()) return;
    std::vector<std::uint8_t> rs, cs;
    if (opt.method == ReorderMethod::Metis)
      detail::metisBisect(Ab, opt.seed, rs, cs);
    else
      klBisect(Ab, opt.maxPasses, cancel, rs, cs);
    // Stable partition: side-0 items first, each side in its previous relative order.
    std::vector<int> lr, lc;  // local indices in new order
    lr.reserve(static_cast<std::size_t>(nr));
    lc.reserve(static_cast<std::size_t>(nc));
    for (int s = 0; s < 2; ++s) {
      for (int r = 0; r < nr; ++r)
        if (rs[static_cast<std::size_t>(r)] == s) lr.push_back(r);
      for (int c = 0; c < nc; ++c)
        if (cs[static_cast<std::size_t>(c)] == s) lc.push_back(c);
    }
    const int h = splitPoint(nr), w = splitPoint(nc);
    FPLAY_ASSERT(static_cast<int>(std::count(rs.begin(), rs.end(), 0)) == h, "bisection must keep splitPoint(n_r) rows on side 0");
    FPLAY_ASSERT(static_cast<int>(std::count(cs.begin(), cs.end(), 0)) == w, "bisection must keep splitPoint(n_c) columns on side 0");
    {
      std::vector<int> tmp(p.begin() + r0, p.begin() + r0 + nr);
      for (int i = 0; i < nr; ++i) p[static_cast<std::size_t>(r0 + i)] = tmp[static_cast<std::size_t>(lr[static_cast<std::size_t>(i)])];
      tmp.assign(q.begin() + c0, q.begin() + c0 + nc);
      for (int j = 0; j < nc; ++j) q[static_cast<std::size_t>(c0 + j)] = tmp[static_cast<std::size_t>(lc[static_cast<std::size_t>(j)])];
    }
#pragma omp critical(fplay_reorder_progress)
    {
      doneWork += static_cast<double>(nr) * nc;
      report(progress, "reorder", std::min(1.0, doneWork / totalWork));
    }
    if (depth + 1 >= levels) return;
    // The two children are independent and write disjoint ranges of p and q: OpenMP tasks (the result does not
    // depend on the thread count). Small blocks stay in the current task.
    const bool big = static_cast<double>(nr) * nc > 65536.0;
    for (int s = 0; s < 2; ++s) {
#pragma omp task default(shared) firstprivate(s) if (big)
      {
        const int a = s ? h : 0, na = s ? nr - h : h, b = s ? w : 0, nb = s ? nc - w : w;
        Eigen::MatrixXf child(na, nb);
        for (int j = 0; j < nb; ++j) {
          const float* src = Ab.data() + static_cast<Eigen::Index>(lc[static_cast<std::size_t>(b + j)]) * Ab.outerStride();
          float* dst = child.data() + static_cast<Eigen::Index>(j) * na;
          for (int i = 0; i < na; ++i) dst[i] = src[lr[static_cast<std::size_t>(a + i)]];
        }
        run(child, r0 + a, c0 + b, depth + 1);
      }
    }
#pragma omp taskwait
  }
};

}  // namespace

Reordering reorder(const Eigen::MatrixXf& A, const ReorderOptions& options, const Progress& progress,
                   const CancelToken* cancel) {
  checkWeights(A, "reorder");
  checkLevels(options.levels, "reorder", true);
  if (options.maxPasses < 0)
    throw InvalidInput("reorder: maxPasses: expected >= 0, got " + std::to_string(options.maxPasses));
  if (!std::isfinite(options.weightExponent) || options.weightExponent <= 0.0f || options.weightExponent > 4.0f)
    throw InvalidInput("reorder: weightExponent: expected (0, 4], got " + std::to_string(options.weightExponent));
  if (options.weightExponent != 1.0f) {
    ReorderOptions o = options;
    o.weightExponent = 1.0f;
    // scalar pow of positive entries only: Eigen's packet pow goes through log(0) and raises FE_DIVBYZERO
    const float e = options.weightExponent;
    return reorder(A.unaryExpr([e](float a) { return a > 0.0f ? std::pow(a, e) : 0.0f; }), o, progress, cancel);
  }
  throwIfCancelled(cancel, "reorder");
  const int V = static_cast<int>(A.rows()), T = static_cast<int>(A.cols());
  const int levels = options.levels < 0 ? hssLevels(V, T) : options.levels;
  Reordering out;
  out.p.resize(static_cast<std::size_t>(V));
  out.q.resize(static_cast<std::size_t>(T));
  for (int i = 0; i < V; ++i) out.p[static_cast<std::size_t>(i)] = i;
  for (int j = 0; j < T; ++j) out.q[static_cast<std::size_t>(j)] = j;
  out.crossingBefore = crossingWeight(A, out.p, out.q, levels);
  if (options.method != ReorderMethod::None && V > 0 && T > 0) {
    const double total = std::max(1.0, 2.0 * V * static_cast<double>(T));
    Driver d{options, levels, out.p, out.q, progress, cancel, total};
#pragma omp parallel
#pragma omp single
    d.run(A, 0, 0, 0);
    throwIfCancelled(cancel, "reorder");
  }
  report(progress, "reorder", 1.0);
  out.crossingAfter = crossingWeight(A, out.p, out.q, levels);
  if (out.crossingAfter > out.crossingBefore) {  // each bisection only improves its own level; never return worse
    std::iota(out.p.begin(), out.p.end(), 0);
    std::iota(out.q.begin(), out.q.end(), 0);
    out.crossingAfter = out.crossingBefore;
  }
  return out;
}

}  // namespace fplay::core
