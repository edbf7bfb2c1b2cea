// rig_model_bench.cpp — timings of the rig-model pieces on the CPU: demo rig generation, Live Link CSV parsing and
// binding, and evaluateFrame's stages (f(x), dense M w, jaw LBS, normals) over the demo clip.
//   fplay_bench_rig_model_bench [--reps N] [--frames F] [--livelink DIR]
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <omp.h>

#include "core/demo_rig.h"
#include "core/dense_operator.h"
#include "core/clip_binding.h"
#include "core/livelink_csv.h"
#include "core/rig_eval.h"

using namespace fplay::core;
using Clock = std::chrono::steady_clock;

namespace {
double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0.0 : v[v.size() / 2];
}
template <class F>
double timeMs(F&& f) {
  const auto t0 = Clock::now();
  f();
  return std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app("FacePlay rig-model benchmark (demo rig, Live Link CSV, evaluateFrame stages)");
  int reps = 5, frames = 240;
  std::string livelink;
  app.add_option("--reps", reps, "repetitions of each one-shot measurement (median reported)")->check(CLI::PositiveNumber);
  app.add_option("--frames", frames, "frames of the demo clip evaluated")->check(CLI::PositiveNumber);
  app.add_option("--livelink", livelink, "folder of Live Link Face CSVs to parse")->check(CLI::ExistingDirectory);
  CLI11_PARSE(app, argc, argv);

  std::printf("threads (OpenMP): %d\n", omp_get_max_threads());
  Rig rig;
  for (int res : {0, 1}) {
    std::vector<double> t;
    for (int r = 0; r < reps; ++r) t.push_back(timeMs([&] { rig = makeDemoRig({res}); }));
    std::printf("makeDemoRig(resolution %d): V %d, T %d: median %.1f ms (min %.1f) over %d\n", res, rig.nVertices(),
                rig.nTargets(), median(t), *std::min_element(t.begin(), t.end()), reps);
  }

  if (!livelink.empty()) {
    for (const auto& e : std::filesystem::directory_iterator(livelink)) {
      if (e.path().extension() != ".csv") continue;
      std::vector<double> t;
      Clip clip;
      for (int r = 0; r < reps; ++r) t.push_back(timeMs([&] { clip = loadLiveLinkCsv(e.path().string()); }));
      ClipBinding b;
      const double tb = timeMs([&] { b = bindClip(clip, rig.rules); });
      std::printf("loadLiveLinkCsv %s: %d rows x %d channels: median %.2f ms; bindClip %.3f ms (%zu unmapped)\n",
                  e.path().filename().c_str(), clip.nKeys(), clip.nChannels(), median(t), tb, b.unmapped.size());
    }
  }

  const auto M = makeDenseOperator(rig.B);
  const Clip& clip = rig.clips[0];
  std::vector<double> w, mv, lbs, nrm, total;
  Frame frame;
  for (int f = 0; f < frames; ++f) {
    const double t = clip.startTime() + clip.duration() * f / std::max(1, frames - 1);
    const Eigen::VectorXf x = clip.sample(t);
    total.push_back(timeMs([&] { evaluateFrame(rig, *M, x, frame); }));
    const EvalTimings& et = frame.timings;
    w.push_back(et.weights);
    mv.push_back(et.matvec);
    lbs.push_back(et.lbs);
    nrm.push_back(et.normals);
  }
  std::printf("evaluateFrame, demo rig (V %d, T %d, dense %.1f MB), %d frames, median ms: weights %.4f, matvec %.3f, "
              "lbs %.3f, normals %.3f, total %.3f\n",
              rig.nVertices(), rig.nTargets(), M->storageBytes() / 1e6, frames, median(w), median(mv), median(lbs),
              median(nrm), median(total));
  return 0;
}
