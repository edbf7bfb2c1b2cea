// review_screen.cpp — the review window's state: trial clock, answer form, keys, navigation (review_screen.h).
#include "app/faceplay/review_screen.h"

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "app/faceplay/evaluator_device.h"
#include "core/error.h"
#include "core/review_results.h"
#include "core/rig_io.h"

namespace fplay::app {

ReviewScreen::ReviewScreen(std::unique_ptr<ReviewSession> session, const std::string& device, std::ostream* log)
    : session_(std::move(session)), view_(device), log_(log) {
  if (!session_) throw InvalidInput("ReviewScreen: expected a review session, got none");
  std::error_code ec;
  const std::filesystem::path abs = std::filesystem::absolute(session_->path(), ec);
  resultsPath_ = ec ? session_->path() : abs.lexically_normal().string();
  view_.frameCamera(*session_);
  if (session_->finished()) phase_ = ReviewPhase::Finished;
}

void ReviewScreen::stop(const std::exception& e) {
  phase_ = ReviewPhase::Stopped;
  failure_ = e.what();
  drag_ = CameraDrag();
}

void ReviewScreen::frame(render::Renderer& renderer, const FrameSize& size, double now) {
  viewHeight_ = std::max(reviewLayout(size, mode()).views[0].height, 1);
  if (phase_ != ReviewPhase::Trial) {
    view_.clear(renderer, size);
    return;
  }
  if (!trialStart_) trialStart_ = now;
  try {
    view_.evaluate(*session_, renderer, session_->controls(trialSeconds(now)));
    view_.draw(*session_, renderer, size, flipShown(now).value_or(ReviewSide::First));
  } catch (const std::exception& e) {
    stop(e);
    view_.clear(renderer, size);
  }
}

// [SECTION] input

bool ReviewScreen::key(ReviewKey k, double now) {
  if (k == ReviewKey::Quit) {
    quit = true;
    return true;
  }
  if (phase_ != ReviewPhase::Trial) return false;
  switch (k) {
    case ReviewKey::Left: choose(core::ReviewAnswer::First); return true;
    case ReviewKey::Right: choose(core::ReviewAnswer::Second); return true;
    case ReviewKey::Down: choose(core::ReviewAnswer::CantTell); return true;
    case ReviewKey::Confidence1: setConfidence(1); return true;
    case ReviewKey::Confidence2: setConfidence(2); return true;
    case ReviewKey::Confidence3: setConfidence(3); return true;
    case ReviewKey::Submit: submit(now); return true;
    case ReviewKey::Frame: view_.frameCamera(*session_); return true;
    case ReviewKey::Quit: break;
  }
  return false;
}

void ReviewScreen::press(ReviewButton b, bool alt, double x, double y, bool overUi) {
  if (drag_.active()) return;
  const CameraDrag::Kind d = CameraDrag::forPress(b, alt, overUi, CameraDrag::Kind::Dolly);
  if (d != CameraDrag::Kind::None) drag_.begin(d, b, x, y);
}

void ReviewScreen::release(ReviewButton b) { drag_.end(b); }

void ReviewScreen::move(double x, double y) { drag_.move(view_.camera, x, y, viewHeight_); }

void ReviewScreen::scroll(double notches, bool overUi) {
  if (!overUi) view_.camera.zoomWheel(float(notches));
}

// [SECTION] the answer form

void ReviewScreen::choose(core::ReviewAnswer a) { form_.answer = a; }

void ReviewScreen::setConfidence(int confidence) {
  if (confidence < 1 || confidence > 3)
    throw InvalidInput("confidence: expected 1, 2 or 3, got " + std::to_string(confidence));
  form_.confidence = confidence;
}

bool ReviewScreen::canSubmit() const { return phase_ == ReviewPhase::Trial && form_.answer && form_.confidence > 0; }

bool ReviewScreen::submit(double now) {
  if (phase_ != ReviewPhase::Trial) return false;
  if (!trialStart_) {
    message_ = "This trial is not on screen yet.";
    return false;
  }
  if (!form_.answer || form_.confidence == 0) {
    message_ = std::string("Choose ") + (!form_.answer ? "an answer" : "") +
               (!form_.answer && form_.confidence == 0 ? " and " : "") + (form_.confidence == 0 ? "a confidence" : "") +
               " first.";
    return false;
  }
  const int trial = session_->trialNumber();
  try {
    session_->answer(*form_.answer, form_.confidence, std::max(now - *trialStart_, 0.0), form_.comment);
  } catch (const std::exception& e) {  // FileError: the trial stays, the form too
    message_ = std::string("Could not save this answer (it stays on screen; submit again): ") + e.what();
    return false;
  }
  if (log_)
    *log_ << "faceplay: review: trial " << trial << " answered (" << session_->nAnswered() << " of "
          << session_->nTrials() << " in " << resultsPath_ << ")" << std::endl;
  form_ = ReviewForm();
  message_.clear();
  trialStart_.reset();
  if (session_->finished()) phase_ = ReviewPhase::Finished;
  return true;
}

// [SECTION] what the overlay shows

std::string ReviewScreen::progressText() const {
  if (session_->finished()) return "";
  return "Trial " + std::to_string(session_->trialNumber()) + " of " + std::to_string(nTrials());
}

const char* ReviewScreen::answerLabel(core::ReviewAnswer a) const {
  const bool flip = mode() == core::ReviewMode::Flip;
  switch (a) {
    case core::ReviewAnswer::First: return flip ? "First is the original" : "Left is the original";
    case core::ReviewAnswer::Second: return flip ? "Second is the original" : "Right is the original";
    case core::ReviewAnswer::CantTell: return "Can't tell";
  }
  return "";
}

std::optional<ReviewSide> ReviewScreen::flipShown(double now) const {
  if (mode() != core::ReviewMode::Flip) return std::nullopt;
  const double t = trialSeconds(now);
  const long period = static_cast<long>(std::floor(std::max(t, 0.0) / kReviewFlipSeconds));
  return period % 2 == 0 ? ReviewSide::First : ReviewSide::Second;
}

// [SECTION] opening

namespace {
/// A relative path from a results file's header, as given where that session ran: itself when it exists from here,
/// else beside the results file when it exists there (a review resumed from another directory). Names that are no
/// file (dense, pca, ...) stay as they are.
std::string besideResults(const std::string& path, const std::string& results) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (path.empty() || fs::path(path).is_absolute() || fs::exists(path, ec)) return path;
  const fs::path there = fs::path(results).parent_path() / path;
  return fs::exists(there, ec) ? there.string() : path;
}
}  // namespace

std::unique_ptr<ReviewScreen> openReviewScreen(const AppOptions& options, std::ostream* log, std::ostream& err) {
  if (!options.review) throw InvalidInput("openReviewScreen: expected --review or --resume options, got none");
  const ReviewArgs& r = *options.review;
  ReviewOptions o;
  std::string rigPath = r.rigPath;
  o.a = r.a;
  o.b = r.b;
  if (rigPath.empty()) {  // --resume alone: what the file says it compared
    const core::ReviewHeader h = core::loadReviewResults(r.resume).header;
    if (h.rigPath.empty())
      throw InvalidInput("--resume " + r.resume + ": the file records no rig_path: give --review RIG A B as well");
    rigPath = besideResults(h.rigPath, r.resume);
    o.a = besideResults(h.a, r.resume);
    o.b = besideResults(h.b, r.resume);
  }
  o.out = r.out;
  o.resume = r.resume;
  o.trials = r.trials;
  o.source = r.source;
  o.seed = r.seed;
  if (r.mode) o.mode = core::parseEnum(core::kReviewModeNames, *r.mode, "--mode");
  o.segmentSeconds = r.segmentSeconds;
  o.reviewer = r.reviewer;
  o.rigPath = rigPath;
  auto rig = std::make_shared<const core::Rig>(core::loadRig(rigPath));
  std::string lastStage;
  const core::Progress progress = [&](const std::string& stage, double) {
    if (stage != lastStage) err << "faceplay: review: building " << stage << "\n";
    lastStage = stage;
  };
  auto session = std::make_unique<ReviewSession>(rig, o, std::vector<core::Clip>{}, progress);
  const core::Representation a = core::parseRepresentation(session->header().aRepresentation);
  const core::Representation b = core::parseRepresentation(session->header().bRepresentation);
  std::string device = options.device;
  if (wantsCuda(device, a) != wantsCuda(device, b)) {
    const core::Representation cpuOnly = wantsCuda(device, a) ? b : a;
    if (device == "cuda")
      throw InvalidInput("--device cuda: both views of a review run on one device, and " +
                         std::string(core::representationName(cpuOnly)) + " has no CUDA path (CUDA runs " +
                         core::cudaRepresentationNames() + "): use --device cpu or auto");
    err << "faceplay: warning: review: " << core::representationName(cpuOnly)
        << " runs on the CPU only, so both views run on the CPU\n";
    device = "cpu";
  }
  return std::make_unique<ReviewScreen>(std::move(session), device, log);
}

}  // namespace fplay::app
