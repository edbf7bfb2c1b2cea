// panel_help.cpp — Help: the Help menu, the keyboard-shortcut window (the bindings of viewport_input.h and the
// menus), the short "How to pose a face" page, and tip(), the tooltip every control gets.
#include <imgui.h>

#include "app/faceplay/app_context.h"

namespace fplay::app {

namespace {

struct Shortcut {
  const char* keys;
  const char* what;
};
constexpr Shortcut kShortcuts[] = {
    {"Space", "play / pause the clip"},
    {"Left / Right", "previous / next frame (at the clip's frame rate)"},
    {"K", "key the current pose at the playhead (starts a clip when there is none)"},
    {"Ctrl+Z", "undo"},
    {"Ctrl+Shift+Z, Ctrl+Y", "redo"},
    {"Ctrl+S", "save the pose and the clip"},
    {"Ctrl+O", "open a file (rig, blob, clip, pose)"},
    {"Ctrl+Q", "quit (asks first when something is unsaved)"},
    {"Esc", "close the open menu or dialog (never quits)"},
    {"F", "frame the face"},
    {"W", "wireframe"},
    {"H", "error heatmap (distance to the dense rig)"},
    {"Alt+LMB drag, LMB drag on empty space", "orbit"},
    {"Alt+MMB drag, MMB drag", "pan"},
    {"Alt+RMB drag", "dolly"},
    {"mouse wheel", "zoom"},
    {"drop a file on the window", "open it: .glb/.gltf/OBJ folder = rig, .hss = blob, .csv = clip, .json = pose"},
};

constexpr const char* kHowToPose =
    "1. Sliders on the left are the face's controls, grouped by region (brows, eyes, mouth, jaw...). Drag one to "
    "move that part; type in the search box to find a control by name (\"smile\", \"blink\").\n\n"
    "2. Left and right controls come in pairs (_L / _R). Edit > L/R symmetry lock moves both together.\n\n"
    "3. Build an expression from a few controls: a smile is mouthSmile_L/_R plus a little cheekSquint; surprise is "
    "browInnerUp + browOuterUp + eyeWide + a small jawOpen. Small values (0.2 - 0.6) read more naturally than 1.\n\n"
    "4. The secondaries panel shows what the rig adds on its own (in-betweens, correctives) for your pose.\n\n"
    "5. To animate: Timeline > New clip sets the length and frame rate. Move the playhead, pose, press K. Keys past "
    "the end make the clip longer. Drag a key marker to move it; right-click it to copy, paste or delete. Choose "
    "step, linear or cubic interpolation.\n\n"
    "6. On a captured take (a key every frame) your edit becomes a smooth offset that eases in and out over the "
    "'ease' frames, so nothing pops.\n\n"
    "7. Save: File > Save pose (.json), File > Export clip (.glb clip file or Live Link .csv). Unsaved work is kept "
    "in a crash journal and offered back at the next start.";

}  // namespace

void tip(const char* text) {
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled)) ImGui::SetTooltip("%s", text);
}

void drawHelpMenu(AppContext& c) {
  if (!ImGui::BeginMenu("Help")) return;
  if (ImGui::MenuItem("Keyboard shortcuts")) c.ui.showHelp = true;
  if (ImGui::MenuItem("How to pose a face")) c.ui.showHowTo = true;
  ImGui::EndMenu();
}

void drawHelpWindows(AppContext& c) {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  if (c.ui.showHelp) {
    ImGui::SetNextWindowPos(ImVec2(vp->Pos.x + vp->Size.x * 0.5f, vp->Pos.y + vp->Size.y * 0.4f), ImGuiCond_Appearing,
                            ImVec2(0.5f, 0.5f));
    if (ImGui::Begin("Keyboard shortcuts", &c.ui.showHelp, ImGuiWindowFlags_AlwaysAutoResize)) {
      if (ImGui::BeginTable("keys", 2, ImGuiTableFlags_RowBg | ImGuiTableFlags_BordersInnerV)) {
        for (const Shortcut& s : kShortcuts) {
          ImGui::TableNextRow();
          ImGui::TableSetColumnIndex(0);
          ImGui::TextUnformatted(s.keys);
          ImGui::TableSetColumnIndex(1);
          ImGui::TextUnformatted(s.what);
        }
        ImGui::EndTable();
      }
    }
    ImGui::End();
  }
  if (c.ui.showHowTo) {
    ImGui::SetNextWindowPos(ImVec2(vp->Pos.x + vp->Size.x * 0.5f, vp->Pos.y + vp->Size.y * 0.4f), ImGuiCond_Appearing,
                            ImVec2(0.5f, 0.5f));
    ImGui::SetNextWindowSize(ImVec2(520, 0), ImGuiCond_Appearing);
    if (ImGui::Begin("How to pose a face", &c.ui.showHowTo)) {
      ImGui::PushTextWrapPos(0.0f);
      ImGui::TextUnformatted(kHowToPose);
      ImGui::PopTextWrapPos();
    }
    ImGui::End();
  }
}

}  // namespace fplay::app
