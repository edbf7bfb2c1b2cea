// report.h — how close an operator M is to the rig's dense B, and how fast it applies: the error and timing
// figures of `facepack verify`, `facepack table` and bench/compression_bench.cpp (the paper's Tables 1, 3, 4).
//
//   relativeError      ‖B − M‖_F / ‖B‖_F                          (Table 3 "Rel. Error")
//   e_v                max_j ‖(B − M)(3v..3v+2, j)‖, the worst single target at weight 1, mesh units
//   maxVertexError     max_v e_v;  p99VertexError = the 99th percentile of e_v over vertices (nearest rank)
//   clipMaxVertexError max over sampled clip frames t of max_v ‖((B − M) f(x(t)))_v‖  (-1 when the rig has no clip)
//   poseMaxVertexError same over `randomPoses` seeded random poses (each control on with probability 0.3, value
//                      uniform in (0,1]); exercises correctives and in-betweens even when a rig has no clip
//   allOnMaxVertexError the frame with every control at 1 (the paper's Fig. 10 stress pose)
// M's entries are read through vertexRows() in chunks (all operators), except HSS ones (representation.h: isHss),
// read through applyBatch() on unit vectors (T applies), whichever is cheaper for that representation.
// Cost O(3V·T) + the reads; the frames cost one dense GEMV + one apply each.
#pragma once
#include <Eigen/Core>
#include <string>

#include <vector>

#include "core/blendshape_operator.h"
#include "core/hss_matrix.h"
#include "core/progress.h"
#include "core/representation.h"
#include "core/rig.h"

namespace fplay::core {

struct ErrorOptions {
  int clipFrames = 120;     ///< frames sampled evenly over each clip (>= 1)
  int randomPoses = 32;     ///< random poses (>= 0)
  unsigned seed = 1;
};

struct ErrorReport {
  double relativeError = 0;
  double maxVertexError = 0;
  double p99VertexError = 0;
  double clipMaxVertexError = -1;
  int clipFramesSampled = 0;
  double poseMaxVertexError = 0;
  double allOnMaxVertexError = 0;
};

/// Compares M with rig.B (same shape, else InvalidInput naming both shapes).
ErrorReport compareToDense(const Rig& rig, const BlendshapeOperator& M, const ErrorOptions& options = ErrorOptions());

/// relativeError alone (the tuning's measure, baseline_tuning.h): ‖B − M‖_F / ‖B‖_F, M's entries read as
/// compareToDense reads them (the same sums). InvalidInput naming both shapes when they differ. B = 0 → ‖M‖_F.
double relativeErrorToDense(const Eigen::MatrixXf& B, const BlendshapeOperator& M);

/// Median wall time of `runs` calls of M.apply() (after 2 warm-up calls) on a fixed seeded random w with about
/// `activeFraction` of the weights nonzero (1 = all), in milliseconds. runs >= 1.
double medianApplyMs(const BlendshapeOperator& M, int runs, double activeFraction = 1.0, unsigned seed = 1);

/// One row of this rig's version of the paper's Tables 1 and 3: a representation's storage, error and speed.
struct TableRow {
  std::string name;
  std::size_t storageBytes = 0;
  double fractionOfDense = 0;   ///< storageBytes / (3V·T·4)
  ErrorReport error;
  double matvecMs = 0;          ///< median CPU apply() time, all weights nonzero
  double buildSeconds = 0;      ///< time to build the representation from dense B (HSS: 0, it comes built)
  // A lossy baseline tuned to a target relative error (baseline_tuning.h); empty / 0 for untuned rows.
  std::string tunedTo;          ///< what set the target: an HSS row's name ("hss-banded") or "--at-error"
  double targetError = 0;       ///< the relative error it was tuned to
  double parameter = 0;         ///< the tuned drop threshold eps (vblock*) or τ (pca, local-pca)
  bool targetMet = false;       ///< relative error within the tolerance of targetError (else rank-quantized or
                                ///< below fp16 rounding; see baseline_tuning.h)
};

struct TableOptions {
  int runs = 31;                          ///< apply() calls per timing (median), >= 1
  float pcaTau = 1e-2f;                   ///< PCA / local PCA τ (paper Table 1)
  std::vector<Representation> only;       ///< representations to include (empty = all; HSS ones come from `hss`)
  ErrorOptions error;
  bool tuneToHss = true;                  ///< add the lossy baselines tuned to each HSS row's relative error
  double atError = 0;                     ///< > 0: also add them tuned to this relative error
  double tuneTolerance = 0.02;            ///< relative tolerance of the tuning
};

/// Builds every non-HSS representation of representation.h (or of options.only) over rig.B at its default
/// parameters, plus one hss / hss-banded row per HssMatrix in `hss`; then, for each HSS row (tuneToHss) and for
/// atError, every tunable baseline (baseline_tuning.h: vblock, vblock-fp16, pca, local-pca, within options.only)
/// tuned to that relative error, right after the HSS row it matches (the --at-error rows last). Measures each.
/// Progress stage "table: <name>". Cost: each representation's build (+ tuning) + compareToDense + runs applies.
std::vector<TableRow> representationTable(const Rig& rig, const std::vector<const HssMatrix*>& hss,
                                           const TableOptions& options = TableOptions(),
                                           const Progress& progress = Progress());

}  // namespace fplay::core
