// review_panel.cpp — the review window's ImGui overlay (review_screen.h, drawReviewOverlay): the top bar, the answer
// panel and the final / stopped screens. Everything here is drawn from ReviewScreen's texts and form, which do not
// depend on which side is A; the bars sit outside reviewLayout's views.
#include <imgui.h>
#include <imgui_stdlib.h>

#include <algorithm>
#include <string>
#include <vector>

#include "app/faceplay/review_screen.h"

namespace fplay::app {

namespace {

constexpr ImGuiWindowFlags kBarFlags = ImGuiWindowFlags_NoTitleBar | ImGuiWindowFlags_NoResize |
                                       ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoCollapse |
                                       ImGuiWindowFlags_NoSavedSettings | ImGuiWindowFlags_NoScrollbar;

void topBar(ReviewScreen& s, double now) {
  const ImVec2 d = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2(0, 0));
  ImGui::SetNextWindowSize(ImVec2(d.x, kReviewTopBarHeight));
  ImGui::Begin("##review-top", nullptr, kBarFlags);
  ImGui::SetCursorPosY((kReviewTopBarHeight - ImGui::GetTextLineHeight()) * 0.5f);
  ImGui::TextUnformatted(s.progressText().c_str());
  if (const std::optional<ReviewSide> shown = s.flipShown(now)) {
    const char* tag = *shown == ReviewSide::First ? "Showing: FIRST (1)" : "Showing: SECOND (2)";
    ImGui::SameLine(d.x * 0.5f - ImGui::CalcTextSize(tag).x * 0.5f);
    ImGui::TextUnformatted(tag);
  }
  const char* help = "Drag: orbit   MMB: pan   RMB / wheel: zoom   F: frame   Esc: quit";
  ImGui::SameLine(d.x - ImGui::CalcTextSize(help).x - 16);
  ImGui::TextDisabled("%s", help);
  ImGui::End();
}

/// A button that stays highlighted while `on`.
bool toggleButton(const char* label, bool on, const ImVec2& size) {
  if (on) ImGui::PushStyleColor(ImGuiCol_Button, ImGui::GetStyleColorVec4(ImGuiCol_ButtonActive));
  const bool pressed = ImGui::Button(label, size);
  if (on) ImGui::PopStyleColor();
  return pressed;
}

void answerPanel(ReviewScreen& s, double now) {
  const ImVec2 d = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2(0, d.y - kReviewPanelHeight));
  ImGui::SetNextWindowSize(ImVec2(d.x, kReviewPanelHeight));
  ImGui::Begin("##review-answer", nullptr, kBarFlags);
  ReviewForm& f = s.form();
  const bool flip = s.mode() == core::ReviewMode::Flip;
  ImGui::TextUnformatted(flip ? "Which of the two views is the original?  (keys: Left = first, Down = can't tell, "
                                "Right = second)"
                              : "Which view is the original?  (keys: Left, Down = can't tell, Right)");
  const float w = (ImGui::GetContentRegionAvail().x - 2 * ImGui::GetStyle().ItemSpacing.x) / 3.0f;
  const core::ReviewAnswer order[3] = {core::ReviewAnswer::First, core::ReviewAnswer::CantTell,
                                       core::ReviewAnswer::Second};
  for (int i = 0; i < 3; ++i) {
    if (i) ImGui::SameLine();
    if (toggleButton(s.answerLabel(order[i]), f.answer == order[i], ImVec2(w, 28))) s.choose(order[i]);
  }
  ImGui::TextUnformatted("Confidence (keys 1-3):");
  const char* levels[3] = {"1 guess", "2 fairly sure", "3 sure"};
  for (int c = 1; c <= 3; ++c) {
    ImGui::SameLine();
    if (ImGui::RadioButton(levels[c - 1], f.confidence == c)) s.setConfidence(c);
  }
  ImGui::TextUnformatted("Comment (optional):");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(d.x * 0.5f);
  const bool enter = ImGui::InputText("##comment", &f.comment, ImGuiInputTextFlags_EnterReturnsTrue);
  ImGui::SameLine();
  ImGui::BeginDisabled(!s.canSubmit());
  const bool pressed = ImGui::Button("Submit (Enter)", ImVec2(160, 0));
  ImGui::EndDisabled();
  if (pressed || enter) s.submit(now);
  if (!s.message().empty()) ImGui::TextColored(ImVec4(1.0f, 0.75f, 0.3f, 1.0f), "%s", s.message().c_str());
  ImGui::End();
}

/// The final or stopped screen: a centred window with `lines`, and Quit.
void endScreen(ReviewScreen& s, const char* title, const std::vector<std::string>& lines) {
  const ImVec2 d = ImGui::GetIO().DisplaySize;
  ImGui::SetNextWindowPos(ImVec2(d.x * 0.5f, d.y * 0.5f), ImGuiCond_Always, ImVec2(0.5f, 0.5f));
  ImGui::SetNextWindowSize(ImVec2(std::min(d.x - 40.0f, 820.0f), 0));
  ImGui::Begin(title, nullptr, kBarFlags & ~ImGuiWindowFlags_NoTitleBar);
  for (const std::string& l : lines) ImGui::TextWrapped("%s", l.c_str());
  ImGui::Spacing();
  if (ImGui::Button("Quit (Esc)", ImVec2(140, 0))) s.quit = true;
  ImGui::End();
}

}  // namespace

void drawReviewOverlay(ReviewScreen& s, double now) {
  const std::string n = std::to_string(s.nTrials()), k = std::to_string(s.nAnswered());
  switch (s.phase()) {
    case ReviewPhase::Trial:
      topBar(s, now);
      answerPanel(s, now);
      break;
    case ReviewPhase::Finished:
      endScreen(s, "Review complete", {"All " + n + " trials are answered: the results file is complete.",
                                       "Results: " + s.resultsPath(),
                                       "Summarize: facepack review-summary " + s.resultsPath()});
      break;
    case ReviewPhase::Stopped:
      endScreen(s, "Review stopped", {"The views could not be drawn, so this review stops here.",
                                      k + " of " + n + " answers are saved in " + s.resultsPath() + ".",
                                      "Continue later: faceplay --resume " + s.resultsPath()});
      break;
  }
}

}  // namespace fplay::app
