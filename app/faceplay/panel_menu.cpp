// panel_menu.cpp — the main menu bar (File / Edit / View / Representation), the path prompt used by File actions
// (no native file dialogs: a modal with a text field), the error modal and the unmapped-channels list.
#include <imgui.h>

#include <cstdio>
#include <cstring>

#include "app/faceplay/app_context.h"

namespace fplay::app {

float layoutTop() { return ImGui::GetMainViewport()->Pos.y + ImGui::GetFrameHeight() + 6.0f; }

void drawMenuBar(AppContext& c) {
  if (!ImGui::BeginMainMenuBar()) return;
  if (ImGui::BeginMenu("File")) {
    if (ImGui::MenuItem("Open rig...")) c.ui.pathAction = PathAction::OpenRig;
    if (ImGui::MenuItem("Open demo rig")) actionOpenRig(c, "");
    if (ImGui::MenuItem("Load .hss blob...")) c.ui.pathAction = PathAction::AttachBlob;
    ImGui::Separator();
    if (ImGui::MenuItem("Import clip...")) c.ui.pathAction = PathAction::ImportClip;
    if (ImGui::MenuItem("Export clip as glTF...", nullptr, false, c.session.clip() != nullptr))
      c.ui.pathAction = PathAction::ExportClip;
    ImGui::Separator();
    if (ImGui::MenuItem("Save pose...")) c.ui.pathAction = PathAction::SavePose;
    if (ImGui::MenuItem("Load pose...")) c.ui.pathAction = PathAction::LoadPose;
    if (ImGui::MenuItem("Screenshot...")) c.ui.pathAction = PathAction::Screenshot;
    ImGui::Separator();
    if (ImGui::MenuItem("Quit", "Esc")) c.ui.quit = true;
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Edit")) {
    if (ImGui::MenuItem("Undo", "Ctrl+Z", false, c.session.history().canUndo())) actionUndo(c);
    if (ImGui::MenuItem("Redo", "Ctrl+Shift+Z")) actionRedo(c);
    if (ImGui::MenuItem("Reset controls")) c.session.resetControls();
    ImGui::MenuItem("L/R symmetry lock", nullptr, &c.session.symmetryLock);
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("View")) {
    if (ImGui::MenuItem("Frame model", "F")) c.ui.frameRequested = true;
    ImGui::MenuItem("Wireframe", "W", &c.ui.draw.wireframe);
    for (std::size_t i = 0; i < c.quantities.size(); ++i) {  // the mesh's quantities (mesh_quantity.h)
      MeshQuantity& q = c.quantities[i];
      const char shortcut[2] = {q.shortcut(), '\0'};
      bool shown = q.shown();
      if (ImGui::MenuItem(q.title(), shortcut, &shown)) c.quantities.show(q, shown);
    }
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Representation")) {
    for (const core::RepresentationTraits& t : core::kRepresentations)
      if (ImGui::MenuItem(t.name, nullptr, t.id == c.session.representation())) actionChooseRepresentation(c, t.id);
    ImGui::EndMenu();
  }
  if (const BackgroundHssBuild* b = c.session.build()) {  // background HSS build: stage, fraction, time, Cancel
    const auto [stage, f] = b->progress();
    char label[96];
    std::snprintf(label, sizeof label, "%s: %s %.0f%% (%.1f s)", b->name(), stage.c_str(), 100.0 * f, b->seconds());
    ImGui::SameLine(ImGui::GetWindowWidth() * 0.45f);
    ImGui::ProgressBar(static_cast<float>(f), ImVec2(ImGui::GetWindowWidth() * 0.25f, 0), label);
    ImGui::SameLine();
    if (ImGui::SmallButton("Cancel")) actionCancelBuild(c);
  } else if (!c.ui.status.empty()) {
    ImGui::SameLine(ImGui::GetWindowWidth() - ImGui::CalcTextSize(c.ui.status.c_str()).x - 16);
    ImGui::TextDisabled("%s", c.ui.status.c_str());
  }
  ImGui::EndMainMenuBar();
}

namespace {
const char* promptTitle(PathAction a) {
  switch (a) {
    case PathAction::OpenRig: return "Open rig (.glb / .gltf / OBJ folder)";
    case PathAction::AttachBlob: return "Load .hss blob";
    case PathAction::ImportClip: return "Import clip (.csv / .glb / .gltf)";
    case PathAction::SavePose: return "Save pose (.json)";
    case PathAction::LoadPose: return "Load pose (.json)";
    case PathAction::ExportClip: return "Export clip as glTF (.glb / .gltf)";
    case PathAction::Screenshot: return "Screenshot (.png)";
    default: return "";
  }
}
}  // namespace

void drawPopups(AppContext& c) {
  // path prompt
  PathAction& open = c.ui.promptOpen;
  if (c.ui.pathAction != PathAction::None && open == PathAction::None) {
    open = c.ui.pathAction;
    if (open == PathAction::SavePose || open == PathAction::LoadPose)
      std::strncpy(c.ui.pathBuffer, c.ui.lastPosePath.c_str(), sizeof c.ui.pathBuffer - 1);
    ImGui::OpenPopup("Path");
  }
  if (ImGui::BeginPopupModal("Path", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::TextUnformatted(promptTitle(open));
    ImGui::SetNextItemWidth(480);
    if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
    const bool enter = ImGui::InputText("##path", c.ui.pathBuffer, sizeof c.ui.pathBuffer,
                                        ImGuiInputTextFlags_EnterReturnsTrue);
    const bool ok = ImGui::Button("OK", ImVec2(100, 0)) || enter;
    ImGui::SameLine();
    const bool cancel = ImGui::Button("Cancel", ImVec2(100, 0));
    if (ok || cancel) {
      const std::string path = c.ui.pathBuffer;
      const PathAction a = open;
      open = PathAction::None;
      c.ui.pathAction = PathAction::None;
      ImGui::CloseCurrentPopup();
      if (ok) {
        switch (a) {
          case PathAction::OpenRig: actionOpenRig(c, path); break;
          case PathAction::AttachBlob: actionAttachBlob(c, path); break;
          case PathAction::ImportClip: actionImportClip(c, path); break;
          case PathAction::SavePose: actionSavePose(c, path); break;
          case PathAction::LoadPose: actionLoadPose(c, path); break;
          case PathAction::ExportClip: actionExportClip(c, path); break;
          case PathAction::Screenshot: c.ui.screenshotPath = path; break;
          default: break;
        }
      }
    }
    ImGui::EndPopup();
  }

  // error modal (one message at a time)
  if (!c.ui.errors.empty() && !ImGui::IsPopupOpen("Error")) ImGui::OpenPopup("Error");
  if (ImGui::BeginPopupModal("Error", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::PushTextWrapPos(560);
    ImGui::TextUnformatted(c.ui.errors.empty() ? "" : c.ui.errors.front().c_str());
    ImGui::PopTextWrapPos();
    if (c.ui.errors.size() > 1)
      ImGui::TextDisabled("The current rig was kept. (%zu more message(s) after this one)", c.ui.errors.size() - 1);
    else
      ImGui::TextDisabled("The current rig was kept.");
    if (ImGui::Button("OK", ImVec2(120, 0)) || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Enter))) {
      if (!c.ui.errors.empty()) c.ui.errors.pop_front();
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }

  // list popup (unmapped channels, unknown pose controls)
  if (!c.ui.listLines.empty() && c.ui.errors.empty() && !ImGui::IsPopupOpen("List")) ImGui::OpenPopup("List");
  if (ImGui::BeginPopupModal("List", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::TextUnformatted(c.ui.listTitle.c_str());
    ImGui::BeginChild("lines", ImVec2(420, 200), true);
    for (const auto& l : c.ui.listLines) ImGui::TextUnformatted(l.c_str());
    ImGui::EndChild();
    if (ImGui::Button("OK", ImVec2(120, 0))) {
      c.ui.listLines.clear();
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
}

}  // namespace fplay::app
