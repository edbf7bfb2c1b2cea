// headless.cpp — EGL context + offscreen target, evaluate → mesh buffers → GlRenderer → PNG; --bench-frames.
#include "app/faceplay/headless.h"

#include <cstdlib>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "app/faceplay/error_heatmap.h"
#include "app/faceplay/evaluator_device.h"
#include "app/faceplay/player_session.h"
#include "app/faceplay/scene_view.h"
#include "app/faceplay/view_framing.h"
#include "core/stopwatch.h"
#include "render/egl_context.h"
#include "render/gl_renderer.h"
#include "render/heatmap_legend.h"
#include "render/offscreen_target.h"

namespace fplay::app {

StageStats stageStats(std::vector<double> s) {
  StageStats r;
  if (s.empty()) return r;
  r.mean = std::accumulate(s.begin(), s.end(), 0.0) / double(s.size());
  std::nth_element(s.begin(), s.begin() + s.size() / 2, s.end());
  r.median = s[s.size() / 2];
  return r;
}

void configureHeatmap(ErrorHeatmap& heat, const AppOptions& o) {
  heat.meshUnitOption = o.meshUnit;
  heat.autoRange = o.heatmapRange == "auto";
  if (!o.heatmapRange.empty() && !heat.autoRange) heat.fixedTop = std::strtof(o.heatmapRange.c_str(), nullptr);  // readout unit; validated by parseAppOptions
}

int runHeadless(const AppOptions& o, std::ostream& out, std::ostream& err) {
  try {
    PlayerSession session;
    startSession(session, o, err);
    const core::Rig& rig = session.rig();
    if (const core::RepresentationChoice* ch = session.representations().autoChoice()) {
      const RepresentationSet& reps = session.representations();
      out << "faceplay: --repr auto: " << ch->reason << "\n";
      for (const std::string& line : core::choiceLines(*ch, static_cast<double>(reps.dense().storageBytes()),
                                                       reps.autoLengthScale(), reps.autoUnitName()))
        out << "  " << line << "\n";
    }

    render::EglContext gl;
    render::OffscreenTarget target(o.width, o.height);
    render::GlRenderer renderer;
    const std::unique_ptr<render::MeshBuffers> mesh = renderer.createMesh(rig.nVertices(), rig.triangles);
    render::applyRigSurface(*mesh, rig);
    render::OrbitCamera camera;
    applyView(camera, o.camera.empty() ? CameraView{} : parseCameraView(o.camera), viewBounds(session, o.frameAll));
    MeshQuantities quantities;
    auto& heat = dynamic_cast<ErrorHeatmap&>(*quantities.find("heatmap"));
    configureHeatmap(heat, o);
    quantities.setRig(rig);
    quantities.show(heat, o.heatmap);
    std::string note;
    const std::unique_ptr<FrameEvaluator> ev =
        makeFrameEvaluator(o.device, rig, session.representations(), session.representation(), &note);
    if (!note.empty()) err << "faceplay: warning: " << note << "\n";
    FrameEvaluator& evaluator = *ev;
    render::DrawOptions base;
    base.wireframe = o.wireframe;

    FrameTimings t;
    auto renderFrame = [&](const Eigen::VectorXf& x) {
      evaluateInto(evaluator, x, *mesh, quantities, t, session.skinPose());
      const core::Stopwatch sw;
      target.bind();
      renderer.clear(o.width, o.height, base.background);
      renderer.drawMesh(*mesh, camera, {0, 0, o.width, o.height}, sceneDrawOptions(base, quantities));
      renderer.finish();
      t.draw = sw.ms();
    };
    renderFrame(session.controls());
    if (!o.outPath.empty()) {
      render::Image img = target.read();
      const std::string title = ErrorHeatmap::legendTitle(evaluator.representation());
      if (o.heatmap && !o.noLegend) render::drawHeatmapLegend(img, heat.toReadout(heat.max), heat.unit().name, title);
      render::savePng(img, o.outPath);
      if (o.heatmap)
        out << "heatmap: max |o - o_dense| = " << evaluator.maxError() << " mesh units = "
            << heat.toReadout(evaluator.maxError()) << " " << heat.unit().name << "; colour scale 0.."
            << heat.toReadout(heat.max) << " " << heat.unit().name << (heat.autoRange ? " (auto range)" : " (fixed)")
            << " [" << heat.unit().source << "]\n";
    }

    if (o.benchFrames > 0) {
      std::vector<double> s[8];
      const core::Clip* clip = session.clip();
      const core::Stopwatch wallClock;
      for (int f = 0; f < o.benchFrames; ++f) {
        if (clip) session.seek(clip->startTime() + std::fmod(f / 60.0, std::max(clip->duration(), 1e-9)));
        renderFrame(session.controls());
        const double v[8] = {t.weights, t.matvec, t.lbs, t.normals, t.upload, t.heatmap, t.draw, t.total()};
        for (int k = 0; k < 8; ++k) s[k].push_back(v[k]);
      }
      const double wall = wallClock.seconds();
      const char* names[8] = {"weights", "matvec", "lbs", "normals", "upload", "heatmap", "draw", "total"};
      char line[160];
      out << "faceplay bench: rig \"" << rig.name << "\"" << (rig.synthetic ? " (synthetic)" : "") << " V="
          << rig.nVertices() << " T=" << rig.nTargets() << " F=" << rig.nTriangles() << ", repr "
          << evaluator.representation() << (session.representations().autoChoice() ? " (--repr auto)" : "")
          << " on " << evaluator.device() << " (--device " << o.device << "), " << o.width << "x" << o.height << ", "
          << o.benchFrames << " frames" << (clip ? " of clip \"" + clip->name + "\"" : std::string(" (rest pose)"))
          << ", GL " << gl.rendererString() << " (" << gl.mode() << ")\n";
      std::snprintf(line, sizeof line, "%-8s %10s %10s\n", "stage", "median_ms", "mean_ms");
      out << line;
      for (int k = 0; k < 8; ++k) {
        const StageStats st = stageStats(s[k]);
        std::snprintf(line, sizeof line, "%-8s %10.3f %10.3f\n", names[k], st.median, st.mean);
        out << line;
      }
      std::snprintf(line, sizeof line, "fps: %.1f (1000 / mean total), %.1f wall (%d frames in %.3f s)\n",
                    1000.0 / std::max(stageStats(s[7]).mean, 1e-9), o.benchFrames / wall, o.benchFrames, wall);
      out << line;
    }
    return 0;
  } catch (const std::exception& e) {
    err << "faceplay: error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace fplay::app
