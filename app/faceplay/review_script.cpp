// review_script.cpp — script events → the review screen (review_script.h).
#include "app/faceplay/review_script.h"

#include <algorithm>
#include <optional>

#include "app/faceplay/review_screen.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/review_results.h"

namespace fplay::app {

namespace {

constexpr std::pair<const char*, ReviewKey> kKeyNames[] = {
    {"Left", ReviewKey::Left},     {"Right", ReviewKey::Right},   {"Down", ReviewKey::Down},
    {"1", ReviewKey::Confidence1}, {"2", ReviewKey::Confidence2}, {"3", ReviewKey::Confidence3},
    {"Enter", ReviewKey::Submit},  {"F", ReviewKey::Frame},       {"Escape", ReviewKey::Quit}};

ReviewKey reviewKey(const std::string& name) {
  std::string list;
  for (const auto& [n, k] : kKeyNames) {
    if (name == n) return k;
    list += (list.empty() ? "" : ", ") + std::string(n);
  }
  throw InvalidInput("press_key: a review has the keys " + list + ", got \"" + name + "\"");
}

ReviewButton button(const std::string& b) {
  return b == "middle" ? ReviewButton::Middle : b == "right" ? ReviewButton::Right : ReviewButton::Left;
}

void dumpState(ReviewScreen& s, const std::string& path, double now) {
  nlohmann::ordered_json j;
  const char* phases[3] = {"trial", "finished", "stopped"};
  j["phase"] = phases[static_cast<int>(s.phase())];
  j["trial"] = s.session().finished() ? 0 : s.session().trialNumber();
  j["trials"] = s.nTrials();
  j["answered"] = s.nAnswered();
  j["results"] = s.resultsPath();
  j["mode"] = core::enumName(core::kReviewModeNames, s.mode());
  const std::optional<ReviewSide> shown = s.flipShown(now);
  j["showing"] = shown ? nlohmann::ordered_json(*shown == ReviewSide::First ? 1 : 2) : nlohmann::ordered_json();
  const ReviewForm& f = s.form();
  j["form"] = {{"answer", f.answer ? core::reviewAnswerWord(*f.answer, s.mode()) : ""},
               {"confidence", f.confidence},
               {"comment", f.comment}};
  const render::OrbitCamera& c = s.view().camera;
  j["camera"] = {{"distance", c.distance}, {"yaw", c.yaw}, {"pitch", c.pitch}};
  j["message"] = s.message();
  j["errors"] = s.errors;
  core::writeFileAtomic(path, j.dump(2) + "\n");
}

}  // namespace

void runReviewScriptEvent(ReviewScreen& s, const ScriptEvent& e, double now) {
  const auto& a = e.args;
  const std::string& d = e.action;
  auto str = [&](const char* k) { return a[k].get<std::string>(); };
  try {
    if (d == "review_answer") {
      s.choose(core::parseReviewAnswer(str("answer"), s.mode(), "review_answer: \"answer\""));
      s.setConfidence(a["confidence"].get<int>());
      if (a.contains("comment")) s.setComment(str("comment"));
      if (!s.submit(now)) throw InvalidInput("review_answer: not saved: " + s.message());
    } else if (d == "review_comment") {
      s.setComment(str("text"));
    } else if (d == "press_key") {
      s.key(reviewKey(str("key")), now);
    } else if (d == "mouse_drag") {
      const ReviewButton b = button(str("button"));
      const double x0 = a["from"][0], y0 = a["from"][1], x1 = a["to"][0], y1 = a["to"][1];
      const int steps = std::max(1, a.value("steps", 10));
      s.press(b, a.value("alt", false), x0, y0, false);
      for (int i = 1; i <= steps; ++i) s.move(x0 + (x1 - x0) * i / steps, y0 + (y1 - y0) * i / steps);
      s.release(b);
    } else if (d == "scroll") {
      s.scroll(a["notches"].get<double>(), false);
    } else if (d == "frame") {
      s.key(ReviewKey::Frame, now);
    } else if (d == "screenshot") {
      s.screenshotPath = str("path");
    } else if (d == "dump_state") {
      dumpState(s, str("path"), now);
    } else if (d == "quit") {
      s.quit = true;
    } else {
      throw InvalidInput("\"" + d +
                         "\" has no meaning in a review (review events: review_answer, review_comment, press_key, "
                         "mouse_drag, scroll, frame, screenshot, dump_state, quit)");
    }
  } catch (const std::exception& ex) {
    s.errors.push_back("script event \"" + d + "\" at t=" + std::to_string(e.t) + ": " + ex.what());
  }
}

void ReviewScriptPlayer::runDue(ReviewScreen& s, double now) {
  // events act on what is on screen: while a trial waits for its first frame (the window's start, or the frame
  // after an answer), the due events wait too, so a slow first frame never makes an answer miss its trial
  const bool waiting = s.phase() == ReviewPhase::Trial && !s.trialOnScreen();
  while (!waiting && next_ < events_.size() && events_[next_].t <= now) {
    runReviewScriptEvent(s, events_[next_++], now);
    if (s.phase() == ReviewPhase::Trial && !s.trialOnScreen()) break;  // answered: the rest after the next frame
  }
  if (!events_.empty() && next_ == events_.size() && ++framesAfterLast_ > 2) s.quit = true;
}

}  // namespace fplay::app
