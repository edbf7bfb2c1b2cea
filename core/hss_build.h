// hss_build.h — dense B (3V x T) → HSS H with permutations (paper 3.2), optionally banded Householder (Irving 2011).
//
// Each compression SVD is truncated at σ_i <= τ σ_1 of that block. Leaves: D_k = A(r_k,c_k), U_k from the SVD of
// the off-diagonal block row A(r_k, ~c_k), V_k from the off-diagonal block column A(~r_k, c_k)ᵀ. Inner nodes
// compress their block rows/columns seen through the children's bases (nested bases, see hss_matrix.h).
// Error bound: documented in docs/hss.md and tested in tests/core/hss_build_test.cpp.
#pragma once
#include <Eigen/Core>
#include <string>

#include "core/cluster_tree.h"
#include "core/enum_names.h"
#include "core/hss_matrix.h"
#include "core/progress.h"
#include "core/reorder.h"

namespace fplay::core {

enum class BandedMode { None, All, TransferOnly };  ///< which bases get the banded Householder form
/// The one name table of BandedMode: CLI values, reports, and (by position: 0, 1, 2) the .hss header's code.
inline constexpr EnumName<BandedMode> kBandedModeNames[] = {
    {BandedMode::None, "none"}, {BandedMode::All, "all"}, {BandedMode::TransferOnly, "transfer"}};

struct HssOptions {
  float tau = 1e-3f;                ///< relative truncation tolerance per block (σ_i <= τ σ_1 dropped); >= 0
  /// Global truncation: also drop σ_i <= globalTau·‖B‖_F in every compression (the same absolute bar for every
  /// block: blocks that move little keep few directions; docs/hss.md "Global truncation"). 0 = off (the paper's
  /// relative rule alone). In [0, 1). A blob saved with it > 0 records it (hss_blob.h, format version 4).
  float globalTau = 0.0f;
  int levels = -1;                  ///< tree depth; -1 = hssLevels(V, T, banded)
  BandedMode banded = BandedMode::None;
  ReorderOptions reorder;           ///< reordering applied first (method None keeps the input order)
  /// Storage of the generators and D blocks (hss_precision.h): F32 (the paper's), or F16 / BF16 with float32
  /// accumulation. Applied last, to the finished matrix; banded taus stay float32.
  Precision precision = Precision::F32;
};

/// Default tree depth for a banded mode: defaultTreeLevels(V, T, hssLeafVertices(banded)) (cluster_tree.h), i.e.
/// leaves of about hssLeafVertices vertices, 1 <= L with 2^L <= V (0 when V < 2 or T < 2). Columns are split
/// alongside the rows while they last; below floor(log2 T) levels a node's columns run out and its leaves hold rows
/// only (D_k is |r_k| x 0): the lower levels then compress the row space alone, as nested bases of every target.
/// Measured on ICT-FaceKit and the paper-scale synthetic rig: docs/hss.md, "Tree depth".
int hssLevels(int nVertices, int nTargets, BandedMode banded = BandedMode::None);
/// Vertices per leaf that hssLevels aims for: kDenseLeafVertices = 256 for dense bases (None, TransferOnly: fastest
/// matvec), kBandedLeafVertices = 16 for banded bases (All: smallest storage).
int hssLeafVertices(BandedMode banded);

struct HssBuildTimings {
  double reorderSeconds = 0, hssSeconds = 0, bandedSeconds = 0;  ///< the paper's Table 2 columns
  // Build report (additive): the a-posteriori error bound of docs/hss.md, ‖B − P·H·Q‖_F <= discardedFrobenius
  // (before float rounding of the stored generators), with discardedFrobenius = sqrt(Σ over every compression of
  // Σ of its dropped σ_i²). A-priori: discardedFrobenius <= τ·sqrt(2·L·maxDropped)·‖B‖_F.
  double discardedFrobenius = 0;  ///< sqrt(Σ dropped σ_i²) over all U and V compressions
  double normFrobenius = 0;       ///< ‖B‖_F
  int maxDropped = 0;             ///< most singular values dropped by any one compression
};

/// Builds PHQ ≈ B. B: 3V x T (finite, else InvalidInput). Deterministic. `cancel` (optional) is polled by the
/// reordering (reorder.h), between tree levels of the HSS and banded stages and before each node's work inside a
/// level; a cancelled build throws Cancelled naming the stage ("reorder", "hss", "banded"), never from inside an
/// OpenMP region. An uncancelled build is the same with or without a token.
HssMatrix buildHss(const Eigen::MatrixXf& B, const HssOptions& options = HssOptions(),
                   const Progress& progress = Progress(), HssBuildTimings* timings = nullptr,
                   const CancelToken* cancel = nullptr);

/// "none" | "all" | "transfer" (kBandedModeNames); else InvalidInput listing them.
BandedMode parseBandedMode(const std::string& name);
std::string toString(BandedMode m);

}  // namespace fplay::core
