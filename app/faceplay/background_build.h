// background_build.h — builds "hss" / "hss-banded" for a rig on a worker thread, so the window keeps drawing and
// playing (the paper-scale rig takes ~10 s on 2 cores) while a progress bar shows the build's stage (reorder,
// hss, banded) and fraction. PlayerSession owns the builds (player_session.h: startBuild, pollBuild, cancelBuild):
// it installs a finished one with RepresentationSet::adopt(), and cancels and keeps joining the ones it drops
// (another rig opened, Cancel pressed). Destroying a BackgroundHssBuild cancels it and joins its thread, so no
// build thread outlives its owner. Cancellation is cooperative: core::buildHss polls the CancelToken at its safe
// points (between levels) and throws core::Cancelled.
#pragma once
#include <memory>
#include <string>
#include <thread>
#include <utility>

#include "core/hss_matrix.h"
#include "core/progress.h"
#include "core/representation.h"
#include "core/rig.h"

namespace fplay::app {

class BackgroundHssBuild {
 public:
  /// r: Hss or HssBanded (InvalidInput otherwise). Starts at once, with RepresentationSet's default options.
  BackgroundHssBuild(std::shared_ptr<const core::Rig> rig, core::Representation r);
  /// Cancels and waits for the thread.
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
  /// After done(): the built matrix, or rethrows the build's exception (core::Cancelled after cancel()).
  std::shared_ptr<core::HssMatrix> result() const;
  /// Asks the build to stop at its next safe point. Returns at once; done() follows.
  void cancel() { token_.cancel(); }
  bool cancelled() const { return token_.cancelled(); }

 private:
  struct State;
  std::unique_ptr<State> s_;
  std::shared_ptr<const core::Rig> rig_;
  core::Representation representation_;
  core::CancelToken token_;
  std::thread thread_;  ///< last: starts after the members it reads are constructed
};

}  // namespace fplay::app
