// reorder.h — vertex-block reordering of B for HSS (paper 3.1).
//
// Given the V x T matrix A of 3x1 block norms, A(v, j) = ‖B(3v..3v+2, j)‖, find a row permutation p and a column
// permutation q by recursive simultaneous bisection. Each bisection splits the current rows R and columns C into
// equal halves R = R1 ⊔ R2, C = C1 ⊔ C2 minimizing the crossing weight
//   E = Σ |A(R1, C2)| + Σ |A(R2, C1)|
// then recurses into the diagonal blocks (R1, C1) and (R2, C2), down to `levels` levels (the HSS tree depth).
// Methods: Kernighan–Lin generalized to one set of rows and columns (row–row or column–column swaps only, lazy
// gain ordering, best-prefix rule) and METIS (multilevel balanced min-cut on the bipartite row–column graph).
#pragma once
#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/progress.h"

namespace fplay::core {

enum class ReorderMethod { None, KernighanLin, Metis };

struct ReorderOptions {
  ReorderMethod method = ReorderMethod::KernighanLin;
  int levels = -1;     ///< bisection depth; -1 = the HSS depth hssLevels(V, T) (hss_build.h)
  int maxPasses = 8;   ///< KL passes per bisection (stops early when a pass gains nothing)
  unsigned seed = 1;   ///< deterministic tie-breaking / METIS seed
  /// Edge weights are A(v,j)^weightExponent; 1 = the paper's |a|. crossingBefore/After are reported for these
  /// weights. In (0, 4]. (On ICT-FaceKit, 0.5 gave a smaller HSS than both 1 and no reordering: docs/hss-reorder.md.)
  float weightExponent = 1.0f;
};

struct Reordering {
  std::vector<int> p;  ///< V entries: permuted vertex i = original vertex p[i]
  std::vector<int> q;  ///< T entries: permuted column j = original column q[j]
  double crossingBefore = 0.0;  ///< Σ over all bisection levels of E in the input order (same tree split)
  double crossingAfter = 0.0;   ///< same, after reordering
};

/// The one split rule shared by reorder(), crossingWeight() and the HSS tree (hss_build.cpp): a range of n items
/// (vertices of a node's row range, or columns of its column range) splits into a first half (child(0)) of
/// splitPoint(n) = floor(n / 2) items and a second half (child(1)) of n - splitPoint(n) items. Recursing this on
/// rows and columns independently for `levels` levels gives the 2^levels leaf blocks (r_k, c_k).
inline int splitPoint(int n) { return n / 2; }

/// A(v,j) = ‖B(3v..3v+2, j)‖: V x T. B is 3V x T.
Eigen::MatrixXf blockNorms(const Eigen::MatrixXf& B);

/// Total crossing weight of the recursive split of A (rows/columns taken in the given order, halves by count)
/// over `levels` levels.
double crossingWeight(const Eigen::MatrixXf& A, const std::vector<int>& p, const std::vector<int>& q, int levels);

/// Reorders A (V x T block norms). Deterministic for given options (independent of the OpenMP thread count: the
/// two halves of each bisection recurse as OpenMP tasks). `progress` calls are serialized but may come from
/// OpenMP worker threads. Cost per KL pass O(n_r n_c) per block, < 2VT per pass over the whole recursion
/// (docs/hss-reorder.md). `cancel` (optional) is polled before every bisection and between KL passes; once it is
/// set the remaining bisections are skipped and reorder throws Cancelled("reorder") after its parallel region.
Reordering reorder(const Eigen::MatrixXf& A, const ReorderOptions& options = ReorderOptions(),
                   const Progress& progress = Progress(), const CancelToken* cancel = nullptr);

ReorderMethod parseReorderMethod(const std::string& name);  ///< "none" | "kl" | "metis"; else InvalidInput listing them
std::string toString(ReorderMethod m);

}  // namespace fplay::core
