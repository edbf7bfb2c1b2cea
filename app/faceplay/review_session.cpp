// review_session.cpp — operands, stimuli, plan, resume checks and answers of a blind A/B review (review_session.h).
#include "app/faceplay/review_session.h"

#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <random>
#include <set>

#include "app/faceplay/pose_io.h"
#include "core/error.h"
#include "core/file_hash.h"
#include "core/file_io.h"
#include "core/json_guard.h"
#include "core/frame_difference.h"
#include "core/hss_blob.h"
#include "core/text.h"
#include "core/version.h"

namespace fplay::app {
namespace fs = std::filesystem;

namespace {

constexpr int kDefaultTrials = 20;
constexpr double kDefaultSegmentSeconds = 2.0;
constexpr double kErrorSampleRate = 30.0;  ///< frames per second sampled for a segment's max vertex error
constexpr int kMaxErrorSamples = 61;

std::string rigFingerprintText(const core::Rig& rig) {
  const core::RigFingerprint f = core::fingerprint(rig);
  return std::to_string(f.nVertices) + "x" + std::to_string(f.nTargets) + ":" + core::hex64(f.hash);
}

std::string utcNow() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t t = std::chrono::system_clock::to_time_t(now);
  const int ms = static_cast<int>(
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[96];
  std::snprintf(buf, sizeof buf, "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900, tm.tm_mon + 1, tm.tm_mday,
                tm.tm_hour, tm.tm_min, tm.tm_sec, ms);
  return buf;
}

std::string oneLine(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

std::string seconds2(double t) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f", t);
  return buf;
}

// [SECTION] sources

std::vector<ReviewStimulus> posesFromFile(const core::Rig& rig, const std::string& path) {
  // depth, 32-bit integers, float range (json_guard.h) before parsing
  nlohmann::json j = core::parseCheckedJson(core::readFileText(path), path, "poses file");
  std::vector<std::pair<std::string, nlohmann::json>> entries;
  if (j.is_object() && j.contains("poses")) {
    if (!j.contains("version") || j["version"] != kPoseVersion)
      throw FileError(path + ": \"version\": expected " + std::to_string(kPoseVersion) + ", got " +
                      (j.contains("version") ? j["version"].dump() : std::string("nothing")));
    if (!j["poses"].is_array() || j["poses"].empty())
      throw FileError(path + ": \"poses\": expected a non-empty array of {\"name\", \"controls\"}, got " +
                      j["poses"].dump());
    int k = 0;
    for (const auto& p : j["poses"]) {
      ++k;
      if (!p.is_object() || !p.contains("controls"))
        throw FileError(path + ": pose " + std::to_string(k) + ": expected an object with \"controls\", got " +
                        p.dump());
      const std::string name = p.contains("name") && p["name"].is_string() ? p["name"].get<std::string>()
                                                                            : "pose" + std::to_string(k);
      entries.push_back({name, nlohmann::json{{"version", kPoseVersion}, {"controls", p["controls"]}}});
    }
  } else {
    entries.push_back({fs::path(path).stem().string(), j});  // one pose file (pose_io.h)
  }
  std::vector<ReviewStimulus> out;
  std::set<std::string> names;
  for (const auto& [name, pose] : entries) {
    if (!names.insert(name).second) throw FileError(path + ": pose name " + core::quoted(name) + " appears twice");
    const LoadedPose p = parsePose(pose.dump(), path + ": pose " + core::quoted(name), rig);
    if (!p.unknown.empty())
      throw FileError(path + ": pose " + core::quoted(name) + ": control " + core::quoted(p.unknown[0]) +
                      " is not in the rig (controls: " + core::listNames(rig.rules.controls) + ")");
    ReviewStimulus s;
    s.id = oneLine(name);
    s.x = p.x;
    out.push_back(std::move(s));
  }
  return out;
}

}  // namespace

// [SECTION] operands

const core::BlendshapeOperator& ReviewOperand::op() const { return set->get(core::parseRepresentation(representation)); }

ReviewOperand resolveReviewOperand(std::shared_ptr<const core::Rig> rig, const std::string& spec,
                                   const core::Progress& progress) {
  if (spec.empty()) throw InvalidInput("review operand: expected a representation name or a .hss file, got \"\"");
  ReviewOperand o;
  o.spec = spec;
  o.set = std::make_unique<RepresentationSet>(rig);
  std::error_code ec;
  const bool isFile = fs::is_regular_file(spec, ec);
  if (isFile || core::fileExtension(spec) == ".hss") {
    if (!isFile) throw FileError(spec + ": cannot open: no such .hss file");
    o.set->attachBlob(spec);
    o.representation = o.set->hssMatrix(core::Representation::Hss) ? "hss" : "hss-banded";
    o.fingerprint = "xxh64:" + core::hex64(core::fileHash64(spec));
  } else {
    o.set->get(core::parseRepresentation(spec), progress);
    o.representation = spec;
    o.fingerprint = "rig:" + core::hex64(core::fingerprint(*rig).hash) + "/" + spec;
  }
  return o;
}

// [SECTION] stimuli

ReviewSource resolveReviewSource(const core::Rig& rig, const std::string& specIn, int trials, double segmentSeconds,
                                 const std::vector<core::Clip>& extraClips) {
  if (trials < 1) throw InvalidInput("--trials: expected >= 1, got " + std::to_string(trials));
  if (!(segmentSeconds > 0) || !std::isfinite(segmentSeconds))
    throw InvalidInput("--segment: expected seconds > 0, got " + core::describe(segmentSeconds));
  ReviewSource src;
  std::string spec = specIn;
  if (spec == "random" || spec.rfind("random:", 0) == 0) {
    std::uint64_t poseSeed = 1;
    if (spec != "random") {
      const std::string s = spec.substr(7);
      try {
        std::size_t used = 0;
        poseSeed = std::stoull(s, &used);
        if (used != s.size() || s.empty() || s[0] == '-') throw std::invalid_argument(s);
      } catch (const std::exception&) {
        throw InvalidInput("--source: expected random or random:<pose seed>, got " + core::quoted(spec));
      }
    }
    src.description = "random:" + std::to_string(poseSeed);
    for (int k = 0; k < trials; ++k) {
      ReviewStimulus s;
      s.id = src.description + ":" + std::to_string(k);
      s.x = core::seededRandomPose(rig.nControls(), poseSeed, k);
      src.stimuli.push_back(std::move(s));
    }
    return src;
  }
  if (spec.rfind("poses:", 0) == 0) spec = spec.substr(6, spec.find('#') == std::string::npos ? std::string::npos
                                                                                              : spec.find('#') - 6);
  if (core::fileExtension(spec) == ".json") {
    src.stimuli = posesFromFile(rig, spec);
    src.description = "poses:" + spec + "#" + core::hex64(core::fileHash64(spec));
    return src;
  }
  if (spec.rfind("clip:", 0) == 0) spec = spec.substr(5);
  const core::Clip* clip = nullptr;
  std::vector<std::string> names;
  for (const auto* list : {&rig.clips, &extraClips})
    for (const core::Clip& c : *list) {
      names.push_back(c.name);
      if (!clip && c.name == spec) clip = &c;
    }
  if (!clip)
    throw InvalidInput("--source: expected random, random:<seed>, a poses .json file or a clip name (" +
                       (names.empty() ? std::string("this rig has no clips") : core::listNames(names)) + "), got " +
                       core::quoted(specIn));
  src.description = "clip:" + spec;
  src.clips.push_back(*clip);
  src.bindings.push_back(core::bindClip(*clip, rig.rules));
  const double d = clip->duration();
  const int n = std::max(1, static_cast<int>(std::floor(d / segmentSeconds + 1e-9)));
  for (int i = 0; i < n; ++i) {
    ReviewStimulus s;
    s.clip = 0;
    s.t0 = clip->startTime() + i * segmentSeconds;
    s.t1 = d < segmentSeconds ? clip->endTime() : s.t0 + segmentSeconds;
    s.id = oneLine(clip->name) + "@" + seconds2(s.t0) + "-" + seconds2(s.t1);
    src.stimuli.push_back(std::move(s));
  }
  return src;
}

// [SECTION] the session

namespace {

template <class T>
void requireSame(const std::string& path, const std::string& field, const T& inFile, const T& now,
                 const std::string& inFileText, const std::string& nowText) {
  if (!(inFile == now))
    throw InvalidInput("--resume " + path + ": " + field + " in the file is " + inFileText + ", this session has " +
                       nowText + ": the answers there are for another review");
}

void checkAgainstFile(const std::string& path, const core::ReviewHeader& f, const core::ReviewHeader& h) {
  requireSame(path, "rig_fingerprint", f.rigFingerprint, h.rigFingerprint, f.rigFingerprint + " (" + f.rig + ")",
              h.rigFingerprint + " (" + h.rig + ")");
  requireSame(path, "A_fingerprint", f.aFingerprint, h.aFingerprint, f.aFingerprint + " (" + f.a + ")",
              h.aFingerprint + " (" + h.a + ")");
  requireSame(path, "B_fingerprint", f.bFingerprint, h.bFingerprint, f.bFingerprint + " (" + f.b + ")",
              h.bFingerprint + " (" + h.b + ")");
  requireSame(path, "seed", f.seed, h.seed, std::to_string(f.seed), std::to_string(h.seed));
  requireSame(path, "trials", f.trials, h.trials, std::to_string(f.trials), std::to_string(h.trials));
  requireSame(path, "source", f.source, h.source, f.source, h.source);
  requireSame(path, "mode", f.mode, h.mode, enumName(core::kReviewModeNames, f.mode),
              enumName(core::kReviewModeNames, h.mode));
  requireSame(path, "segment_s", f.segmentSeconds, h.segmentSeconds, core::describe(f.segmentSeconds),
              core::describe(h.segmentSeconds));
}

}  // namespace

ReviewSession::ReviewSession(std::shared_ptr<const core::Rig> rig, const ReviewOptions& o,
                             const std::vector<core::Clip>& extraClips, const core::Progress& progress)
    : rig_(std::move(rig)) {
  if (!rig_) throw InvalidInput("review: expected a rig, got none");
  if (o.out.empty() && o.resume.empty()) throw InvalidInput("review: expected --out results.csv or --resume results.csv");
  if (!o.out.empty() && !o.resume.empty() && o.out != o.resume)
    throw InvalidInput("review: --out " + o.out + " and --resume " + o.resume +
                       ": expected one file (a resumed session appends to the file it continues)");
  std::error_code ec;
  if (o.resume.empty() && fs::exists(o.out, ec))
    throw FileError(o.out + ": exists: continue it with --resume, or choose another output");
  std::optional<core::ReviewResults> prev;
  if (!o.resume.empty()) prev = core::loadReviewResults(o.resume);
  const core::ReviewHeader* ph = prev ? &prev->header : nullptr;

  a_ = resolveReviewOperand(rig_, o.a, progress);
  b_ = resolveReviewOperand(rig_, o.b, progress);
  core::ReviewHeader h;
  h.program = core::programVersion();
  h.rig = rig_->name;
  h.rigPath = o.rigPath;
  h.rigFingerprint = rigFingerprintText(*rig_);
  h.a = o.a;
  h.aRepresentation = a_.representation;
  h.aFingerprint = a_.fingerprint;
  h.b = o.b;
  h.bRepresentation = b_.representation;
  h.bFingerprint = b_.fingerprint;
  h.seed = o.seed ? *o.seed : ph ? ph->seed : (static_cast<std::uint64_t>(std::random_device{}()) << 32) ^
                                                  std::random_device{}();
  h.trials = o.trials ? *o.trials : ph ? ph->trials : kDefaultTrials;
  h.mode = o.mode ? *o.mode : ph ? ph->mode : core::ReviewMode::SideBySide;
  const double segment = o.segmentSeconds ? *o.segmentSeconds
                         : ph && ph->segmentSeconds > 0 ? ph->segmentSeconds
                                                        : kDefaultSegmentSeconds;
  source_ = resolveReviewSource(*rig_, o.source ? *o.source : ph ? ph->source : "random", h.trials, segment,
                                extraClips);
  h.source = source_.description;
  h.segmentSeconds = source_.clips.empty() ? 0.0 : segment;
  h.created = utcNow();
  if (ph) checkAgainstFile(o.resume, *ph, h);

  plan_ = core::planReviewTrials(static_cast<int>(source_.stimuli.size()), h.trials, h.seed);
  done_.assign(plan_.size(), 0);
  if (prev) {
    markAnswered(prev->rows, o.resume, h.seed);
    writer_ = std::make_unique<core::ReviewResultsWriter>(core::ReviewResultsWriter::resume(o.resume));
  } else {
    writer_ = std::make_unique<core::ReviewResultsWriter>(core::ReviewResultsWriter::create(o.out, h));
  }
  // resumed without --reviewer: the reviewer who answered last (`faceplay --resume ann.csv` goes on as ann)
  reviewer_ = !o.reviewer.empty()            ? oneLine(o.reviewer)
              : prev && !prev->rows.empty() ? prev->rows.back().reviewer
                                            : "anonymous";
  prepare(0);
}

void ReviewSession::markAnswered(const std::vector<core::ReviewRow>& rows, const std::string& path,
                                 std::uint64_t seed) {
  for (const core::ReviewRow& r : rows) {
    const std::string at = "--resume " + path + ": trial " + std::to_string(r.trial) + ": ";
    const core::ReviewTrialPlan& p = plan_[static_cast<std::size_t>(r.trial - 1)];
    if (done_[r.trial - 1]) throw InvalidInput(at + "answered twice (edited file?)");
    if (r.seed != seed)
      throw InvalidInput(at + "seed " + std::to_string(r.seed) + ", expected " + std::to_string(seed));
    const std::string& id = source_.stimuli[static_cast<std::size_t>(p.stimulus)].id;
    if (r.poseId != id || r.aFirst != p.aFirst)
      throw InvalidInput(at + "pose " + core::quoted(r.poseId) + (r.aFirst ? " A first" : " B first") +
                         " does not match the plan for seed " + std::to_string(seed) + " (" + core::quoted(id) +
                         (p.aFirst ? " A first" : " B first") + ")");
    done_[r.trial - 1] = 1;
  }
}

void ReviewSession::prepare(int from) {
  current_ = -1;
  for (int i = from; i < nTrials(); ++i)
    if (!done_[i]) {
      current_ = i;
      break;
    }
  if (current_ < 0)
    for (int i = 0; i < from; ++i)
      if (!done_[i]) {
        current_ = i;
        break;
      }
  if (current_ >= 0) currentMaxError_ = trialMaxError();
}

double ReviewSession::trialMaxError() const {
  const ReviewStimulus& s = stimulus();
  const core::BlendshapeOperator &A = a_.op(), &B = b_.op();
  if (!s.isSegment()) return core::frameDifference(*rig_, A, B, s.x).maxCoeff();
  const double len = s.t1 - s.t0;
  const int n = std::clamp(static_cast<int>(std::ceil(len * kErrorSampleRate)) + 1, 2, kMaxErrorSamples);
  double worst = 0;
  for (int f = 0; f < n; ++f) {
    const Eigen::VectorXf x = core::sampleControls(source_.clips[s.clip], source_.bindings[s.clip],
                                                   rig_->nControls(), s.t0 + len * f / (n - 1));
    worst = std::max(worst, static_cast<double>(core::frameDifference(*rig_, A, B, x).maxCoeff()));
  }
  return worst;
}

int ReviewSession::trialNumber() const {
  if (finished()) throw InvalidInput("review: the session is finished (" + std::to_string(nTrials()) + " trials)");
  return current_ + 1;
}

const ReviewStimulus& ReviewSession::stimulus() const {
  trialNumber();  // throws when finished
  return source_.stimuli[static_cast<std::size_t>(plan_[static_cast<std::size_t>(current_)].stimulus)];
}

Eigen::VectorXf ReviewSession::controls(double seconds) const {
  const ReviewStimulus& s = stimulus();
  if (!s.isSegment()) return s.x;
  const double len = s.t1 - s.t0;
  const double t = len > 0 ? s.t0 + std::fmod(std::max(seconds, 0.0), len) : s.t0;
  return core::sampleControls(source_.clips[s.clip], source_.bindings[s.clip], rig_->nControls(), t);
}

double ReviewSession::segmentDuration() const {
  const ReviewStimulus& s = stimulus();
  return s.isSegment() ? s.t1 - s.t0 : 0.0;
}

const ReviewOperand& ReviewSession::operand(ReviewSide side) const {
  trialNumber();
  const bool aFirst = plan_[static_cast<std::size_t>(current_)].aFirst;
  return (side == ReviewSide::First) == aFirst ? a_ : b_;
}

RepresentationSet& ReviewSession::representations(ReviewSide side) { return *operand(side).set; }
const std::string& ReviewSession::representation(ReviewSide side) const { return operand(side).representation; }
const core::BlendshapeOperator& ReviewSession::op(ReviewSide side) const { return operand(side).op(); }

void ReviewSession::answer(core::ReviewAnswer answer, int confidence, double responseSeconds,
                           const std::string& comment) {
  core::ReviewRow r;
  r.trial = trialNumber();
  const core::ReviewTrialPlan& p = plan_[static_cast<std::size_t>(current_)];
  r.seed = header().seed;
  r.poseId = stimulus().id;
  r.aFirst = p.aFirst;
  r.answer = answer;
  r.confidence = confidence;
  r.responseSeconds = responseSeconds;
  r.reviewer = reviewer_;
  r.comment = oneLine(comment);
  r.maxVertexError = currentMaxError_;
  r.answeredAt = utcNow();
  writer_->append(r);  // validates; on failure nothing is written and the trial stays current
  done_[static_cast<std::size_t>(current_)] = 1;
  prepare(current_ + 1);
}

}  // namespace fplay::app
