// review_results.h — the results file of a blind A/B review (docs/review.md): what the review session writes, one
// row per answer, and what `facepack review-summary` reads. A is the original (the reference); B the candidate.
//
//   line 1  #fplay-review,format=1,program=...,rig=...,rig_fingerprint=...,A=...,A_repr=...,A_fingerprint=...,
//           B=...,B_repr=...,B_fingerprint=...,seed=...,trials=...,source=...,mode=...,segment_s=...,created=...
//   line 2  trial,seed,pose_id,assignment,answer,correct,confidence,response_s,reviewer,comment,max_vertex_error,
//           answered_at
//   line 3+ one row per answer, in the order given
//
// Fields are RFC 4180 (csv.h). Vocabulary by mode: side-by-side: assignment A-left | B-left, answer left | right |
// cant-tell; flip: A-first | B-first, first | second | cant-tell. correct = 1 when the answer names A's side, 0 when
// it names B's, empty for cant-tell. max_vertex_error = max_v ‖o_A − o_B‖ over the trial's frames (mesh units).
// Reading: pandas.read_csv(path, skiprows=1).
//
// Writing (ReviewResultsWriter): every append rewrites the whole file through core::writeFileAtomic (temp file,
// fsync, rename), so at any instant — SIGKILL or power cut included — the file on disk is the previous complete
// file or the new one, never a torn row. Cost O(file size) per answer (a few hundred bytes per row).
#pragma once
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/enum_names.h"

namespace fplay::core {

enum class ReviewMode { SideBySide, Flip };
inline constexpr EnumName<ReviewMode> kReviewModeNames[] = {{ReviewMode::SideBySide, "side-by-side"},
                                                            {ReviewMode::Flip, "flip"}};

/// The reviewer's answer: which view they took for the original. First = the left view (side-by-side) or the one
/// shown first (flip).
enum class ReviewAnswer { First, Second, CantTell };
/// The answer's word in the results file and in scripts: left / right (side-by-side), first / second (flip),
/// cant-tell.
const char* reviewAnswerWord(ReviewAnswer answer, ReviewMode mode);
/// The inverse; InvalidInput "<what>: expected left, right or cant-tell (side-by-side), got \"x\"".
ReviewAnswer parseReviewAnswer(const std::string& word, ReviewMode mode, const std::string& what);

constexpr int kReviewFormatVersion = 1;

struct ReviewHeader {
  std::string program;             ///< "FacePlay 0.1.0"
  std::string rig, rigPath;        ///< Rig::name and the path it was loaded from
  std::string rigFingerprint;      ///< "<V>x<T>:<xxhash64 of n and B, 16 hex>" (hss_blob.h RigFingerprint)
  std::string a, aRepresentation, aFingerprint;  ///< as given (name or .hss path), operator name, identity
  std::string b, bRepresentation, bFingerprint;
  std::uint64_t seed = 0;          ///< the session seed: trial order and assignments
  int trials = 0;                  ///< trials in the session (>= 1)
  std::string source;              ///< "random:<pose seed>", "poses:<file>", "clip:<name>"
  ReviewMode mode = ReviewMode::SideBySide;
  double segmentSeconds = 0;       ///< clip segment length (0 for poses)
  std::string created;             ///< UTC, ISO 8601
};

struct ReviewRow {
  int trial = 0;                   ///< 1-based position in the session's presentation order
  std::uint64_t seed = 0;          ///< the session seed (repeated on every row)
  std::string poseId;              ///< the stimulus ("random:1:7", a pose name, "<clip>@1.00-3.00")
  bool aFirst = true;              ///< A was the left / first view
  ReviewAnswer answer = ReviewAnswer::CantTell;
  int confidence = 1;              ///< 1 (guess) .. 3 (sure)
  double responseSeconds = 0;      ///< from the trial's first frame on screen to the answer
  std::string reviewer, comment;   ///< comment: one line (the session turns line breaks into spaces)
  double maxVertexError = 0;       ///< max_v ‖o_A − o_B‖ over the trial's frames, mesh units
  std::string answeredAt;          ///< UTC, ISO 8601

  /// True when the answer picked A's view, false when B's, nullopt for cant-tell.
  std::optional<bool> correct() const;
};

struct ReviewResults {
  ReviewHeader header;
  std::vector<ReviewRow> rows;
};

/// Lines 1 and 2. Throws InvalidInput for trials < 1 or a negative / non-finite segment length.
std::string reviewCsvHeader(const ReviewHeader& header);
/// One row line for a session in `mode`. Throws InvalidInput naming the field for confidence outside 1..3, a
/// negative or non-finite response time or max error, trial < 1, or a comment / reviewer with a line break.
std::string reviewCsvRow(const ReviewRow& row, ReviewMode mode);

/// Parses a results file. Throws FileError naming `where`, the line and the field: not a review file (line 1),
/// unsupported format, missing header key, unexpected columns, a row with the wrong field count, an unknown
/// assignment / answer word for the mode, a correct column that disagrees with assignment and answer, numbers that
/// do not parse or are out of range.
ReviewResults parseReviewResults(const std::string& text, const std::string& where);
ReviewResults loadReviewResults(const std::string& path);

/// Appends answers to a results file; see the header comment for the write discipline.
class ReviewResultsWriter {
 public:
  /// Starts a new file with lines 1-2. Refuses an existing path (FileError "<path>: exists: continue it with
  /// --resume, or choose another output").
  static ReviewResultsWriter create(const std::string& path, const ReviewHeader& header);
  /// Continues an existing results file (parsed with loadReviewResults; the caller checks the header fits). The
  /// bytes already there are kept as they are.
  static ReviewResultsWriter resume(const std::string& path);

  /// Validates the row (reviewCsvRow), rewrites the file with it appended (temp + fsync + rename), then records it.
  /// On a FileError the file and this writer are unchanged.
  void append(const ReviewRow& row);

  const ReviewResults& results() const { return results_; }
  const std::string& path() const { return path_; }

 private:
  ReviewResultsWriter() = default;
  std::string path_, text_;
  ReviewResults results_;
};

}  // namespace fplay::core
