// review_results_test.cpp — core/review_results.h: the results file round-trips, every append leaves a complete
// parseable file, the vocabulary follows the mode, and malformed files are refused naming line and field.
#include <catch2/catch.hpp>
#include <filesystem>

#include "core/error.h"
#include "core/file_io.h"
#include "core/review_results.h"
#include "test_paths.h"

using namespace fplay;

namespace {

core::ReviewHeader header(core::ReviewMode mode = core::ReviewMode::SideBySide) {
  core::ReviewHeader h;
  h.program = "FacePlay test";
  h.rig = "tiny, \"quoted\"";
  h.rigPath = "/data/tiny.glb";
  h.rigFingerprint = "9x5:00000000deadbeef";
  h.a = "dense";
  h.aRepresentation = "dense";
  h.aFingerprint = "rig:00000000deadbeef/dense";
  h.b = "/data/tiny=1e-3.hss";
  h.bRepresentation = "hss-banded";
  h.bFingerprint = "xxh64:0123456789abcdef";
  h.seed = 18446744073709551615ull;  // the largest seed survives
  h.trials = 4;
  h.source = "random:1";
  h.mode = mode;
  h.segmentSeconds = 0;
  h.created = "2026-12-20T10:00:00Z";
  return h;
}

core::ReviewRow row(int trial, bool aFirst, core::ReviewAnswer a) {
  core::ReviewRow r;
  r.trial = trial;
  r.seed = 18446744073709551615ull;
  r.poseId = "random:1:" + std::to_string(trial);
  r.aFirst = aFirst;
  r.answer = a;
  r.confidence = 2;
  r.responseSeconds = 1.25;
  r.reviewer = "ann";
  r.comment = "mouth corner, \"slightly\" off";
  r.maxVertexError = 0.0123;
  r.answeredAt = "2026-12-20T10:00:0" + std::to_string(trial) + "Z";
  return r;
}

const std::string kColumns =
    "trial,seed,pose_id,assignment,answer,correct,confidence,response_s,reviewer,comment,max_vertex_error,"
    "answered_at\n";

}  // namespace

TEST_CASE("review_results: header and rows round-trip; correct follows assignment and answer", "[core]") {
  const std::string dir = test::tmpDir("review_results_roundtrip");
  const std::string path = dir + "/r.csv";
  auto w = core::ReviewResultsWriter::create(path, header());
  REQUIRE(w.results().rows.empty());
  w.append(row(1, true, core::ReviewAnswer::First));      // A on the left, "left is the original": correct
  w.append(row(2, false, core::ReviewAnswer::First));     // B on the left, "left": wrong
  w.append(row(3, false, core::ReviewAnswer::CantTell));
  const std::string text = core::readFileText(path);
  const auto lines = [&] {
    std::vector<std::string> v;
    std::size_t a = 0, b;
    while ((b = text.find('\n', a)) != std::string::npos) v.push_back(text.substr(a, b - a)), a = b + 1;
    return v;
  }();
  REQUIRE(lines.size() == 5);
  REQUIRE(lines[0].rfind("#fplay-review,format=1,program=FacePlay test,\"rig=tiny, \"\"quoted\"\"\",", 0) == 0);
  REQUIRE(lines[1] + "\n" == kColumns);
  REQUIRE(lines[2] ==
          "1,18446744073709551615,random:1:1,A-left,left,1,2,1.25,ann,\"mouth corner, \"\"slightly\"\" off\",0.0123,"
          "2026-12-20T10:00:01Z");
  REQUIRE(lines[3].find(",B-left,left,0,") != std::string::npos);
  REQUIRE(lines[4].find(",B-left,cant-tell,,") != std::string::npos);

  const core::ReviewResults r = core::loadReviewResults(path);
  REQUIRE(r.header.rig == "tiny, \"quoted\"");
  REQUIRE(r.header.b == "/data/tiny=1e-3.hss");  // '=' inside a value
  REQUIRE(r.header.seed == 18446744073709551615ull);
  REQUIRE(r.header.trials == 4);
  REQUIRE(r.header.mode == core::ReviewMode::SideBySide);
  REQUIRE(r.rows.size() == 3);
  REQUIRE(r.rows[0].correct() == std::optional<bool>(true));
  REQUIRE(r.rows[1].correct() == std::optional<bool>(false));
  REQUIRE(!r.rows[2].correct().has_value());
  REQUIRE(r.rows[0].comment == "mouth corner, \"slightly\" off");
  REQUIRE(r.rows[0].responseSeconds == 1.25);
  REQUIRE(r.rows[0].maxVertexError == 0.0123);
  REQUIRE(r.rows[2].answeredAt == "2026-12-20T10:00:03Z");
  // the writer's view equals the reader's
  REQUIRE(w.results().rows.size() == 3);
  REQUIRE(w.results().rows[1].answer == r.rows[1].answer);
}

TEST_CASE("review_results: flip mode writes first/second; resume keeps the bytes and appends", "[core]") {
  const std::string dir = test::tmpDir("review_results_flip");
  const std::string path = dir + "/f.csv";
  {
    auto w = core::ReviewResultsWriter::create(path, header(core::ReviewMode::Flip));
    w.append(row(1, false, core::ReviewAnswer::Second));
  }
  const std::string before = core::readFileText(path);
  REQUIRE(before.find(",B-first,second,1,") != std::string::npos);
  auto w = core::ReviewResultsWriter::resume(path);
  REQUIRE(w.results().rows.size() == 1);
  w.append(row(2, true, core::ReviewAnswer::Second));
  const std::string after = core::readFileText(path);
  REQUIRE(after.rfind(before, 0) == 0);
  REQUIRE(after.substr(before.size()).find(",A-first,second,0,") != std::string::npos);
  REQUIRE(core::loadReviewResults(path).rows.size() == 2);
  // no temporary file is left beside it
  int n = 0;
  for (auto& e : std::filesystem::directory_iterator(dir)) (void)e, ++n;
  REQUIRE(n == 1);
}

TEST_CASE("review_results: answer words follow the mode and parse back; other words are refused", "[core]") {
  using core::ReviewAnswer;
  using core::ReviewMode;
  REQUIRE(std::string(core::reviewAnswerWord(ReviewAnswer::First, ReviewMode::SideBySide)) == "left");
  REQUIRE(std::string(core::reviewAnswerWord(ReviewAnswer::Second, ReviewMode::SideBySide)) == "right");
  REQUIRE(std::string(core::reviewAnswerWord(ReviewAnswer::First, ReviewMode::Flip)) == "first");
  REQUIRE(std::string(core::reviewAnswerWord(ReviewAnswer::Second, ReviewMode::Flip)) == "second");
  for (ReviewMode m : {ReviewMode::SideBySide, ReviewMode::Flip}) {
    REQUIRE(std::string(core::reviewAnswerWord(ReviewAnswer::CantTell, m)) == "cant-tell");
    for (ReviewAnswer a : {ReviewAnswer::First, ReviewAnswer::Second, ReviewAnswer::CantTell})
      REQUIRE(core::parseReviewAnswer(core::reviewAnswerWord(a, m), m, "answer") == a);
  }
  // a flip word in side-by-side (and the reverse) is refused, naming what was expected
  REQUIRE_THROWS_WITH(core::parseReviewAnswer("first", ReviewMode::SideBySide, "review_answer"),
                      Catch::Contains("review_answer: expected left, right or cant-tell (side-by-side), got \"first\""));
  REQUIRE_THROWS_AS(core::parseReviewAnswer("left", ReviewMode::Flip, "x"), InvalidInput);
  REQUIRE_THROWS_AS(core::parseReviewAnswer("", ReviewMode::Flip, "x"), InvalidInput);
}

TEST_CASE("review_results: create refuses an existing file; bad rows are refused before writing", "[core]") {
  const std::string dir = test::tmpDir("review_results_refuse");
  const std::string path = dir + "/r.csv";
  auto w = core::ReviewResultsWriter::create(path, header());
  REQUIRE_THROWS_WITH(core::ReviewResultsWriter::create(path, header()),
                      Catch::Contains("r.csv: exists") && Catch::Contains("--resume"));
  const std::string before = core::readFileText(path);
  auto bad = row(1, true, core::ReviewAnswer::First);
  bad.confidence = 4;
  REQUIRE_THROWS_WITH(w.append(bad), Catch::Contains("confidence: expected 1, 2 or 3, got 4"));
  bad = row(1, true, core::ReviewAnswer::First);
  bad.comment = "two\nlines";
  REQUIRE_THROWS_WITH(w.append(bad), Catch::Contains("comment: expected one line"));
  bad = row(5, true, core::ReviewAnswer::First);
  REQUIRE_THROWS_WITH(w.append(bad), Catch::Contains("trial: expected 1..4, got 5"));
  bad = row(1, true, core::ReviewAnswer::First);
  bad.responseSeconds = -1;
  REQUIRE_THROWS_WITH(w.append(bad), Catch::Contains("response_s"));
  REQUIRE(core::readFileText(path) == before);
  REQUIRE(w.results().rows.empty());
}

TEST_CASE("review_results: malformed files are refused naming the line and the field", "[core]") {
  const std::string head = core::reviewCsvHeader(header());
  const std::string good = core::reviewCsvRow(row(1, true, core::ReviewAnswer::First), core::ReviewMode::SideBySide);
  REQUIRE(core::parseReviewResults(head + good, "x.csv").rows.size() == 1);
  REQUIRE_THROWS_WITH(core::parseReviewResults("trial,seed\n", "x.csv"),
                      Catch::Contains("x.csv: line 1") && Catch::Contains("#fplay-review"));
  REQUIRE_THROWS_WITH(core::parseReviewResults("", "x.csv"), Catch::Contains("got nothing"));
  std::string t = head;
  t.replace(t.find("format=1"), 8, "format=9");
  REQUIRE_THROWS_WITH(core::parseReviewResults(t, "x.csv"), Catch::Contains("format: expected 1, got 9"));
  t = head;
  t.replace(t.find(",seed="), 6, ",sead=");
  REQUIRE_THROWS_WITH(core::parseReviewResults(t, "x.csv"), Catch::Contains("header key \"seed\" is missing"));
  REQUIRE_THROWS_WITH(core::parseReviewResults(head.substr(0, head.find('\n') + 1) + "trial,seed\n", "x.csv"),
                      Catch::Contains("line 2: expected the columns"));
  auto replaced = [&](const std::string& from, const std::string& to) {
    std::string r = good;
    r.replace(r.find(from), from.size(), to);
    return head + r;
  };
  REQUIRE_THROWS_WITH(core::parseReviewResults(replaced(",A-left,", ",A-first,"), "x.csv"),
                      Catch::Contains("line 3: assignment: expected A-left or B-left, got \"A-first\""));
  REQUIRE_THROWS_WITH(core::parseReviewResults(replaced(",left,1,", ",maybe,1,"), "x.csv"),
                      Catch::Contains("line 3: answer"));
  REQUIRE_THROWS_WITH(core::parseReviewResults(replaced(",left,1,", ",left,0,"), "x.csv"),
                      Catch::Contains("line 3: correct"));
  REQUIRE_THROWS_WITH(core::parseReviewResults(replaced(",1.25,", ",soon,"), "x.csv"),
                      Catch::Contains("line 3: response_s: expected a finite number, got \"soon\""));
  REQUIRE_THROWS_WITH(core::parseReviewResults(replaced("1,1844", "9,1844"), "x.csv"),
                      Catch::Contains("line 3: trial: expected 1..4, got \"9\""));
  REQUIRE_THROWS_WITH(core::parseReviewResults(head + "1,2,3\n", "x.csv"),
                      Catch::Contains("line 3: expected 12 fields, got 3"));
}
