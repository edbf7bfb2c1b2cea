// review_screen.h — the review window's state without GLFW or ImGui (docs/review.md, "The review window"): the
// session (review_session.h), its two views (review_view.h), the answer form, the keys and mouse drags, the trial
// clock and the three screens (a trial, the final "results complete" screen, a stopped review). The window
// (review_window.cpp) feeds it input and time, calls frame() and draws the overlay from what it says
// (review_panel.cpp); scripts (review_script.h) and tests call the same functions.
//
//   keys    Left / Right  the left (first) / right (second) view is the original     Down  can't tell
//           1 2 3  confidence (1 guess .. 3 sure)     Enter  submit     F  frame the face     Esc  quit
//   mouse   LMB drag orbit (Alt+LMB too), MMB drag pan, RMB drag dolly, wheel zoom — one camera for both views
//   clock   a trial's clock starts at its first frame drawn: a clip segment plays from there, flip mode shows First
//           for kReviewFlipSeconds, then Second as long, and so on, and the response time runs from there to submit()
//   answer  submit() needs an answer and a confidence and passes them with the comment to ReviewSession::answer as
//           given (on disk when it returns); the form then clears and the next trial starts. A failed write keeps
//           the trial and the form and says so (nothing is lost; submit again)
//   stop    an evaluation that throws ends the review: the screen says so without naming a representation or a
//           side; failure() holds the message (the window prints it after closing)
// Nothing here that reaches the screen depends on which side is A: texts, layout and timing are the same for
// both assignments.
#pragma once
#include <memory>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "app/faceplay/app_options.h"
#include "app/faceplay/camera_drag.h"
#include "app/faceplay/review_session.h"
#include "app/faceplay/review_view.h"

namespace fplay::app {

constexpr double kReviewFlipSeconds = 1.0;  ///< flip mode: how long each side stays on screen

enum class ReviewKey { Left, Right, Down, Confidence1, Confidence2, Confidence3, Submit, Frame, Quit };
/// Mouse buttons in GLFW's numbering.
using ReviewButton = MouseButton;  ///< camera_drag.h
enum class ReviewPhase { Trial, Finished, Stopped };

/// What the reviewer has chosen for the trial on screen.
struct ReviewForm {
  std::optional<core::ReviewAnswer> answer;
  int confidence = 0;  ///< 0: not chosen yet, else 1..3
  std::string comment;
};

class ReviewScreen {
 public:
  /// device: --device for both views. log (may be null): one line per answer saved ("faceplay: review: trial 3
  /// answered (2 of 20 in <file>)"), none of it telling which side is A.
  ReviewScreen(std::unique_ptr<ReviewSession> session, const std::string& device, std::ostream* log = nullptr);

  /// One frame at `now` (seconds, any monotonic clock): a trial evaluates both sides at its clock and draws the
  /// views (its first frame starts the clock); the final and the stopped screens only clear. An evaluation that
  /// throws stops the review (phase Stopped).
  void frame(render::Renderer& renderer, const FrameSize& size, double now);

  // [SECTION] input
  /// Returns true when the key did something.
  bool key(ReviewKey k, double now);
  /// overUi: over an overlay window (ImGui's WantCaptureMouse): plain drags are then ignored (Alt drags are not).
  void press(ReviewButton b, bool alt, double x, double y, bool overUi);
  void release(ReviewButton b);
  void move(double x, double y);
  void scroll(double notches, bool overUi);

  // [SECTION] the answer form (keys, buttons and scripts all come here)
  void choose(core::ReviewAnswer a);
  /// 1..3; InvalidInput otherwise.
  void setConfidence(int confidence);
  void setComment(const std::string& comment) { form_.comment = comment; }
  ReviewForm& form() { return form_; }
  const ReviewForm& form() const { return form_; }
  bool canSubmit() const;
  /// True once the trial on screen has had its first frame (its clock runs); false between an answer and the next
  /// trial's first frame, and on the final and stopped screens.
  bool trialOnScreen() const { return phase_ == ReviewPhase::Trial && trialStart_.has_value(); }
  /// Answers the trial on screen with the form (see the header). Returns false, with message() saying why, when
  /// nothing was chosen yet, the trial has not been drawn yet, or the write failed.
  bool submit(double now);

  // [SECTION] what the overlay shows
  ReviewPhase phase() const { return phase_; }
  core::ReviewMode mode() const { return session_->header().mode; }
  /// "Trial 3 of 20" (the plan position of the trial on screen), "" on the final screen.
  std::string progressText() const;
  /// "Left is the original" / "Right ..." (side-by-side), "First ..." / "Second ..." (flip), "Can't tell".
  const char* answerLabel(core::ReviewAnswer a) const;
  /// Flip mode: the side on screen at `now` (First before the trial's first frame). Side-by-side: nullopt.
  std::optional<ReviewSide> flipShown(double now) const;
  /// Why the last submit() did nothing ("" after a saved answer).
  const std::string& message() const { return message_; }
  /// The results file, absolute.
  const std::string& resultsPath() const { return resultsPath_; }
  int nTrials() const { return session_->nTrials(); }
  int nAnswered() const { return session_->nAnswered(); }
  /// The message of the evaluation that stopped the review ("" unless Stopped): for stderr, never the screen.
  const std::string& failure() const { return failure_; }

  // [SECTION] parts
  ReviewSession& session() { return *session_; }
  ReviewView& view() { return view_; }
  /// The views' height in pixels at the last frame (pan speed).
  int viewHeight() const { return viewHeight_; }

  // [SECTION] window requests (set by keys, buttons and scripts; the window acts on them)
  bool quit = false;
  std::string screenshotPath;       ///< set → the window saves a PNG of the whole window after the overlay
  std::vector<std::string> errors;  ///< script errors (the window prints them and exits 3)

 private:
  void stop(const std::exception& e);
  double trialSeconds(double now) const { return trialStart_ ? now - *trialStart_ : 0.0; }

  std::unique_ptr<ReviewSession> session_;
  ReviewView view_;
  std::ostream* log_;
  ReviewPhase phase_ = ReviewPhase::Trial;
  ReviewForm form_;
  std::optional<double> trialStart_;  ///< the first frame of the trial on screen
  std::string message_, failure_, resultsPath_;
  int viewHeight_ = 1;
  CameraDrag drag_;  ///< camera_drag.h: the player's navigation, with a plain RMB drag that dollies
};

/// What `faceplay --review` / `--resume` does before its window opens: loads the rig (core::loadRig; with --resume
/// alone the rig path, A and B come from the file's header — a relative path that does not exist from the working
/// directory is looked up beside the results file; the fingerprints decide whether it is the same), opens the session (review_session.h; in-process HSS
/// builds report their stages to `err`) and checks that both sides run on one device (--device cuda: both need a
/// CUDA path, else InvalidInput; auto: when only one has one, both run on the CPU, with a warning on `err`).
/// Throws InvalidInput / FileError. log: see ReviewScreen. options.review must be set.
std::unique_ptr<ReviewScreen> openReviewScreen(const AppOptions& options, std::ostream* log, std::ostream& err);

// [SECTION] overlay (review_panel.cpp, ImGui; needs an ImGui frame) — the top bar (progress; flip: which view is
// showing), the answer panel (three answers, confidence, comment, Submit, the message) and the final / stopped
// screens; all placed outside reviewLayout's views.
void drawReviewOverlay(ReviewScreen& screen, double now);

}  // namespace fplay::app
