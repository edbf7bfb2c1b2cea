// background_build.h — builds "hss" / "hss-banded" for a rig on a worker thread, so the window keeps drawing and
// playing (the paper-scale rig takes ~10 s on 2 cores) while a progress bar shows the build's stage (reorder,
// hss, banded) and fraction. The window polls done() each frame and installs the result with
// RepresentationSet::adopt(); a build whose rig was replaced meanwhile is dropped. Not cancellable (buildHss has
// no cancellation point); destroying the handle does not wait: the thread owns the rig and its state until it ends.
// The window calls waitForBackgroundBuilds() before it returns, so no build thread outlives the program's exit.
#pragma once
#include <memory>
#include <string>
#include <utility>

#include "core/hss_matrix.h"
#include "core/representation.h"
#include "core/rig.h"

namespace fplay::app {

class BackgroundHssBuild {
 public:
  /// r: Hss or HssBanded (InvalidInput otherwise). Starts at once, with RepresentationSet's default options.
  BackgroundHssBuild(std::shared_ptr<const core::Rig> rig, core::Representation r);
  ~BackgroundHssBuild();
  BackgroundHssBuild(const BackgroundHssBuild&) = delete;
  BackgroundHssBuild& operator=(const BackgroundHssBuild&) = delete;

  core::Representation representation() const { return representation_; }
  const char* name() const { return core::representationName(representation_); }
  const core::Rig* rig() const { return rig_.get(); }
  bool done() const;
  /// The latest progress report: stage and fraction in [0, 1] ("starting", 0 before the first).
  std::pair<std::string, double> progress() const;
  double seconds() const;  ///< since the start (frozen at the end)
  /// After done(): the built matrix, or rethrows the build's exception.
  std::shared_ptr<core::HssMatrix> result() const;

 private:
  struct State;
  std::shared_ptr<State> s_;
  std::shared_ptr<const core::Rig> rig_;
  core::Representation representation_;
};

/// Blocks until every build thread started by BackgroundHssBuild (dropped ones too) has ended; returns how many were
/// still running when called.
int waitForBackgroundBuilds();

}  // namespace fplay::app
