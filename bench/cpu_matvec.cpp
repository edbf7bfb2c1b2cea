// cpu_matvec.cpp — CPU matvec speed of the representations against the fastest dense GEMV available (Eigen,
// OpenBLAS, FacePlay's dispatched kernels; 1 and 2 threads, best reported), each at 1 and 2 OpenMP threads and with
// the run-time team choice (core/thread_choice.h), without and with a competing busy process, plus each SIMD level
// the CPU supports (core/simd_level.h) at one thread. Issue 14 items 4 and 5 (docs/benchmarks.md, "CPU matvec").
//
// The busy process: the benchmark fork()s a child that spins on an integer (compute-bound, never sleeps, same
// nice value) for each "busy" measurement and kills it afterwards — one other runnable process on the machine's
// cores, like the player's renderer or UI thread. The slowdown of a representation is its busy time over its own
// best quiet time. Times: median of --reps products (every target weight non-zero), after 10 warm-up products.
// The HSS rows are at τ (default 1e-3, the tables' τ), default depth, KL reordering; vblock / vblock-fp16 are
// tuned to hss-banded's relative error (core/baseline_tuning.h), as the tables tune them.
//   fplay_bench_cpu_matvec [--ict DIR] [--synth paper.glb | --no-synth] [--tau 1e-3] [--reps 101] [--busy-reps 41]
#include <CLI/CLI.hpp>
#include <omp.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <vector>

#include "bench/bench_inputs.h"
#include "core/baseline_tuning.h"
#include "core/dense_operator.h"
#include "core/hss_build.h"
#include "core/hss_flat.h"
#include "core/hss_operator.h"
#include "core/report.h"
#include "core/simd_level.h"
#include "core/stopwatch.h"
#include "core/thread_choice.h"

using namespace fplay;

namespace {

/// One other runnable, compute-bound process for the lifetime of this object.
class BusyProcess {
 public:
  BusyProcess() : pid_(fork()) {
    if (pid_ == 0) {
      volatile unsigned long spin = 0;
      for (;;) spin = spin + 1;  // until SIGKILL
    }
    usleep(50000);  // let the scheduler place it
  }
  ~BusyProcess() {
    if (pid_ > 0) {
      kill(pid_, SIGKILL);
      waitpid(pid_, nullptr, 0);
    }
  }
  BusyProcess(const BusyProcess&) = delete;
  BusyProcess& operator=(const BusyProcess&) = delete;

 private:
  pid_t pid_;
};

enum class Team { One, Two, Adaptive };

/// Median ms of `reps` products of op with team size 1, 2, or the run-time choice (a fresh ThreadChoice).
double medianMs(const std::shared_ptr<const core::BlendshapeOperator>& op, Team team, const std::vector<float>& w,
                std::vector<float>& d, int reps) {
  std::shared_ptr<const core::BlendshapeOperator> M = op;
  if (team == Team::Adaptive) M = core::makeThreadAdaptive(op, 2);
  core::ScopedOmpThreads scope(team == Team::One ? 1 : 2);
  for (int i = 0; i < 10; ++i) M->apply(w.data(), d.data());
  std::vector<double> t(static_cast<std::size_t>(reps));
  for (double& ti : t) {
    core::Stopwatch sw;
    M->apply(w.data(), d.data());
    ti = sw.ms();
  }
  std::nth_element(t.begin(), t.begin() + reps / 2, t.end());
  return t[static_cast<std::size_t>(reps / 2)];
}

struct Row {
  std::string name;
  std::shared_ptr<const core::BlendshapeOperator> op;
  double relError = 0;
  double quiet[3] = {0, 0, 0}, busy[3] = {0, 0, 0};  // Team::One, Two, Adaptive
};

double relativeError(const core::Rig& rig, const core::BlendshapeOperator& M) {
  core::ErrorOptions eo;
  eo.randomPoses = 0;
  return core::compareToDense(rig, M, eo).relativeError;
}

void run(const char* label, const core::Rig& rig, float tau, int reps, int busyReps, bool tune) {
  std::printf("\n## %s: B %lld x %lld, dense %.2f MB\n", label, static_cast<long long>(rig.B.rows()),
              static_cast<long long>(rig.B.cols()), 4e-6 * static_cast<double>(rig.B.size()));
  std::fflush(stdout);
  auto B = std::make_shared<const Eigen::MatrixXf>(rig.B);
  std::vector<Row> rows;
  for (const core::DenseGemv g : core::availableDenseGemvs())
    rows.push_back({std::string("dense (") + core::enumName(core::kDenseGemvNames, g) + ")",
                    core::makeDenseOperator(B, g)});
  const std::size_t nDense = rows.size();
  core::HssOptions o;
  o.tau = tau;
  core::Stopwatch sw;
  const core::HssMatrix H = core::buildHss(rig.B, o);
  o.banded = core::BandedMode::All;
  const core::HssMatrix Hb = core::buildHss(rig.B, o);
  const auto flat = std::make_shared<const core::HssFlat>(core::flattenHss(H));
  std::printf("built hss (%d levels), hss-banded (%d levels), hss-flat (F %d x %d) in %.1f s\n", H.nLevels() - 1,
              Hb.nLevels() - 1, flat->fRows, flat->nCols, sw.seconds());
  rows.push_back({"hss", core::makeHssOperator(H)});
  rows.push_back({"hss-flat", core::makeHssFlatOperator(flat)});
  rows.push_back({"hss-banded", core::makeHssOperator(Hb)});
  for (std::size_t i = nDense; i < rows.size(); ++i) rows[i].relError = relativeError(rig, *rows[i].op);
  if (tune) {
    const double target = rows.back().relError;
    for (const core::Representation r : {core::Representation::VBlock, core::Representation::VBlockFp16}) {
      core::TunedBaseline t = core::tuneToRelativeError(r, rig, target);
      Row row{std::string(core::representationName(r)) + " @hss-banded" + (t.met ? "" : "*"), std::move(t.op)};
      row.relError = t.relativeError;
      rows.push_back(std::move(row));
    }
  }
  std::vector<float> w(static_cast<std::size_t>(rig.nTargets())), d(static_cast<std::size_t>(rig.B.rows()));
  for (int j = 0; j < rig.nTargets(); ++j) w[j] = 0.1f + 0.8f * float((j * 37) % 101) / 100.0f;

  std::printf("SIMD level %s; OMP_WAIT_POLICY=%s\n", core::enumName(core::kSimdLevelNames, core::simdLevel()),
              std::getenv("OMP_WAIT_POLICY") ? std::getenv("OMP_WAIT_POLICY") : "(unset: libgomp default)");
  std::printf("| representation | MB | %% of dense | rel. error | 1 thr | 2 thr | choice | busy 1 thr | busy 2 thr | "
              "busy choice | slowdown 2 thr | slowdown choice |\n|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  const double denseMB = 4e-6 * static_cast<double>(rig.B.size());
  for (Row& r : rows) {
    for (int t = 0; t < 3; ++t) r.quiet[t] = medianMs(r.op, static_cast<Team>(t), w, d, reps);
    {
      BusyProcess busy;
      for (int t = 0; t < 3; ++t) r.busy[t] = medianMs(r.op, static_cast<Team>(t), w, d, busyReps);
    }
    const double bestQuiet = std::min({r.quiet[0], r.quiet[1], r.quiet[2]});
    std::printf("| %s | %.2f | %.1f%% | %.3g | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | %.2fx | %.2fx |\n",
                r.name.c_str(), 1e-6 * static_cast<double>(r.op->storageBytes()),
                100.0 * 1e-6 * static_cast<double>(r.op->storageBytes()) / denseMB, r.relError, r.quiet[0],
                r.quiet[1], r.quiet[2], r.busy[0], r.busy[1], r.busy[2], r.busy[1] / bestQuiet,
                r.busy[2] / bestQuiet);
    std::fflush(stdout);
  }
  double best1 = 1e300, best2 = 1e300;
  std::string best1Name, best2Name;
  for (std::size_t i = 0; i < nDense; ++i) {
    if (rows[i].quiet[0] < best1) best1 = rows[i].quiet[0], best1Name = rows[i].name;
    if (rows[i].quiet[1] < best2) best2 = rows[i].quiet[1], best2Name = rows[i].name;
  }
  std::printf("best dense GEMV: 1 thread %s %.3f ms, 2 threads %s %.3f ms\n", best1Name.c_str(), best1,
              best2Name.c_str(), best2);
  for (std::size_t i = nDense; i < rows.size(); ++i)
    std::printf("  %-24s speedup vs best dense: 1 thread %.2fx, 2 threads %.2fx; busy slowdown with the choice "
                "%.2fx [%s <= 2x]\n",
                rows[i].name.c_str(), best1 / rows[i].quiet[0], best2 / rows[i].quiet[1],
                rows[i].busy[2] / std::min({rows[i].quiet[0], rows[i].quiet[1], rows[i].quiet[2]}),
                rows[i].busy[2] / std::min({rows[i].quiet[0], rows[i].quiet[1], rows[i].quiet[2]}) <= 2 ? "PASS"
                                                                                                         : "FAIL");

  // SIMD levels, one thread, quiet: the dispatched kernels against the portable (SSE2) build
  std::printf("SIMD levels (1 thread, quiet, ms):");
  const core::SimdLevel active = core::simdLevel();
  for (const core::SimdLevel level : core::supportedSimdLevels()) {
    core::setSimdLevel(level);
    std::printf(" | %s:", core::enumName(core::kSimdLevelNames, level));
    for (const Row& r : rows)
      if (r.name == "dense (kernels)" || r.name == "hss" || r.name == "hss-flat" || r.name == "hss-banded" ||
          r.name.rfind("vblock-fp16", 0) == 0)
        std::printf(" %s %.3f", r.name.c_str(), medianMs(r.op, Team::One, w, d, reps));
  }
  core::setSimdLevel(active);
  std::printf("\n");
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("CPU matvec: representations vs the best dense GEMV, 1/2 threads, run-time choice, busy process");
  bench::RigInputs in;
  int reps = 101, busyReps = 41;
  bool noTune = false;
  bench::addRigOptions(app, in);
  const std::string &ict = in.ict, &synth = in.synth;
  const float& tau = in.tau;
  const bool& noSynth = in.noSynth;
  app.add_option("--reps", reps, "timed products per quiet measurement (median)")->check(CLI::PositiveNumber);
  app.add_option("--busy-reps", busyReps, "timed products per busy measurement (median)")->check(CLI::PositiveNumber);
  app.add_flag("--no-tune", noTune, "leave out vblock / vblock-fp16 tuned to hss-banded's error");
  CLI11_PARSE(app, argc, argv);
  try {
    std::printf("cpu_matvec: %d OpenMP threads max, SIMD levels:", omp_get_max_threads());
    for (const core::SimdLevel l : core::supportedSimdLevels())
      std::printf(" %s", core::enumName(core::kSimdLevelNames, l));
    std::printf("\n");
    const core::Rig ictRig = core::loadRig(ict);
    run("ICT-FaceKit", ictRig, tau, reps, busyReps, !noTune);
    if (!noSynth)
      run("paper-scale SYNTHETIC rig", bench::loadOrMakeSynthRig(synth, ictRig), tau, reps, busyReps, !noTune);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cpu_matvec: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
