// representation_set.h — the representations of B the player can switch between live (core/representation.h's
// table), built lazily on first use:
//   dense (core/dense_operator.h, the reference; always present)
//   csr, vblock, vblock-fp16, pca, local-pca, active-dense (core/operator_registry.h: makeOperator)
//   hss, hss-banded: from a .hss blob (core/hss_blob.h, fingerprint-checked; each name keeps its own blob), else
//   built in-process with default HssOptions (core/hss_build.h; BandedMode::All for hss-banded), or adopted from a
//   background build (background_build.h)
// All are CPU operators; app/faceplay/cuda_frame_evaluator.h runs the `cudaRuns` ones on a CUDA device.
#pragma once
#include <array>
#include <memory>
#include <string>
#include <vector>

#include "core/blendshape_operator.h"
#include "core/hss_build.h"
#include "core/progress.h"
#include "core/representation.h"
#include "core/rig.h"

namespace fplay::core {
class HssMatrix;
}

namespace fplay::app {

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
  /// "blob <path>" / "built in-process (default options)" / "built on first use" for HSS representations, "" else.
  std::string origin(core::Representation r) const;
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
  };
  Slot& slot(core::Representation r) { return slots_[static_cast<std::size_t>(r)]; }
  const Slot& slot(core::Representation r) const { return slots_[static_cast<std::size_t>(r)]; }
  /// Replaces r's slot with the operator over H (validated first: on failure nothing changes).
  void install(core::Representation r, std::shared_ptr<const core::HssMatrix> H, const std::string& blobPath);

  std::shared_ptr<const core::Rig> rig_;
  std::array<Slot, core::kRepresentationCount> slots_;
  std::string blobPath_;
};

}  // namespace fplay::app
