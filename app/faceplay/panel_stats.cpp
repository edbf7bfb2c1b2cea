// panel_stats.cpp — fps, frame-time split (weights, matvec, LBS, normals, upload, heatmap, draw, ImGui, swap/wait,
// events: they add up to the frame time), memory of the
// current representation against dense, representation/device switch, dropped frames, display toggles (wireframe
// and the mesh's quantities).
#include <imgui.h>

#include <algorithm>
#include <cstdio>

#include "app/faceplay/app_context.h"

namespace fplay::app {

namespace {
std::string bytesText(std::size_t b) {
  char buf[64];
  if (b >= (1u << 20))
    std::snprintf(buf, sizeof buf, "%.2f MiB", b / 1048576.0);
  else
    std::snprintf(buf, sizeof buf, "%.1f KiB", b / 1024.0);
  return buf;
}
}  // namespace

void drawStatsPanel(AppContext& c) {
  const ImGuiViewport* vp = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(ImVec2(vp->Pos.x + vp->Size.x - kRightColumnWidth - 6, layoutTop()), ImGuiCond_FirstUseEver);
  ImGui::SetNextWindowSize(ImVec2(kRightColumnWidth, 350), ImGuiCond_FirstUseEver);
  if (!ImGui::Begin("Stats")) {
    ImGui::End();
    return;
  }
  const core::Rig& rig = c.session.rig();
  const StatsState& st = c.ui.stats;
  ImGui::Text("%s%s  V=%d T=%d", rig.name.c_str(), rig.synthetic ? " (synthetic)" : "", rig.nVertices(), rig.nTargets());
  ImGui::Text("%.1f fps  (%.2f ms / frame)", st.fps, st.frameMs);
  const FrameTimings& a = st.avg;
  const std::pair<const char*, double> stages[] = {{"weights", a.weights}, {"matvec", a.matvec}, {"LBS", a.lbs},
                                                   {"normals", a.normals}, {"upload", a.upload},
                                                   {"heatmap", a.heatmap}, {"draw", a.draw},
                                                   {"ImGui", a.imgui}, {"swap/wait", a.swap},
                                                   {"events", a.events}};
  const char* help[] = {"f(x): control values to target weights", "B w: the blendshape sum (the representation)",
                        "jaw skinning", "vertex normals", "copying the frame into the GPU buffers",
                        "the dense reference and the distances (heatmap on)", "drawing the face",
                        "building and drawing these panels", "buffer swap: waiting for the display or the GL driver",
                        "input, script, dropped files, playback, build poll, screenshots, crash journal"};
  const double total = std::max(a.frame(), 1e-9);
  int i = 0;
  for (const auto& [name, ms] : stages) {
    char label[64];
    std::snprintf(label, sizeof label, "%-9s %7.3f ms", name, ms);
    ImGui::ProgressBar(float(ms / total), ImVec2(110, 0), "");
    ImGui::SameLine();
    ImGui::TextUnformatted(label);
    tip(help[i++]);
  }
  ImGui::TextDisabled("sum %.2f ms of %.2f ms measured", a.frame(), st.frameMs);
  tip("The stages add up to the time between frames (the rest is timer resolution).");
  const Playback& p = c.session.playback();
  if (p.framesDropped() > 0)
  {
    ImGui::PushStyleColor(ImGuiCol_Text, ImVec4(1, 0.5f, 0.3f, 1));
    ImGui::TextWrapped("dropped %lld of %lld frames at %.0f Hz: evaluation can't keep up", p.framesDropped(),
                       p.framesDropped() + p.framesShown(), p.targetFps);
    ImGui::PopStyleColor();
  }
  else
    ImGui::TextDisabled("no dropped frames");

  ImGui::Separator();
  auto& reps = c.session.representations();
  const core::Representation cur = c.session.representation();
  ImGui::SetNextItemWidth(140);
  if (ImGui::BeginCombo("representation", core::representationName(cur))) {
    for (const core::RepresentationTraits& t : core::kRepresentations) {
      if (ImGui::Selectable(t.name, t.id == cur)) actionChooseRepresentation(c, t.id);
      tip(t.description);
    }
    ImGui::EndCombo();
  }
  tip("How the blendshapes are stored and evaluated (dense is the reference; hss-banded is the compressed one).");
  const std::size_t denseBytes = reps.dense().storageBytes();
  const std::size_t curBytes = reps.get(cur).storageBytes();
  ImGui::Text("memory %s vs dense %s (%.1f%%)", bytesText(curBytes).c_str(), bytesText(denseBytes).c_str(),
              100.0 * double(curBytes) / double(std::max<std::size_t>(denseBytes, 1)));
  if (c.evaluator) ImGui::TextWrapped("device: %s", c.evaluator->device().c_str());
  const std::string origin = reps.origin(cur);
  if (!origin.empty()) ImGui::TextDisabled("%s", origin.c_str());
  if (const core::RepresentationChoice* ch = reps.autoChoice()) {  // --repr auto: what it chose at startup and why
    ImGui::TextWrapped("auto: %s", ch->reason.c_str());
    std::string lines;
    for (const std::string& l : core::choiceLines(*ch, double(denseBytes), reps.autoLengthScale(), reps.autoUnitName()))
      lines += l + "\n";
    tip(lines.c_str());
  }

  ImGui::Separator();
  ImGui::Checkbox("wireframe (W)", &c.ui.draw.wireframe);
  tip("Draw the mesh's edges over the surface.");
  for (std::size_t i = 0; i < c.quantities.size(); ++i) {  // "heatmap (H)"
    MeshQuantity& q = c.quantities[i];
    char label[64];
    std::snprintf(label, sizeof label, q.shortcut() ? "%s (%c)" : "%s", q.key(), q.shortcut());
    bool shown = q.shown();
    ImGui::SameLine();
    if (ImGui::Checkbox(label, &shown)) c.quantities.show(q, shown);
    tip(q.title());
  }
  ImGui::End();
}

}  // namespace fplay::app
