// background_build.cpp — the worker thread behind BackgroundHssBuild (joined by its destructor).
#include "app/faceplay/background_build.h"

#include <chrono>
#include <exception>
#include <mutex>

#include "app/faceplay/representation_set.h"
#include "core/error.h"
#include "core/hss_build.h"

namespace fplay::app {

struct BackgroundHssBuild::State {
  mutable std::mutex m;
  bool done = false;
  std::string stage = "starting";
  double fraction = 0.0;
  std::chrono::steady_clock::time_point t0 = std::chrono::steady_clock::now(), t1;
  std::shared_ptr<core::HssMatrix> H;
  std::exception_ptr error;
};

BackgroundHssBuild::BackgroundHssBuild(std::shared_ptr<const core::Rig> rig, core::Representation r)
    : s_(std::make_unique<State>()), rig_(std::move(rig)), representation_(r) {
  const core::HssOptions o = RepresentationSet::defaultHssOptions(r);  // InvalidInput for other representations
  if (!rig_) throw InvalidInput("background build: no rig");
  thread_ = std::thread([s = s_.get(), rig = rig_, o, token = &token_] {
    std::shared_ptr<core::HssMatrix> H;
    std::exception_ptr err;
    try {
      const core::Progress progress = [s](const std::string& stage, double f) {
        const std::lock_guard<std::mutex> lock(s->m);
        s->stage = stage;
        s->fraction = f;
      };
      H = std::make_shared<core::HssMatrix>(core::buildHss(rig->B, o, progress, nullptr, token));
    } catch (...) {
      err = std::current_exception();
    }
    const std::lock_guard<std::mutex> lock(s->m);
    s->H = std::move(H);
    s->error = err;
    s->t1 = std::chrono::steady_clock::now();
    s->done = true;
  });
}

BackgroundHssBuild::~BackgroundHssBuild() {
  cancel();
  if (thread_.joinable()) thread_.join();
}

bool BackgroundHssBuild::done() const {
  const std::lock_guard<std::mutex> lock(s_->m);
  return s_->done;
}

std::pair<std::string, double> BackgroundHssBuild::progress() const {
  const std::lock_guard<std::mutex> lock(s_->m);
  return {s_->stage, s_->fraction};
}

double BackgroundHssBuild::seconds() const {
  const std::lock_guard<std::mutex> lock(s_->m);
  const auto end = s_->done ? s_->t1 : std::chrono::steady_clock::now();
  return std::chrono::duration<double>(end - s_->t0).count();
}

std::shared_ptr<core::HssMatrix> BackgroundHssBuild::result() const {
  const std::lock_guard<std::mutex> lock(s_->m);
  if (!s_->done) throw AssertionError("BackgroundHssBuild::result() before done()");
  if (s_->error) std::rethrow_exception(s_->error);
  return s_->H;
}

}  // namespace fplay::app
