// representation_set.h — the representations of B the player can switch between live, built lazily on first use:
//   dense (core/dense_operator.h, the reference; always present)
//   csr, vblock, vblock-fp16, pca, local-pca, active-dense (core/operator_registry.h: makeOperator)
//   hss, hss-banded: from the .hss blob beside the rig when it exists (core/hss_blob.h, fingerprint-checked), else
//   built in-process with default HssOptions (core/hss_build.h; BandedMode::All for hss-banded)
// All are CPU operators; app/faceplay/cuda_frame_evaluator.h runs dense, hss and hss-banded on a CUDA device.
#pragma once
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "core/blendshape_operator.h"
#include "core/hss_build.h"
#include "core/progress.h"
#include "core/rig.h"

namespace fplay::core {
struct HssBlob;
class HssMatrix;
}

namespace fplay::app {

class RepresentationSet {
 public:
  /// Shares the rig (B is read by the builders). Builds "dense" now.
  explicit RepresentationSet(std::shared_ptr<const core::Rig> rig);
  ~RepresentationSet();

  /// Loads the .hss blob at path for this rig (loadHssBlobFor) as "hss" or "hss-banded" (by its banded mode),
  /// replacing only that name's blob or build. Throws FileError (unreadable, corrupt, made for another rig); on
  /// failure the set is unchanged.
  void attachBlob(const std::string& path);
  /// Path of the last attached blob ("" when none).
  const std::string& blobPath() const { return blobPath_; }

  /// Every name get() accepts, in menu order.
  std::vector<std::string> names() const;
  /// Built (or building-on-demand) operator. Throws InvalidInput("representation: expected one of dense, csr, ...,
  /// got \"x\"") for unknown names; the builders' exceptions pass through.
  const core::BlendshapeOperator& get(const std::string& name, const core::Progress& progress = core::Progress());
  bool built(const std::string& name) const { return ops_.count(name) != 0; }
  const core::BlendshapeOperator& dense() const { return *ops_.at("dense"); }
  /// The HSS matrix behind "hss" / "hss-banded" once get(name) has built or loaded it (the CUDA evaluator uploads
  /// it), else null. Valid as long as the set and that operator live.
  const core::HssMatrix* hssMatrix(const std::string& name) const;
  /// "blob <path>" / "built in-process" / "" for non-HSS representations.
  std::string origin(const std::string& name) const;
  /// The options get() builds "hss" / "hss-banded" with (default τ and depth; BandedMode::All for hss-banded).
  /// InvalidInput for any other name.
  static core::HssOptions defaultHssOptions(const std::string& name);
  /// Installs an HssMatrix built elsewhere (background_build.h) as "hss" / "hss-banded", replacing that name's
  /// blob or build. InvalidInput when the name is not an HSS one or H's size or banded-ness does not fit.
  void adopt(const std::string& name, std::shared_ptr<core::HssMatrix> H);
  const std::shared_ptr<const core::Rig>& rigPtr() const { return rig_; }

 private:
  std::shared_ptr<const core::Rig> rig_;
  std::map<std::string, std::unique_ptr<core::BlendshapeOperator>> ops_;
  struct Attached {
    std::shared_ptr<core::HssBlob> blob;
    std::string path;
  };
  std::map<std::string, Attached> blobs_;  ///< by name: "hss" and "hss-banded" may each come from a blob
  std::shared_ptr<void> builtHss_[2];
  std::string blobPath_;
};

}  // namespace fplay::app
