// representation_choice.h — the choice behind the player's `--repr auto` (issue 14 item 8): among candidate
// representations of B (representation.h), the smallest that meets an error budget, then the fastest to evaluate.
//
//   admissible  A = { c : e_rel(c) <= budget.relativeError (when set), e_max(c) <= budget.maxVertexError (when set),
//                         c runs on the active device, c's errors are known }
//   smallest    s = min_{c ∈ A} storage(c)
//   chosen        = argmin_{c ∈ A, storage(c) <= (1 + slack)·s} matvecMs(c)   (storage first; within `slack` of the
//                   smallest, the measured apply time decides; unmeasured candidates rank after measured ones, then
//                   by storage)
//   e_rel = ‖B − M‖_F / ‖B‖_F, e_max = max_v max_j ‖(B − M)(v, j)‖ (report.h; mesh units)
// dense (e = 0) is admissible under every budget, so a choice exists whenever dense is a candidate.
// The budget: the blob's recorded one (hss_blob.h ErrorBudget: what `facepack compress --rel-error /
// --max-error-mm` was asked for), else the default: relative error kDefaultRelativeError and, when the rig's unit is
// known (mesh_unit.h), max vertex error kDefaultMaxErrorMm.
// Pure: gathering the candidates (building, tuning, timing them) is the caller's (app/faceplay/representation_set.h).
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "core/hss_blob.h"
#include "core/mesh_unit.h"
#include "core/representation.h"

namespace fplay::core {

inline constexpr double kDefaultRelativeError = 2e-3;  ///< the default budget's ‖B − M‖_F / ‖B‖_F
inline constexpr double kDefaultMaxErrorMm = 0.1;      ///< the default budget's max vertex error when the unit is known
inline constexpr double kChoiceStorageSlack = 0.05;    ///< candidates within 5% of the smallest compete on speed

struct ChoiceBudget {
  double relativeError = 0;   ///< limit on e_rel (0 = none)
  double maxVertexError = 0;  ///< limit on e_max, mesh units (0 = none)
  std::string source;         ///< where it comes from ("blob x.hss (facepack compress's budget)", "default")
  bool admits(double relError, double maxVertexErr) const {
    return (relativeError <= 0 || relError <= relativeError) && (maxVertexError <= 0 || maxVertexErr <= maxVertexError);
  }
};

/// The default budget: relative error 2e-3, and 0.1 mm (in mesh units: 0.1 / unit.perMeshUnit) when unit.known().
ChoiceBudget defaultChoiceBudget(const ReportUnit& unit);
/// The limits a blob records (its `relativeError`, `maxVertexError`); InvalidInput naming `path` when it has none.
ChoiceBudget recordedChoiceBudget(const ErrorBudget& recorded, const std::string& path);

struct ChoiceCandidate {
  Representation representation = Representation::Dense;
  std::string label;            ///< "hss-banded (blob face.hss)", "vblock-fp16 (eps 2.1e-4, tuned to 2e-3)"
  std::size_t storageBytes = 0;
  double relativeError = 0;     ///< e_rel
  double maxVertexError = 0;    ///< e_max, mesh units
  std::string errorSource;      ///< "exact", "recorded by facepack compress", "measured"
  double matvecMs = -1;         ///< median apply() time on the active device, ms; < 0: not measured
  std::string excluded;         ///< non-empty: why it cannot be chosen (no path on the device, errors unknown)
};

struct RepresentationChoice {
  ChoiceBudget budget;
  std::vector<ChoiceCandidate> candidates;
  int chosen = -1;              ///< index into candidates; -1 when none is admissible
  std::string reason;           ///< one line: what was chosen and why
  const ChoiceCandidate& choice() const { return candidates.at(static_cast<std::size_t>(chosen)); }
};

/// Applies the rule above. denseBytes (3V·T·4) and lengthScale (mm per mesh unit, 1 when unknown) and unitName
/// only word the reason. InvalidInput when a candidate has a negative or non-finite error, or slack < 0.
RepresentationChoice chooseRepresentation(std::vector<ChoiceCandidate> candidates, const ChoiceBudget& budget,
                                          double denseBytes, double lengthScale = 1.0,
                                          const std::string& unitName = "mesh units",
                                          double slack = kChoiceStorageSlack);

/// One line per candidate, for the stats panel and --headless: "* vblock-fp16 ... 2.65 MB 14.5% rel 1.99e-3 max
/// 0.039 mm 0.71 ms: meets the budget" ('*' marks the choice; others say what they miss or why they were excluded).
std::vector<std::string> choiceLines(const RepresentationChoice& c, double denseBytes, double lengthScale = 1.0,
                                     const std::string& unitName = "mesh units");
/// "relative error <= 2e-3, max vertex error <= 0.1 mm (default)".
std::string describeBudget(const ChoiceBudget& b, double lengthScale = 1.0, const std::string& unitName = "mesh units");

}  // namespace fplay::core
