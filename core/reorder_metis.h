// reorder_metis.h — internal: one balanced row–column bisection by METIS (reorder.cpp calls it for
// ReorderMethod::Metis). Not part of the public core API.
//
// Graph: the bipartite graph of the block, vertices = n_r rows then n_c columns, an edge (r, c) for every a_rc > 0
// with integer weight w_rc = max(1, round(a_rc / max(a) · W)), W = min(1000, 2^30 / nnz) (so the total weight
// fits METIS's 32-bit idx_t). ncon = 2 balance constraints: rows weigh (1, 0), columns (0, 1), so both rows and
// columns are balanced. METIS_PartGraphRecursive, nparts = 2, METIS_OPTION_SEED = seed, random matching.
// Then exact balance: the overfull side of rows (columns) gives up the rows (columns) with the largest move gain
// g = Σ_{other side} a − Σ_{same side} a (rows are adjacent only to columns, so the gains of rows are independent
// of each other and the greedy choice is exact) until side 0 holds exactly splitPoint(n_r) rows and
// splitPoint(n_c) columns. Cost: METIS O(nnz) (multilevel) + O(n_r n_c) for the gains.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <vector>

namespace fplay::core::detail {

/// Ab: n_r x n_c non-negative block weights. Writes side 0/1 for every row and column, with exactly
/// splitPoint(n_r) rows and splitPoint(n_c) columns on side 0 (cluster_tree.h). Deterministic for a given seed,
/// also when called from several threads at once (the METIS call itself is serialized).
/// If METIS reports an error the input-order split is kept (still exactly balanced).
void metisBisect(const Eigen::Ref<const Eigen::MatrixXf>& Ab, unsigned seed, std::vector<std::uint8_t>& rowSide,
                 std::vector<std::uint8_t>& colSide);

/// Moves the cheapest rows / columns off the overfull side until side 0 has exactly splitPoint(n) of each
/// (used after METIS; exposed for tests).
void rebalanceExact(const Eigen::Ref<const Eigen::MatrixXf>& Ab, std::vector<std::uint8_t>& rowSide,
                    std::vector<std::uint8_t>& colSide);

}  // namespace fplay::core::detail
