// review_results.cpp — the review results CSV: header, rows, parsing and the atomic append (review_results.h).
#include "core/review_results.h"

#include <charconv>
#include <cmath>
#include <filesystem>
#include <map>

#include "core/csv.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/text.h"

namespace fplay::core {
namespace {

constexpr const char* kMagic = "#fplay-review";
const std::vector<std::string> kColumns = {"trial",   "seed",       "pose_id", "assignment",       "answer",
                                           "correct", "confidence", "response_s", "reviewer", "comment",
                                           "max_vertex_error", "answered_at"};

// [SECTION] vocabulary by mode

const char* assignmentWord(bool aFirst, ReviewMode m) {
  if (m == ReviewMode::SideBySide) return aFirst ? "A-left" : "B-left";
  return aFirst ? "A-first" : "B-first";
}

// [SECTION] number fields

std::string fieldError(const std::string& where, int line, const std::string& field, const std::string& what,
                       const std::string& got) {
  return where + ": line " + std::to_string(line) + ": " + field + ": expected " + what + ", got " + quoted(got);
}

template <class T>
T parseInteger(const std::string& s, const std::string& where, int line, const std::string& field) {
  T v{};
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size())
    throw FileError(fieldError(where, line, field, "an integer", s));
  return v;
}

double parseReal(const std::string& s, const std::string& where, int line, const std::string& field) {
  double v = 0;
  const auto r = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || r.ec != std::errc() || r.ptr != s.data() + s.size() || !std::isfinite(v))
    throw FileError(fieldError(where, line, field, "a finite number", s));
  return v;
}

void checkOneLine(const std::string& s, const char* field) {
  if (s.find_first_of("\r\n") != std::string::npos)
    throw InvalidInput(std::string("review row: ") + field + ": expected one line, got a line break in " + quoted(s));
}

}  // namespace

const char* reviewAnswerWord(ReviewAnswer a, ReviewMode m) {
  if (a == ReviewAnswer::CantTell) return "cant-tell";
  const bool first = a == ReviewAnswer::First;
  if (m == ReviewMode::SideBySide) return first ? "left" : "right";
  return first ? "first" : "second";
}

ReviewAnswer parseReviewAnswer(const std::string& word, ReviewMode m, const std::string& what) {
  for (ReviewAnswer a : {ReviewAnswer::First, ReviewAnswer::Second, ReviewAnswer::CantTell})
    if (word == reviewAnswerWord(a, m)) return a;
  throw InvalidInput(what + ": expected " + reviewAnswerWord(ReviewAnswer::First, m) + ", " +
                     reviewAnswerWord(ReviewAnswer::Second, m) + " or cant-tell (" + enumName(kReviewModeNames, m) +
                     "), got " + quoted(word));
}

std::optional<bool> ReviewRow::correct() const {
  if (answer == ReviewAnswer::CantTell) return std::nullopt;
  return (answer == ReviewAnswer::First) == aFirst;
}

// [SECTION] writing

std::string reviewCsvHeader(const ReviewHeader& h) {
  if (h.trials < 1) throw InvalidInput("review header: trials: expected >= 1, got " + std::to_string(h.trials));
  if (!std::isfinite(h.segmentSeconds) || h.segmentSeconds < 0)
    throw InvalidInput("review header: segment_s: expected >= 0, got " + describe(h.segmentSeconds));
  const std::vector<std::pair<std::string, std::string>> kv = {
      {"format", std::to_string(kReviewFormatVersion)},
      {"program", h.program},
      {"rig", h.rig},
      {"rig_path", h.rigPath},
      {"rig_fingerprint", h.rigFingerprint},
      {"A", h.a},
      {"A_repr", h.aRepresentation},
      {"A_fingerprint", h.aFingerprint},
      {"B", h.b},
      {"B_repr", h.bRepresentation},
      {"B_fingerprint", h.bFingerprint},
      {"seed", std::to_string(h.seed)},
      {"trials", std::to_string(h.trials)},
      {"source", h.source},
      {"mode", enumName(kReviewModeNames, h.mode)},
      {"segment_s", describe(h.segmentSeconds)},
      {"created", h.created}};
  std::vector<std::string> first = {kMagic};
  for (const auto& [k, v] : kv) {
    checkOneLine(v, k.c_str());
    first.push_back(k + "=" + v);
  }
  return csvLine(first) + csvLine(kColumns);
}

std::string reviewCsvRow(const ReviewRow& r, ReviewMode mode) {
  if (r.trial < 1) throw InvalidInput("review row: trial: expected >= 1, got " + std::to_string(r.trial));
  if (r.confidence < 1 || r.confidence > 3)
    throw InvalidInput("review row: confidence: expected 1, 2 or 3, got " + std::to_string(r.confidence));
  if (!std::isfinite(r.responseSeconds) || r.responseSeconds < 0)
    throw InvalidInput("review row: response_s: expected a time >= 0, got " + describe(r.responseSeconds));
  if (!std::isfinite(r.maxVertexError) || r.maxVertexError < 0)
    throw InvalidInput("review row: max_vertex_error: expected >= 0, got " + describe(r.maxVertexError));
  checkOneLine(r.reviewer, "reviewer");
  checkOneLine(r.comment, "comment");
  checkOneLine(r.poseId, "pose_id");
  const std::optional<bool> c = r.correct();
  return csvLine({std::to_string(r.trial), std::to_string(r.seed), r.poseId, assignmentWord(r.aFirst, mode),
                  reviewAnswerWord(r.answer, mode), c ? (*c ? "1" : "0") : "", std::to_string(r.confidence),
                  describe(r.responseSeconds), r.reviewer, r.comment, describe(r.maxVertexError), r.answeredAt});
}

// [SECTION] reading

ReviewResults parseReviewResults(const std::string& text, const std::string& where) {
  const std::vector<CsvRecord> recs = parseCsv(text, where);
  if (recs.empty() || recs[0].fields.empty() || recs[0].fields[0] != kMagic)
    throw FileError(where + ": line 1: expected a review results file starting with \"" + kMagic + "\", got " +
                    (recs.empty() || recs[0].fields.empty() ? std::string("nothing") : quoted(recs[0].fields[0])));
  std::map<std::string, std::string> kv;
  for (std::size_t i = 1; i < recs[0].fields.size(); ++i) {
    const std::string& f = recs[0].fields[i];
    const auto eq = f.find('=');
    if (eq == std::string::npos)
      throw FileError(where + ": line 1: field " + std::to_string(i + 1) + ": expected key=value, got " + quoted(f));
    kv[f.substr(0, eq)] = f.substr(eq + 1);
  }
  auto get = [&](const std::string& k) -> const std::string& {
    const auto it = kv.find(k);
    if (it == kv.end()) throw FileError(where + ": line 1: header key \"" + k + "\" is missing");
    return it->second;
  };
  const int format = parseInteger<int>(get("format"), where, 1, "format");
  if (format != kReviewFormatVersion)
    throw FileError(where + ": line 1: format: expected " + std::to_string(kReviewFormatVersion) + ", got " +
                    std::to_string(format) + " (written by a newer FacePlay?)");
  ReviewResults res;
  ReviewHeader& h = res.header;
  h.program = get("program");
  h.rig = get("rig");
  h.rigPath = get("rig_path");
  h.rigFingerprint = get("rig_fingerprint");
  h.a = get("A");
  h.aRepresentation = get("A_repr");
  h.aFingerprint = get("A_fingerprint");
  h.b = get("B");
  h.bRepresentation = get("B_repr");
  h.bFingerprint = get("B_fingerprint");
  h.seed = parseInteger<std::uint64_t>(get("seed"), where, 1, "seed");
  h.trials = parseInteger<int>(get("trials"), where, 1, "trials");
  if (h.trials < 1) throw FileError(fieldError(where, 1, "trials", "an integer >= 1", get("trials")));
  h.source = get("source");
  try {
    h.mode = parseEnum(kReviewModeNames, get("mode"), where + ": line 1: mode");
  } catch (const InvalidInput& e) {
    throw FileError(e.what());
  }
  h.segmentSeconds = parseReal(get("segment_s"), where, 1, "segment_s");
  h.created = get("created");

  if (recs.size() < 2 || recs[1].fields != kColumns)
    throw FileError(where + ": line 2: expected the columns " + listNames(kColumns, kColumns.size()) + ", got " +
                    (recs.size() < 2 ? std::string("nothing") : listNames(recs[1].fields, recs[1].fields.size())));
  for (std::size_t i = 2; i < recs.size(); ++i) {
    const CsvRecord& rec = recs[i];
    const int line = rec.line;
    if (rec.fields.size() != kColumns.size())
      throw FileError(where + ": line " + std::to_string(line) + ": expected " + std::to_string(kColumns.size()) +
                      " fields, got " + std::to_string(rec.fields.size()));
    const auto& f = rec.fields;
    ReviewRow r;
    r.trial = parseInteger<int>(f[0], where, line, "trial");
    if (r.trial < 1 || r.trial > h.trials)
      throw FileError(fieldError(where, line, "trial", "1.." + std::to_string(h.trials), f[0]));
    r.seed = parseInteger<std::uint64_t>(f[1], where, line, "seed");
    r.poseId = f[2];
    if (f[3] == assignmentWord(true, h.mode)) {
      r.aFirst = true;
    } else if (f[3] == assignmentWord(false, h.mode)) {
      r.aFirst = false;
    } else {
      throw FileError(fieldError(where, line, "assignment",
                                 std::string(assignmentWord(true, h.mode)) + " or " + assignmentWord(false, h.mode),
                                 f[3]));
    }
    bool known = false;
    for (ReviewAnswer a : {ReviewAnswer::First, ReviewAnswer::Second, ReviewAnswer::CantTell})
      if (f[4] == reviewAnswerWord(a, h.mode)) r.answer = a, known = true;
    if (!known)
      throw FileError(fieldError(where, line, "answer",
                                 std::string(reviewAnswerWord(ReviewAnswer::First, h.mode)) + ", " +
                                     reviewAnswerWord(ReviewAnswer::Second, h.mode) + " or cant-tell",
                                 f[4]));
    const std::optional<bool> c = r.correct();
    const std::string expectCorrect = c ? (*c ? "1" : "0") : "";
    if (f[5] != expectCorrect)
      throw FileError(fieldError(where, line, "correct",
                                 quoted(expectCorrect) + " (from " + f[3] + " and " + f[4] + ")", f[5]));
    r.confidence = parseInteger<int>(f[6], where, line, "confidence");
    if (r.confidence < 1 || r.confidence > 3) throw FileError(fieldError(where, line, "confidence", "1, 2 or 3", f[6]));
    r.responseSeconds = parseReal(f[7], where, line, "response_s");
    if (r.responseSeconds < 0) throw FileError(fieldError(where, line, "response_s", "a time >= 0", f[7]));
    r.reviewer = f[8];
    r.comment = f[9];
    r.maxVertexError = parseReal(f[10], where, line, "max_vertex_error");
    if (r.maxVertexError < 0) throw FileError(fieldError(where, line, "max_vertex_error", "a value >= 0", f[10]));
    r.answeredAt = f[11];
    res.rows.push_back(std::move(r));
  }
  return res;
}

ReviewResults loadReviewResults(const std::string& path) { return parseReviewResults(readFileText(path), path); }

// [SECTION] the writer

ReviewResultsWriter ReviewResultsWriter::create(const std::string& path, const ReviewHeader& header) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec))
    throw FileError(path + ": exists: continue it with --resume, or choose another output");
  ReviewResultsWriter w;
  w.path_ = path;
  w.text_ = reviewCsvHeader(header);
  w.results_ = parseReviewResults(w.text_, path);  // exactly what a reader will see
  writeFileAtomic(path, w.text_);
  return w;
}

ReviewResultsWriter ReviewResultsWriter::resume(const std::string& path) {
  ReviewResultsWriter w;
  w.path_ = path;
  w.text_ = readFileText(path);
  w.results_ = parseReviewResults(w.text_, path);
  if (!w.text_.empty() && w.text_.back() != '\n') w.text_ += '\n';
  return w;
}

void ReviewResultsWriter::append(const ReviewRow& row) {
  if (row.trial > results_.header.trials)
    throw InvalidInput(path_ + ": trial: expected 1.." + std::to_string(results_.header.trials) + ", got " +
                       std::to_string(row.trial));
  const std::string line = reviewCsvRow(row, results_.header.mode);
  writeFileAtomic(path_, text_ + line);
  text_ += line;
  results_.rows.push_back(row);
}

}  // namespace fplay::core
