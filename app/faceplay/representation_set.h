// representation_set.h — the representations of B the player can switch between live (core/representation.h's
// table), built lazily on first use:
//   dense (core/dense_operator.h, the reference; always present)
//   csr, vblock, vblock-fp16, pca, local-pca, active-dense (core/operator_registry.h: makeOperator)
//   hss, hss-banded: from a .hss blob (core/hss_blob.h, fingerprint-checked; each name keeps its own blob), else
//   built in-process with default HssOptions (core/hss_build.h; BandedMode::All for hss-banded), or adopted from a
//   background build (background_build.h)
//   auto (--repr auto, chooseAutomatically): core/representation_choice.h's rule over dense, the HSS representations
//   present (the blob beside the rig, or built), and vblock-fp16 / vblock tuned to the budget (core/baseline_tuning.h);
//   the chosen baseline is installed as its representation (origin() says so)
// All are CPU operators; app/faceplay/cuda_frame_evaluator.h runs the `cudaRuns` ones on a CUDA device.
#pragma once
#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "core/blendshape_operator.h"
#include "core/hss_build.h"
#include "core/progress.h"
#include "core/representation.h"
#include "core/representation_choice.h"
#include "core/rig.h"

namespace fplay::core {
class HssMatrix;
}

namespace fplay::app {

/// What chooseAutomatically may spend and where the result runs.
struct AutoChoiceOptions {
  std::string meshUnit;         ///< the rig's unit (mesh_unit.h: "" = known rigs): the default budget's mm limit
  bool cudaDevice = false;      ///< the frames run on CUDA: only its representations (core/representation.h cudaRuns)
  double errorSeconds = 2.0;    ///< most time spent measuring an HSS matrix's errors when no blob records them
  double timingSeconds = 0.5;   ///< about the most time spent timing the admissible candidates' apply(), together
};

class RepresentationSet {
 public:
  /// Shares the rig (B is read by the builders). Builds dense now.
  explicit RepresentationSet(std::shared_ptr<const core::Rig> rig);

  /// Loads the .hss blob at path for this rig (loadHssBlobFor) as hss or hss-banded (by its banded mode),
  /// replacing only that representation's blob or build. Throws FileError (unreadable, corrupt, made for another
  /// rig); on failure the set is unchanged.
  void attachBlob(const std::string& path);
  /// Path of the last attached blob ("" when none).
  const std::string& blobPath() const { return blobPath_; }

  /// Built (or building-on-demand) operator; the builders' exceptions pass through.
  const core::BlendshapeOperator& get(core::Representation r, const core::Progress& progress = core::Progress());
  bool built(core::Representation r) const { return slot(r).op != nullptr; }
  const core::BlendshapeOperator& dense() const { return *slot(core::Representation::Dense).op; }
  /// The HSS matrix behind hss / hss-banded once get(r) has built or loaded it (the CUDA evaluator uploads it),
  /// else null (also for every non-HSS r). Valid as long as the set and that operator live.
  const core::HssMatrix* hssMatrix(core::Representation r) const { return slot(r).H.get(); }
  /// "blob <path>" / "built in-process (default options)" / "built on first use" for HSS representations; for a
  /// baseline chooseAutomatically installed, how it was tuned; "" else.
  std::string origin(core::Representation r) const;
  /// `--repr auto` (core/representation_choice.h): the budget is the attached blob's record, else the default (2e-3,
  /// 0.1 mm when the unit is known). Candidates: dense (exact); hss / hss-banded where built or loaded (errors
  /// from the blob's record, else measured when T applies fit options.errorSeconds, else excluded); on the CPU,
  /// vblock-fp16 and vblock tuned to 98% of the budget's relative error (its default when the budget has none)
  /// and checked against every limit. The admissible ones are timed (medianApplyMs, bounded by
  /// options.timingSeconds; CPU time, also when cudaDevice). The chosen baseline replaces that representation's
  /// slot (the others are dropped): call it before an evaluator holds that operator (startSession does). Returns
  /// the choice (also kept: autoChoice()); the caller switches to it.
  /// Cost on ICT (80k x 57): docs/benchmarks.md "issue 14 item 8".
  const core::RepresentationChoice& chooseAutomatically(const AutoChoiceOptions& options = AutoChoiceOptions());
  /// The last chooseAutomatically result for this rig, or null.
  const core::RepresentationChoice* autoChoice() const { return autoChoice_ ? &*autoChoice_ : nullptr; }
  /// The unit the choice's errors are worded in (mm per mesh unit, 1 when unknown) and its name.
  double autoLengthScale() const { return autoLengthScale_; }
  const std::string& autoUnitName() const { return autoUnitName_; }
  /// The options get() builds hss / hss-banded with (default τ and depth; BandedMode::All for hss-banded).
  /// InvalidInput ("HSS representation: expected \"hss\" or \"hss-banded\", got \"pca\"") for the others.
  static core::HssOptions defaultHssOptions(core::Representation r);
  /// Installs an HssMatrix built elsewhere (background_build.h) as hss / hss-banded, replacing that one's blob or
  /// build. InvalidInput when r is not an HSS representation or H's size or banded-ness does not fit.
  void adopt(core::Representation r, std::shared_ptr<const core::HssMatrix> H);
  const std::shared_ptr<const core::Rig>& rigPtr() const { return rig_; }

 private:
  /// One representation: its operator and, for HSS ones, the matrix it wraps (owned, or aliasing a blob).
  struct Slot {
    std::shared_ptr<const core::HssMatrix> H;          ///< declared before op: op is destroyed first
    std::unique_ptr<core::BlendshapeOperator> op;
    std::string blobPath;                               ///< "" unless H comes from a blob
    std::string note;                                   ///< a tuned baseline's origin (chooseAutomatically)
  };
  Slot& slot(core::Representation r) { return slots_[static_cast<std::size_t>(r)]; }
  const Slot& slot(core::Representation r) const { return slots_[static_cast<std::size_t>(r)]; }
  /// Replaces r's slot with the operator over H (validated first: on failure nothing changes).
  void install(core::Representation r, std::shared_ptr<const core::HssMatrix> H, const std::string& blobPath);

  std::shared_ptr<const core::Rig> rig_;
  std::array<Slot, core::kRepresentationCount> slots_;
  std::string blobPath_;
  std::optional<core::ErrorBudget> blobBudget_;  ///< the attached blob's record
  std::optional<core::RepresentationChoice> autoChoice_;
  double autoLengthScale_ = 1.0;
  std::string autoUnitName_ = "mesh units";
};

}  // namespace fplay::app
