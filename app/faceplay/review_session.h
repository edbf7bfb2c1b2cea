// review_session.h — the blind A/B review (docs/review.md) without GL or ImGui: operands, stimuli, the seeded plan,
// the current trial, the answers and their results file. The review window (`faceplay --review`, to come) draws
// what this says and feeds it the reviewer's answers; tests drive it directly.
//
//   A, B       ReviewOperand: a representation name (dense, pca, hss, ...) or a .hss blob path; each has its own
//              RepresentationSet, so two blobs of the same kind (two τ) never collide. A is the original.
//   stimuli    --source: "random" / "random:S" (random poses of pose set S, default 1; one per trial), a poses
//              JSON file, or a clip name (the rig's clips and those the caller imports), cut into segments of
//              segmentSeconds that play in a loop (core/review_plan.h for order and sides)
//   trial      the plan's next unanswered entry: its stimulus, and which operand is shown first (left). The API
//              never says which side is A: the window asks for the operator of ReviewSide::First / Second.
//   answer     appends one row (core/review_results.h) through core::ReviewResultsWriter — flushed, fsync'd and
//              renamed into place before answer() returns — then moves to the next trial and computes its max
//              vertex error max_v ‖o_A − o_B‖ (core/frame_difference.h; clip segments: sampled at 30 fps, at most
//              61 frames), which goes into that trial's row.
//   resume     options.resume = an earlier results file: the header supplies what the options leave unset (seed,
//              trials, source, mode, segment); the rig, A and B fingerprints and anything set explicitly must match
//              it, and every row must match the plan, else InvalidInput says which field differs. Answered trials
//              are skipped; new rows are appended to that file.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "app/faceplay/representation_set.h"
#include "core/clip.h"
#include "core/clip_binding.h"
#include "core/progress.h"
#include "core/review_plan.h"
#include "core/review_results.h"
#include "core/rig.h"

namespace fplay::app {

// [SECTION] operands

struct ReviewOperand {
  std::string spec;                        ///< as given: a representation name or a .hss path
  std::string representation;              ///< the operator's name in `set` ("hss-banded" for a banded blob)
  std::string fingerprint;                 ///< "xxh64:<16 hex>" of a blob file; "rig:<16 hex>/<name>" otherwise
  std::unique_ptr<RepresentationSet> set;  ///< this operand's own set (dense is always in it)
  const core::BlendshapeOperator& op() const;
};

/// A spec naming an existing file (or ending in .hss) is a blob: attached with RepresentationSet::attachBlob
/// (FileError: missing, corrupt, made for another rig). Anything else is a representation name, built now
/// (InvalidInput listing the names for an unknown one; "hss" / "hss-banded" without a blob are built in-process
/// with the default options, reporting `progress`).
ReviewOperand resolveReviewOperand(std::shared_ptr<const core::Rig> rig, const std::string& spec,
                                   const core::Progress& progress = core::Progress());

// [SECTION] stimuli

struct ReviewStimulus {
  std::string id;              ///< "random:<S>:<k>", a pose's name, "<clip>@<t0>-<t1>" (seconds, 2 decimals)
  Eigen::VectorXf x;           ///< still pose: the controls (empty for segments)
  int clip = -1;               ///< segment: index into ReviewSource::clips, else -1
  double t0 = 0, t1 = 0;       ///< segment: clip seconds
  bool isSegment() const { return clip >= 0; }
};

struct ReviewSource {
  std::string description;                ///< for the header: "random:1", "poses:<file>#<hash>", "clip:<name>"
  std::vector<ReviewStimulus> stimuli;
  std::vector<core::Clip> clips;          ///< the clip segments refer to
  std::vector<core::ClipBinding> bindings;
};

/// Resolves --source. `trials` sizes a random source (one pose per trial). Poses file (".json"):
///   {"version": 1, "poses": [{"name": "smile", "controls": {"mouthSmile_L": 1.0, ...}}, ...]}
/// or one pose file of pose_io.h (one stimulus). Names must be unique; a control the rig lacks is an error
/// (FileError naming the file, the pose and the control). Clip names are looked up in rig.clips, then
/// `extraClips`; InvalidInput lists the clip names when none matches. segmentSeconds > 0.
ReviewSource resolveReviewSource(const core::Rig& rig, const std::string& spec, int trials, double segmentSeconds,
                                 const std::vector<core::Clip>& extraClips = {});

// [SECTION] the session

struct ReviewOptions {
  std::string a, b;                        ///< required: A (the original) and B
  std::string out;                         ///< a new results file (refused when it exists) ...
  std::string resume;                      ///< ... or an earlier one to continue (then `out` must be empty or equal)
  std::optional<int> trials;               ///< default 20
  std::optional<std::string> source;       ///< default "random"
  std::optional<std::uint64_t> seed;       ///< default: drawn from std::random_device (and recorded)
  std::optional<core::ReviewMode> mode;    ///< default side-by-side
  std::optional<double> segmentSeconds;    ///< default 2
  std::string reviewer;                    ///< recorded on each row; default: resume → the file's last row's, else "anonymous"
  std::string rigPath;                     ///< recorded in the header
};

enum class ReviewSide { First, Second };   ///< left / right (side-by-side), shown first / second (flip)

class ReviewSession {
 public:
  /// Resolves A, B and the source, plans the trials, creates or resumes the results file and prepares the first
  /// unanswered trial. `extraClips`: clips the caller imported (clip sources). Throws InvalidInput / FileError.
  ReviewSession(std::shared_ptr<const core::Rig> rig, const ReviewOptions& options,
                const std::vector<core::Clip>& extraClips = {}, const core::Progress& progress = core::Progress());

  const core::ReviewHeader& header() const { return writer_->results().header; }
  const std::string& path() const { return writer_->path(); }
  const std::vector<core::ReviewRow>& rows() const { return writer_->results().rows; }
  int nTrials() const { return static_cast<int>(plan_.size()); }
  int nAnswered() const { return static_cast<int>(rows().size()); }
  bool finished() const { return current_ < 0; }
  /// 1-based number of the trial on screen. InvalidInput when finished.
  int trialNumber() const;

  // [SECTION] what the window shows (none of it tells which side is A)
  const ReviewStimulus& stimulus() const;
  /// Controls at `seconds` since the trial appeared: the still pose, or the segment looped (t0 + seconds mod its
  /// length).
  Eigen::VectorXf controls(double seconds) const;
  /// Length of the current segment in seconds; 0 for a still pose.
  double segmentDuration() const;
  RepresentationSet& representations(ReviewSide side);
  const std::string& representation(ReviewSide side) const;
  const core::BlendshapeOperator& op(ReviewSide side) const;
  const core::Rig& rig() const { return *rig_; }

  // [SECTION] answering
  /// Records the answer to the current trial and moves on. confidence 1..3, responseSeconds >= 0 (measured by the
  /// caller from the trial's first frame on screen); line breaks in the comment become spaces. InvalidInput when
  /// finished or for a bad value (nothing written); FileError when the write fails (the trial stays current).
  void answer(core::ReviewAnswer answer, int confidence, double responseSeconds, const std::string& comment = "");

 private:
  const ReviewOperand& operand(ReviewSide side) const;
  /// Resume: marks the file's rows as done after checking each against the plan (InvalidInput naming the trial).
  void markAnswered(const std::vector<core::ReviewRow>& rows, const std::string& path, std::uint64_t seed);
  /// Makes the first unanswered trial at or after `trial` (wrapping around) current, or finishes.
  void prepare(int trial);
  double trialMaxError() const;

  std::shared_ptr<const core::Rig> rig_;
  ReviewOperand a_, b_;
  ReviewSource source_;
  std::vector<core::ReviewTrialPlan> plan_;
  std::unique_ptr<core::ReviewResultsWriter> writer_;
  std::vector<char> done_;
  std::string reviewer_;
  int current_ = -1;            ///< plan index on screen, -1 when finished
  double currentMaxError_ = 0;
};

}  // namespace fplay::app
