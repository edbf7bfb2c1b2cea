// hss_flat.cpp — the flat (two-step) HSS form (core/hss_flat.h) against the nested sweeps and dense B on the
// CPU: storage, build time, error against dense B, and matvec time at 1 and 2 OpenMP threads, on ICT-FaceKit and
// on the paper-scale SYNTHETIC rig.
//   fplay_bench_hss_flat [--ict DIR] [--synth paper.glb] [--tau 1e-3] [--reps 200]
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <omp.h>
#include <vector>

#include "bench/bench_inputs.h"
#include "core/dense_operator.h"
#include "core/hss_build.h"
#include "core/hss_flat.h"
#include "core/hss_operator.h"
#include "core/stopwatch.h"

using namespace fplay;

namespace {

double medianMs(const core::BlendshapeOperator& M, const std::vector<float>& w, std::vector<float>& d, int reps,
                int threads) {
  omp_set_num_threads(threads);
  for (int i = 0; i < 10; ++i) M.apply(w.data(), d.data());
  std::vector<double> t(reps);
  for (int i = 0; i < reps; ++i) {
    core::Stopwatch sw;
    M.apply(w.data(), d.data());
    t[i] = sw.ms();
  }
  std::nth_element(t.begin(), t.begin() + reps / 2, t.end());
  return t[reps / 2];
}

double relErr(const std::vector<float>& a, const std::vector<float>& b) {
  double num = 0, den = 0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    num += (double(a[i]) - b[i]) * (double(a[i]) - b[i]);
    den += double(b[i]) * b[i];
  }
  return std::sqrt(num / std::max(den, 1e-300));
}

void run(const char* label, const core::Rig& rig, float tau, int reps) {
  std::printf("\n## %s: %d x %d\n", label, 3 * rig.nVertices(), rig.nTargets());
  const auto dense = core::makeDenseOperator(rig.B);
  core::HssOptions o;
  o.tau = tau;
  core::Stopwatch sw;
  const core::HssMatrix H = core::buildHss(rig.B, o);
  const double buildS = sw.seconds();
  sw.restart();
  auto Hf = std::make_shared<core::HssFlat>(core::flattenHss(H));
  const double flatS = sw.seconds();
  const auto nested = core::makeHssOperator(H);
  const auto flat = core::makeHssFlatOperator(Hf);
  std::vector<float> w(rig.nTargets()), dRef(3 * rig.nVertices()), d(dRef.size());
  for (int j = 0; j < rig.nTargets(); ++j) w[j] = 0.1f + 0.8f * float((j * 37) % 101) / 100.0f;
  dense->apply(w.data(), dRef.data());
  const double denseMB = dense->storageBytes() / 1e6;
  std::printf("HSS build %.2f s (%d levels), flatten %.2f s; F is %d x %d\n", buildS, H.nLevels() - 1, flatS,
              Hf->fRows, Hf->nCols);
  std::printf("| form | MB | %% of dense | rel. error vs dense | ms 1 thread | ms 2 threads |\n|---|---|---|---|---|---|\n");
  for (const core::BlendshapeOperator* M : {dense.get(), nested.get(), flat.get()}) {
    M->apply(w.data(), d.data());
    const double e = relErr(d, dRef);
    const double t1 = medianMs(*M, w, d, reps, 1), t2 = medianMs(*M, w, d, reps, 2);
    std::printf("| %s | %.2f | %.1f%% | %.3g | %.3f | %.3f |\n", M->name().c_str(), M->storageBytes() / 1e6,
                100.0 * M->storageBytes() / 1e6 / denseMB, e, t1, t2);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("flat HSS form vs nested sweeps vs dense, CPU");
  bench::RigInputs in;
  int reps = 200;
  bench::addRigOptions(app, in);
  const std::string &ict = in.ict, &synth = in.synth;
  const float& tau = in.tau;
  const bool& skipSynth = in.noSynth;
  app.add_option("--reps", reps, "timed products per form");
  CLI11_PARSE(app, argc, argv);
  const core::Rig ictRig = core::loadRig(ict);
  run("ICT-FaceKit", ictRig, tau, reps);
  if (!skipSynth) run("paper-scale SYNTHETIC rig", bench::loadOrMakeSynthRig(synth, ictRig), tau, reps);
  return 0;
}
