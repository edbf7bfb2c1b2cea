// headless.cpp — EGL context + offscreen target, evaluate → VertexBuffers → MeshRenderer → PNG.
#include "app/faceplay/headless.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>

#include "app/faceplay/evaluator_device.h"
#include "render/egl_context.h"
#include "render/gl_renderer.h"
#include "render/offscreen_target.h"

namespace fplay::app {

render::OrbitCamera defaultCamera(const core::Rig& rig) {
  render::OrbitCamera cam;
  const Eigen::Vector3f lo = rig.n.colwise().minCoeff().transpose();
  const Eigen::Vector3f hi = rig.n.colwise().maxCoeff().transpose();
  cam.frame(lo, hi);
  return cam;
}

StageStats stageStats(std::vector<double> s) {
  StageStats r;
  if (s.empty()) return r;
  r.mean = std::accumulate(s.begin(), s.end(), 0.0) / double(s.size());
  std::nth_element(s.begin(), s.begin() + s.size() / 2, s.end());
  r.median = s[s.size() / 2];
  return r;
}

void applyStartupPose(const AppOptions& o, PlayerSession& session, std::ostream& err) {
  if (!o.posePath.empty()) {
    for (const auto& u : session.loadPose(o.posePath))
      err << "faceplay: warning: " << o.posePath << ": control \"" << u << "\" is not in the rig; ignored\n";
    return;
  }
  if (!o.clipPath.empty()) {
    const auto unmapped = session.importClip(o.clipPath);
    if (!unmapped.empty()) {
      err << "faceplay: warning: " << o.clipPath << ": " << unmapped.size() << " channel(s) drive no control:";
      for (const auto& u : unmapped) err << " " << u;
      err << "\n";
    }
  }
  if (const core::Clip* c = session.clip()) session.seek(o.time ? *o.time : 0.5 * (c->startTime() + c->endTime()));
}

int runHeadless(const AppOptions& o, std::ostream& out, std::ostream& err) {
  try {
    PlayerSession session;
    session.openRig(o.rigPath, o.hssPath, o.demoResolution);
    session.setRepresentation(core::parseRepresentation(o.representation));
    applyStartupPose(o, session, err);
    const core::Rig& rig = session.rig();

    render::EglContext gl;
    render::OffscreenTarget target(o.width, o.height);
    render::GlRenderer renderer;
    const std::unique_ptr<render::MeshBuffers> mesh = renderer.createMesh(rig.nVertices(), rig.triangles);
    const render::OrbitCamera camera = defaultCamera(rig);
    std::string note;
    const std::unique_ptr<FrameEvaluator> ev =
        makeFrameEvaluator(o.device, rig, session.representations(), session.representation(), &note);
    if (!note.empty()) err << "faceplay: warning: " << note << "\n";
    FrameEvaluator& evaluator = *ev;
    evaluator.setHeatmap(o.heatmap);
    render::DrawOptions draw;
    draw.wireframe = o.wireframe;
    if (o.heatmap) draw.scalars = render::ScalarColoring{};

    FrameTimings t;
    auto renderFrame = [&](const Eigen::VectorXf& x) {
      evaluator.evaluate(x, *mesh, t);
      if (o.heatmap) draw.scalars->max = std::max(evaluator.maxError(), 1e-6f);
      const auto t0 = std::chrono::steady_clock::now();
      target.bind();
      renderer.clear(o.width, o.height, draw.background);
      renderer.drawMesh(*mesh, camera, {0, 0, o.width, o.height}, draw);
      renderer.finish();
      t.draw = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    };
    renderFrame(session.controls());
    if (!o.outPath.empty()) {
      render::savePng(target.read(), o.outPath);
      if (o.heatmap)
        out << "heatmap: max |o - o_dense| = " << evaluator.maxError() << " mesh units (legend top)\n";
    }

    if (o.benchFrames > 0) {
      std::vector<double> s[8];
      const core::Clip* clip = session.clip();
      const auto wall0 = std::chrono::steady_clock::now();
      for (int f = 0; f < o.benchFrames; ++f) {
        if (clip) session.seek(clip->startTime() + std::fmod(f / 60.0, std::max(clip->duration(), 1e-9)));
        renderFrame(session.controls());
        const double v[8] = {t.weights, t.matvec, t.lbs, t.normals, t.upload, t.heatmap, t.draw, t.total()};
        for (int k = 0; k < 8; ++k) s[k].push_back(v[k]);
      }
      const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
      const char* names[8] = {"weights", "matvec", "lbs", "normals", "upload", "heatmap", "draw", "total"};
      char line[160];
      out << "faceplay bench: rig \"" << rig.name << "\"" << (rig.synthetic ? " (synthetic)" : "") << " V="
          << rig.nVertices() << " T=" << rig.nTargets() << " F=" << rig.nTriangles() << ", repr "
          << evaluator.representation() << " on " << evaluator.device() << " (--device " << o.device << "), " << o.width << "x" << o.height << ", "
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
