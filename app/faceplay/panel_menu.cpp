// panel_menu.cpp — the main menu bar (File / Edit / View / Representation / Help), the file browser used by File
// actions (no native file dialogs: a modal with the folder's entries filtered by type, the recent files and a path
// field; file_browser.h), the error modal and the unmapped-channels list.
#include <imgui.h>
#include <imgui_internal.h>  // ClosePopupToLevel: Esc closes menus (ImGui 1.86 has no public call for it)

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <filesystem>

#include "app/faceplay/app_context.h"
#include "app/faceplay/file_kind.h"
#include "core/file_io.h"

namespace fplay::app {

namespace fs = std::filesystem;

bool escape(const AppContext& c) {
  return c.ui.closePopups || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Escape));
}

float layoutTop() { return ImGui::GetMainViewport()->Pos.y + ImGui::GetFrameHeight() + 6.0f; }

namespace {

bool item(const char* label, const char* shortcut, const char* help, bool enabled = true) {
  const bool clicked = ImGui::MenuItem(label, shortcut, false, enabled);
  tip(help);
  return clicked;
}

/// Esc: closes the menus and non-modal popups over the topmost modal dialog (or all of them).
void closeMenus() {
  ImGuiContext& g = *GImGui;
  int keep = 0;
  for (int i = 0; i < g.OpenPopupStack.Size; ++i)
    if (g.OpenPopupStack[i].Window && (g.OpenPopupStack[i].Window->Flags & ImGuiWindowFlags_Modal)) keep = i + 1;
  if (g.OpenPopupStack.Size > keep) ImGui::ClosePopupToLevel(keep, true);
}

}  // namespace

void drawMenuBar(AppContext& c) {
  if (c.ui.closePopups) closeMenus();  // the dialogs see the flag too (drawPopups clears it)
  if (!ImGui::BeginMainMenuBar()) return;
  if (!c.ui.openMenu.empty()) {  // a script's open_menu (the menu's popup id is its label in the bar)
    ImGui::OpenPopup(c.ui.openMenu.c_str());
    c.ui.openMenu.clear();
  }
  PlayerSession& s = c.session;
  if (ImGui::BeginMenu("File")) {
    if (item("Open...", "Ctrl+O", "Open any file by its type: a rig, an .hss blob, a clip or a pose."))
      c.ui.pathAction = PathAction::OpenAny;
    if (item("Open rig...", nullptr, "A .glb / .gltf rig or a folder of OBJ targets (ICT-FaceKit layout)."))
      c.ui.pathAction = PathAction::OpenRig;
    if (item("Open demo rig", nullptr, "The procedural demo face (no files needed).")) actionRequestOpenRig(c, "");
    if (item("Load .hss blob...", nullptr, "A compressed blob made by `facepack compress` for this rig."))
      c.ui.pathAction = PathAction::AttachBlob;
    if (ImGui::BeginMenu("Recent files")) {
      if (c.ui.recent.files().empty()) ImGui::TextDisabled("(none yet)");
      for (const std::string& f : c.ui.recent.files())
        if (ImGui::MenuItem(f.c_str())) {
          const std::string path = f;  // actionOpenFile reorders the list
          if (actionOpenFile(c, path)) c.ui.recent.add(path);
        }
      ImGui::EndMenu();
    }
    ImGui::Separator();
    if (item("New clip...", nullptr, "An empty clip of the length and frame rate you choose; pose and press K to key."))
      c.ui.newClipDialog = true;
    if (item("Import clip...", nullptr, "A Live Link Face .csv take or the clips of a .glb / .gltf file."))
      c.ui.pathAction = PathAction::ImportClip;
    if (item("Export clip...", nullptr,
             "The active clip alone: .glb / .gltf (a glTF animation naming this rig) or .csv (Live Link Face).",
             s.clip() && s.clip()->nKeys() > 0))
      c.ui.pathAction = PathAction::ExportClipOnly;
    if (item("Export rig with clip...", nullptr, "The whole rig as glTF, with the active clip added.", s.clip() != nullptr))
      c.ui.pathAction = PathAction::ExportClip;
    ImGui::Separator();
    if (item("Save pose...", "Ctrl+S", "The current slider values as a .json pose file."))
      c.ui.pathAction = PathAction::SavePose;
    if (item("Load pose...", nullptr, "Set the sliders from a .json pose file (undoable)."))
      c.ui.pathAction = PathAction::LoadPose;
    if (item("Screenshot...", nullptr, "A .png of the whole window.")) c.ui.pathAction = PathAction::Screenshot;
    ImGui::Separator();
    if (item("Quit", "Ctrl+Q", "Asks to save first when the pose or a clip has unsaved changes."))
      actionRequestQuit(c);
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Edit")) {
    if (item("Undo", "Ctrl+Z", "Undo the last slider, key or clip edit.", s.history().canUndo())) actionUndo(c);
    if (item("Redo", "Ctrl+Shift+Z", "Redo what was undone.")) actionRedo(c);
    if (item("Reset controls", nullptr, "Every slider back to 0 (undoable).")) s.resetControls();
    ImGui::MenuItem("L/R symmetry lock", nullptr, &s.symmetryLock);
    tip("Moving a _L control moves its _R partner too (and the other way round).");
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("View")) {
    if (item("Frame model", "F", "Fit the face, every shape at full weight, in the view.")) c.ui.frameRequested = true;
    if (ImGui::MenuItem("Frame all", nullptr, &c.ui.frameAll)) c.ui.frameRequested = true;
    tip("Also fit every frame of the clip (head turns, shapes summed) when framing.");
    const struct { const char* label; const char* name; const char* tipText; } views[] = {
        {"Front", "front", "Look at the face from the front."},
        {"Side", "side", "Look at the face from its left side (+x)."},
        {"Three-quarter", "three-quarter", "Look from 35 degrees to the side and 12 degrees above."}};
    for (const auto& v : views) {
      if (ImGui::MenuItem(v.label, nullptr, cameraViewName(c.ui.view) == v.name)) {
        c.ui.view = parseCameraView(v.name);
        c.ui.frameRequested = true;
      }
      tip(v.tipText);
    }
    ImGui::MenuItem("Wireframe", "W", &c.ui.draw.wireframe);
    tip("Draw the mesh's edges over the surface.");
    for (std::size_t i = 0; i < c.quantities.size(); ++i) {  // the mesh's quantities (mesh_quantity.h)
      MeshQuantity& q = c.quantities[i];
      const char shortcut[2] = {q.shortcut(), '\0'};
      bool shown = q.shown();
      if (ImGui::MenuItem(q.title(), shortcut, &shown)) c.quantities.show(q, shown);
      tip("Colour the face by this quantity (its legend opens beside the view).");
    }
    ImGui::EndMenu();
  }
  if (ImGui::BeginMenu("Representation")) {
    for (const core::RepresentationTraits& t : core::kRepresentations) {
      if (ImGui::MenuItem(t.name, nullptr, t.id == s.representation())) actionChooseRepresentation(c, t.id);
      tip(t.description);
    }
    ImGui::EndMenu();
  }
  drawHelpMenu(c);
  if (const BackgroundHssBuild* b = s.build()) {  // background HSS build: stage, fraction, time, Cancel
    const auto [stage, f] = b->progress();
    char label[96];
    std::snprintf(label, sizeof label, "%s: %s %.0f%% (%.1f s)", b->name(), stage.c_str(), 100.0 * f, b->seconds());
    ImGui::SameLine(ImGui::GetWindowWidth() * 0.45f);
    ImGui::ProgressBar(static_cast<float>(f), ImVec2(ImGui::GetWindowWidth() * 0.25f, 0), label);
    tip("Building the compressed representation in the background; the current one stays on screen.");
    ImGui::SameLine();
    if (ImGui::SmallButton("Cancel")) actionCancelBuild(c);
    tip("Stop the build; the current representation stays.");
  } else if (!c.ui.status.empty()) {
    ImGui::SameLine(ImGui::GetWindowWidth() - ImGui::CalcTextSize(c.ui.status.c_str()).x - 16);
    ImGui::TextDisabled("%s", c.ui.status.c_str());
  }
  ImGui::EndMainMenuBar();
}

namespace {

const char* promptTitle(PathAction a) {
  switch (a) {
    case PathAction::OpenAny: return "Open (rig .glb / .gltf / OBJ folder, blob .hss, clip .csv, pose .json)";
    case PathAction::OpenRig: return "Open rig (.glb / .gltf / OBJ folder)";
    case PathAction::AttachBlob: return "Load .hss blob";
    case PathAction::ImportClip: return "Import clip (.csv / .glb / .gltf)";
    case PathAction::SavePose: return "Save pose (.json)";
    case PathAction::LoadPose: return "Load pose (.json)";
    case PathAction::ExportClip: return "Export rig with clip (.glb / .gltf)";
    case PathAction::ExportClipOnly: return "Export clip (.glb / .gltf clip file, .csv Live Link Face)";
    case PathAction::Screenshot: return "Screenshot (.png)";
    default: return "";
  }
}

/// The extensions the browser lists for an action (empty: every file).
std::vector<std::string> filterOf(PathAction a) {
  switch (a) {
    case PathAction::OpenAny: return {".glb", ".gltf", ".obj", ".hss", ".csv", ".json"};
    case PathAction::OpenRig: return extensionsOf(FileKind::Rig);
    case PathAction::AttachBlob: return extensionsOf(FileKind::Blob);
    case PathAction::ImportClip: return extensionsOf(FileKind::Clip);
    case PathAction::SavePose:
    case PathAction::LoadPose: return extensionsOf(FileKind::Pose);
    case PathAction::ExportClip: return {".glb", ".gltf"};
    case PathAction::ExportClipOnly: return {".glb", ".gltf", ".csv"};
    case PathAction::Screenshot: return {".png"};
    default: return {};
  }
}

bool saves(PathAction a) {
  return a == PathAction::SavePose || a == PathAction::ExportClip || a == PathAction::ExportClipOnly ||
         a == PathAction::Screenshot;
}

bool runPathAction(AppContext& c, PathAction a, const std::string& path) {
  switch (a) {
    case PathAction::OpenAny: return actionOpenFile(c, path);
    case PathAction::OpenRig: return actionRequestOpenRig(c, path);
    case PathAction::AttachBlob: return actionAttachBlob(c, path);
    case PathAction::ImportClip: return actionImportClip(c, path);
    case PathAction::SavePose: return actionSavePose(c, path);
    case PathAction::LoadPose: return actionLoadPose(c, path);
    case PathAction::ExportClip: return actionExportClip(c, path);
    case PathAction::ExportClipOnly: return actionExportClipOnly(c, path);
    case PathAction::Screenshot: c.ui.screenshotPath = path; return true;
    default: return false;
  }
}

void setPath(AppContext& c, const std::string& p) {
  std::strncpy(c.ui.pathBuffer, p.c_str(), sizeof c.ui.pathBuffer - 1);
  c.ui.pathBuffer[sizeof c.ui.pathBuffer - 1] = '\0';
}

/// The browser's body: folder line, entries, recent files; a double-click opens a file or enters a folder.
/// Returns true when a file was chosen by double-click.
bool drawBrowser(AppContext& c, PathAction a) {
  const std::string dir = c.ui.browseDir.empty() ? fs::current_path().string() : c.ui.browseDir;
  ImGui::TextDisabled("%s", dir.c_str());
  if (ImGui::SmallButton("Up")) c.ui.browseDir = fs::path(dir).parent_path().string();
  tip("The folder above this one.");
  ImGui::SameLine();
  if (ImGui::SmallButton("Refresh")) c.ui.listing.refresh();
  tip("List the folder again (it is read when the browser opens and when the folder changes).");
  ImGui::SameLine();
  ImGui::TextDisabled("showing: ");
  for (const std::string& e : filterOf(a)) {
    ImGui::SameLine(0, 2);
    ImGui::TextDisabled("%s", e.c_str());
  }
  bool chosen = false;
  ImGui::BeginChild("entries", ImVec2(560, 220), true);
  for (const BrowserEntry& e : c.ui.listing.entries(dir, filterOf(a))) {
    const std::string label = e.folder ? e.name + "/" : e.name;
    const std::string full = (fs::path(dir) / e.name).string();
    if (ImGui::Selectable(label.c_str(), full == c.ui.pathBuffer, ImGuiSelectableFlags_AllowDoubleClick)) {
      const bool rigFolder = a == PathAction::OpenRig || a == PathAction::OpenAny;  // an OBJ folder is a rig
      const bool enterFolder = e.folder && (ImGui::IsMouseDoubleClicked(0) || !rigFolder);
      if (enterFolder) {
        c.ui.browseDir = full;
      } else {
        setPath(c, full);
        chosen = ImGui::IsMouseDoubleClicked(0);
      }
    }
  }
  if (!c.ui.listing.error().empty()) ImGui::TextWrapped("%s", c.ui.listing.error().c_str());
  ImGui::EndChild();
  if (!saves(a) && !c.ui.recent.files().empty()) {
    ImGui::TextUnformatted("Recent");
    ImGui::BeginChild("recent", ImVec2(560, 90), true);
    const std::vector<std::string> exts = filterOf(a);
    for (const std::string& f : c.ui.recent.files()) {
      std::error_code ec;
      const bool matches = fs::is_directory(f, ec) || std::find(exts.begin(), exts.end(), core::fileExtension(f)) != exts.end();
      if (!matches) continue;
      if (ImGui::Selectable(f.c_str(), f == c.ui.pathBuffer, ImGuiSelectableFlags_AllowDoubleClick)) {
        setPath(c, f);
        chosen = ImGui::IsMouseDoubleClicked(0);
      }
    }
    ImGui::EndChild();
  }
  return chosen;
}

}  // namespace

void drawPopups(AppContext& c) {
  // the file browser
  PathAction& open = c.ui.promptOpen;
  if (c.ui.pathAction != PathAction::None && open == PathAction::None) {
    open = c.ui.pathAction;
    if (open == PathAction::SavePose || open == PathAction::LoadPose) setPath(c, c.ui.lastPosePath);
    if (open == PathAction::ExportClipOnly && !c.session.clipPath().empty()) setPath(c, c.session.clipPath());
    c.ui.listing.refresh();  // the folder as it is now
    ImGui::OpenPopup("Path");
  }
  if (ImGui::BeginPopupModal("Path", nullptr, ImGuiWindowFlags_AlwaysAutoResize)) {
    ImGui::TextUnformatted(promptTitle(open));
    const bool picked = drawBrowser(c, open);
    ImGui::SetNextItemWidth(560);
    if (ImGui::IsWindowAppearing()) ImGui::SetKeyboardFocusHere();
    const bool enter = ImGui::InputText("##path", c.ui.pathBuffer, sizeof c.ui.pathBuffer,
                                        ImGuiInputTextFlags_EnterReturnsTrue);
    tip(saves(open) ? "The file to write (its extension picks the format)." : "The file to open; or pick it above.");
    const bool ok = ImGui::Button(saves(open) ? "Save" : "Open", ImVec2(100, 0)) || enter || picked;
    ImGui::SameLine();
    const bool cancel = ImGui::Button("Cancel", ImVec2(100, 0)) || escape(c);
    if (ok || cancel) {
      const std::string path = c.ui.pathBuffer;
      const PathAction a = open;
      open = PathAction::None;
      c.ui.pathAction = PathAction::None;
      ImGui::CloseCurrentPopup();
      if (ok && runPathAction(c, a, path) && a != PathAction::Screenshot) c.ui.recent.add(path);
      if (cancel) {
        c.ui.quitAfterSave = false;
        c.ui.openAfterAnswer.reset();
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
    if (ImGui::Button("OK", ImVec2(120, 0)) || ImGui::IsKeyPressed(ImGui::GetKeyIndex(ImGuiKey_Enter)) || escape(c)) {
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
    if (ImGui::Button("OK", ImVec2(120, 0)) || escape(c)) {
      c.ui.listLines.clear();
      ImGui::CloseCurrentPopup();
    }
    ImGui::EndPopup();
  }
  drawWorkDialogs(c);
  c.ui.closePopups = false;  // Esc is handled for this frame
  c.ui.openPopups = GImGui->OpenPopupStack.Size;
}

}  // namespace fplay::app
