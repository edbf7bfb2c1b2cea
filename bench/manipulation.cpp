// manipulation.cpp — fplay_bench_manipulation: solve time per drag event of direct manipulation (core/manipulation.h)
// on one core, for ICT-FaceKit (57 targets, jaw fitted as `facepack import` does) and for the paper-scale synthetic
// rig grown to >= 100 primaries, with and without pins and symmetry.
//
// Per rig and configuration: `--handles` seeded face vertices (vertices some non-jaw primary moves by >= 5% of the
// largest such displacement), each clicked at a seeded random pose (controls uniform in [0, 0.3]) and dragged over
// `--events` motion events along a seeded direction in steps of 1% of the handle's range of motion (c_max), 20 out
// and 20 back; pins: 2 seeded face vertices pinned at the click pose; symmetry: options.symmetry; t = influence;
// "paper's BOBYQA": no predictor, no preconditioning. Defaults otherwise (manipulation.h). Reported per event:
// median / p95 / max wall time and thread CPU time (the machine is shared: CPU time is the solver's own cost),
// BOBYQA evaluations (its iterations) and predictor evaluations, free variables n, the handle's distance to its
// goal over c_max, the click time, and from a second, profiled pass the split of the time between f(x), the B̄
// products (with the jaw skinning and residuals), the predictor's and BOBYQA's own algebra, and setup.
//
//   OMP_NUM_THREADS=1 fplay_bench_manipulation [--ict DIR] [--synth RIG.glb] [--rigs ict,synth] [--handles 12]
//                                              [--events 40] [--primaries 104] [--paper-solver true] [--slow MS]
#include <CLI/CLI.hpp>
#include <Eigen/Eigenvalues>
#include <omp.h>
#include <ctime>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "bench_inputs.h"
#include "core/dense_operator.h"
#include "core/jaw_fit.h"
#include "core/manipulation.h"
#include "core/stopwatch.h"

using namespace fplay;
using namespace fplay::core;

namespace {

double threadCpuMs() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t i = std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(p * v.size())) - (p > 0 ? 1 : 0));
  return v[i];
}

/// Median, 95th percentile and maximum of a sample.
struct Spread {
  double median = 0, p95 = 0, max = 0;
};
Spread spread(const std::vector<double>& v) { return {percentile(v, 0.5), percentile(v, 0.95), percentile(v, 1.0)}; }

/// Grows `rig` to >= `primaries` primaries: each new target is an existing primary's shape restricted to one side
/// of its support (a smooth window across its principal axis), the "inner / outer" splits artists sculpt. New
/// controls and Primary rules are appended; existing indices are unchanged. Marked synthetic.
void addRegionalPrimaries(Rig& rig, int primaries) {
  std::vector<int> prim;
  for (int j = 0; j < rig.nTargets(); ++j)
    if (rig.rules.targets[static_cast<std::size_t>(j)].kind == TargetKind::Primary) prim.push_back(j);
  const int V = rig.nVertices();
  std::vector<Eigen::VectorXf> cols;
  std::vector<std::string> names;
  for (std::size_t k = 0; static_cast<int>(prim.size() + cols.size()) < primaries && k < prim.size(); ++k) {
    const int j = prim[k];
    Eigen::VectorXd a(V);
    for (int v = 0; v < V; ++v) a[v] = rig.B.block<3, 1>(3 * v, j).norm();
    if (a.sum() <= 0) continue;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (int v = 0; v < V; ++v) c += a[v] * rig.n.row(v).transpose().cast<double>();
    c /= a.sum();
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    for (int v = 0; v < V; ++v) {
      const Eigen::Vector3d d = rig.n.row(v).transpose().cast<double>() - c;
      cov += a[v] * d * d.transpose();
    }
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> eig(cov / a.sum());
    const Eigen::Vector3d e = eig.eigenvectors().col(2);
    const double sigma = std::sqrt(std::max(eig.eigenvalues()[2], 1e-12));
    Eigen::VectorXf col = rig.B.col(j);
    for (int v = 0; v < V; ++v) {
      const double s = std::clamp(((rig.n.row(v).transpose().cast<double>() - c).dot(e) / sigma + 0.5), 0.0, 1.0);
      col.segment<3>(3 * v) *= static_cast<float>(s * s * (3 - 2 * s));
    }
    cols.push_back(col);
    names.push_back(rig.targetNames[static_cast<std::size_t>(j)] + "Part");
  }
  const Eigen::Index T0 = rig.B.cols();
  rig.B.conservativeResize(Eigen::NoChange, T0 + static_cast<Eigen::Index>(cols.size()));
  for (std::size_t k = 0; k < cols.size(); ++k) {
    rig.B.col(T0 + static_cast<Eigen::Index>(k)) = cols[k];
    rig.targetNames.push_back(names[k]);
    rig.rules.controls.push_back(names[k]);
    TargetRule r;
    r.kind = TargetKind::Primary;
    r.control = rig.nControls() - 1;
    rig.rules.targets.push_back(r);
  }
  rig.synthetic = true;
  rig.validate("bench synthetic rig");
}

struct Config {
  std::string name;
  bool pins = false, symmetry = false;
  double influence = 1.0;
  bool paperSolver = false;  ///< plain BOBYQA on x: no predictor, no preconditioning
};

struct Row {
  std::string rig, config;
  int handles = 0, events = 0;
  Spread wall, cpu, evals, preds, n;  ///< ms, ms, BOBYQA evaluations, predictor evaluations, free variables
  double fxShare = 0, productShare = 0, predictorShare = 0, optimizerShare = 0, setupShare = 0;
  Spread residual;  ///< handle-to-goal distance / c_max
  Spread click;     ///< ms of click(): vertexRows, importance, S(t), the problem
  Spread reclick;   ///< ms of click() on the same handle at the drag's last pose (the player's re-click on release)
};

std::vector<int> pickHandles(const Rig& rig, int count, unsigned seed) {
  // Face vertices: the largest non-jaw primary block norm at v is >= 5% of the largest over the mesh.
  std::vector<char> jaw(static_cast<std::size_t>(rig.nControls()), 0);
  for (int c : {rig.jaw.openControl, rig.jaw.leftControl, rig.jaw.rightControl, rig.jaw.forwardControl})
    if (rig.jaw.present && c >= 0) jaw[static_cast<std::size_t>(c)] = 1;
  const int V = rig.nVertices();
  std::vector<double> m(static_cast<std::size_t>(V), 0.0);
  for (int j = 0; j < rig.nTargets(); ++j) {
    const TargetRule& r = rig.rules.targets[static_cast<std::size_t>(j)];
    if (r.kind != TargetKind::Primary || jaw[static_cast<std::size_t>(r.control)]) continue;
    for (int v = 0; v < V; ++v)
      m[static_cast<std::size_t>(v)] = std::max<double>(m[static_cast<std::size_t>(v)], rig.B.block<3, 1>(3 * v, j).norm());
  }
  const double top = *std::max_element(m.begin(), m.end());
  std::vector<int> face;
  for (int v = 0; v < V; ++v)
    if (m[static_cast<std::size_t>(v)] >= 0.05 * top) face.push_back(v);
  std::mt19937 rng(seed);
  std::shuffle(face.begin(), face.end(), rng);
  face.resize(std::min<std::size_t>(face.size(), static_cast<std::size_t>(count)));
  return face;
}

struct Tuning {
  double xtol = 0.0;
  int maxEvals = 0;
  int gnSteps = -1;
};

Row run(const std::string& rigName, const Rig& rig, const BlendshapeOperator& M, const Config& cf, int nHandles,
        int nEvents, bool profile, double slowMs, const Tuning& tune) {
  ManipulationOptions o;
  if (tune.xtol > 0) o.xTolerance = tune.xtol;
  if (tune.maxEvals > 0) o.maxEvaluations = tune.maxEvals;
  if (tune.gnSteps >= 0) o.predictorSteps = tune.gnSteps;
  if (cf.paperSolver) {
    o.predictorSteps = 0;
    o.precondition = false;
  }
  o.symmetry = cf.symmetry;
  o.influence = cf.influence;
  o.profile = profile;
  Manipulator man(rig, M, o);
  if (cf.symmetry) man.symmetry();  // found once per rig, not timed per event
  const std::vector<int> handles = pickHandles(rig, nHandles, 17);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 0.3), s(-1.0, 1.0);
  std::vector<double> wall, cpu, evals, preds, nvar, fx, prod, pred, optm, setup, resid, click, reclick;
  for (int h : handles) {
    Eigen::VectorXd x0(rig.nControls());
    for (Eigen::Index c = 0; c < x0.size(); ++c) x0[c] = u(rng);
    man.clearPins();
    if (cf.pins)
      for (int p : pickHandles(rig, 2, static_cast<unsigned>(h) + 1))
        if (p != h) man.addPin(p, x0);
    Stopwatch cw;
    man.click(h, x0);
    click.push_back(cw.ms());
    const double range = std::max(man.importance().maxCoeff(), 1e-9);
    Eigen::VectorXd last = x0;
    const Eigen::Vector3d dir = Eigen::Vector3d(s(rng), s(rng), 0.3 * s(rng)).normalized();
    for (int k = 1; k <= nEvents; ++k) {
      const int phase = k % 40;  // out 20 steps of 1% of c_max, back 20
      const double along = 0.01 * range * (phase <= 20 ? phase : 40 - phase);
      const double c0 = threadCpuMs();
      Stopwatch sw;
      const SolveResult r = man.drag(man.clickPosition() + along * dir);
      wall.push_back(sw.ms());
      last = r.x;
      cpu.push_back(threadCpuMs() - c0);
      evals.push_back(r.stats.evaluations);
      preds.push_back(r.stats.predictorEvaluations);
      nvar.push_back(r.stats.variables);
      fx.push_back(r.stats.activationMs);
      prod.push_back(r.stats.productMs);
      pred.push_back(r.stats.predictorMs);
      optm.push_back(r.stats.optimizerMs);
      setup.push_back(r.stats.setupMs);
      resid.push_back((man.handlePosition() - man.goal()).norm() / range);
      if (slowMs > 0 && cpu.back() > slowMs)
        std::printf("    slow event: handle %d event %d: CPU %.2f ms wall %.2f ms, n %d, evals %d + GN %d, jaw %d, "
                    "constraints %d, var targets %d, nlopt %d, whitened %d, E %.6g -> %.6g\n",
                    h, k, cpu.back(), wall.back(), r.stats.variables, r.stats.evaluations, r.stats.predictorEvaluations,
                    r.stats.jaw, r.stats.constraints, r.stats.varTargets, r.stats.nloptResult, r.stats.whitened,
                    r.stats.predictorObjective, r.stats.objective);
    }
    man.release();
    Stopwatch rw;  // the handle stays selected after release: clicked again at the new pose
    man.click(h, last);
    reclick.push_back(rw.ms());
    man.release();
  }
  Row row;
  row.rig = rigName;
  row.config = cf.name;
  row.handles = static_cast<int>(handles.size());
  row.events = static_cast<int>(wall.size());
  row.wall = spread(wall);
  row.cpu = spread(cpu);
  row.evals = spread(evals);
  row.preds = spread(preds);
  row.n = spread(nvar);
  row.residual = spread(resid);
  row.click = spread(click);
  row.reclick = spread(reclick);
  double sf = 0, sp = 0, sg = 0, so = 0, ss = 0;
  for (std::size_t i = 0; i < fx.size(); ++i) sf += fx[i], sp += prod[i], sg += pred[i], so += optm[i], ss += setup[i];
  const double tot = sf + sp + sg + so + ss;
  if (profile && tot > 0) {
    row.fxShare = sf / tot;
    row.productShare = sp / tot;
    row.predictorShare = sg / tot;
    row.optimizerShare = so / tot;
    row.setupShare = ss / tot;
  }
  return row;
}

std::string loadAverage() {
  std::FILE* f = std::fopen("/proc/loadavg", "r");
  if (!f) return "?";
  char buf[128] = {0};
  const char* ok = std::fgets(buf, sizeof buf, f);
  std::fclose(f);
  std::string s = ok ? buf : "?";
  return s.substr(0, s.find(' ', s.find(' ', s.find(' ') + 1) + 1));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fplay_bench_manipulation: direct-manipulation solve time per drag event (one core)"};
  bench::RigInputs in;
  std::string rigs = "ict,synth";
  int handles = 12, events = 40, primaries = 104, maxEvals = 0, gnSteps = -1;
  double slowMs = 0.0, xtol = 0.0;
  bool paper = true;
  bench::addRigOptions(app, in, bench::kIctOption | bench::kSynthOption);
  const std::string &ictDir = in.ict, &synthPath = in.synth;
  app.add_option("--rigs", rigs, "comma-separated: ict, synth");
  app.add_option("--handles", handles, "handles per configuration")->check(CLI::PositiveNumber);
  app.add_option("--events", events, "drag events per handle")->check(CLI::PositiveNumber);
  app.add_option("--primaries", primaries, "grow the synthetic rig to this many primaries")->check(CLI::PositiveNumber);
  app.add_option("--paper-solver", paper, "also time the paper's plain BOBYQA (no predictor, no preconditioning)");
  app.add_option("--xtol", xtol, "tuning: ManipulationOptions::xTolerance (0 = default)");
  app.add_option("--gn", gnSteps, "tuning: ManipulationOptions::predictorSteps (-1 = default)");
  app.add_option("--max-evals", maxEvals, "tuning: ManipulationOptions::maxEvaluations (0 = default)");
  app.add_option("--slow", slowMs, "print every event slower than this (CPU ms; 0 = none)");
  CLI11_PARSE(app, argc, argv);
  std::printf("fplay_bench_manipulation: OpenMP threads %d (run with OMP_NUM_THREADS=1 for one core); load average "
              "at start %s\n",
              omp_get_max_threads(), loadAverage().c_str());

  std::vector<std::pair<std::string, Rig>> list;
  {
    Rig ict = loadRig(ictDir);
    if (!ict.jaw.present) fitJaw(ict);  // as `facepack import` does for ICT
    if (rigs.find("synth") != std::string::npos) {
      Rig synth = bench::loadOrMakeSynthRig(synthPath, ict);
      addRegionalPrimaries(synth, primaries);
      list.emplace_back("synthetic", std::move(synth));
    }
    if (rigs.find("ict") != std::string::npos) list.emplace(list.begin(), "ICT", std::move(ict));
  }
  std::vector<Config> configs = {{"plain", false, false}, {"2 pins", true, false}, {"symmetry", false, true},
                                 {"2 pins + symmetry", true, true}, {"plain, t = 0.5", false, false, 0.5}};
  if (paper) configs.push_back({"plain, paper's BOBYQA", false, false, 1.0, true});
  const Tuning tune{xtol, maxEvals, gnSteps};
  std::vector<Row> rows;
  for (auto& [name, rig] : list) {
    int P = 0, IB = 0, CO = 0;
    for (const TargetRule& r : rig.rules.targets) {
      P += r.kind == TargetKind::Primary;
      IB += r.kind == TargetKind::InBetween;
      CO += r.kind == TargetKind::Corrective;
    }
    std::printf("\nrig %s%s: V %d, T %d (%d primaries, %d in-betweens, %d correctives), %d controls, jaw %s\n",
                name.c_str(), rig.synthetic ? " (SYNTHETIC)" : "", rig.nVertices(), rig.nTargets(), P, IB, CO,
                rig.nControls(), rig.jaw.present ? "yes" : "no");
    // The per-event cost does not depend on the representation: B̄ is extracted once per click (click ms).
    const auto M = makeDenseOperator(rig.B);
    for (const Config& cf : configs) {
      Row r = run(name, rig, *M, cf, handles, events, false, slowMs, tune);
      const Row p = run(name, rig, *M, cf, handles, events, true, 0.0, tune);  // the split, timed separately
      r.fxShare = p.fxShare;
      r.productShare = p.productShare;
      r.predictorShare = p.predictorShare;
      r.optimizerShare = p.optimizerShare;
      r.setupShare = p.setupShare;
      rows.push_back(r);
      std::printf("  %-24s done (%d events)\n", cf.name.c_str(), r.events);
    }
  }
  std::printf("\nload average at end %s\n", loadAverage().c_str());
  std::printf("\n| rig | configuration | events | wall median / p95 / max ms | CPU median / p95 / max ms | BOBYQA evals "
              "median / p95 | predictor evals median | n median / max | f(x) | B̄ products | predictor | BOBYQA | "
              "setup | residual / c_max | click ms | re-click ms |\n|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  for (const Row& r : rows)
    std::printf("| %s | %s | %d | %.3f / %.2f / %.1f | %.3f / %.2f / %.1f | %.0f / %.0f | %.0f | %.0f / %.0f | %.0f%% | "
                "%.0f%% | %.0f%% | %.0f%% | %.0f%% | %.4f | %.2f | %.3f |\n",
                r.rig.c_str(), r.config.c_str(), r.events, r.wall.median, r.wall.p95, r.wall.max, r.cpu.median,
                r.cpu.p95, r.cpu.max, r.evals.median, r.evals.p95, r.preds.median, r.n.median, r.n.max, 100 * r.fxShare,
                100 * r.productShare, 100 * r.predictorShare, 100 * r.optimizerShare, 100 * r.setupShare,
                r.residual.median, r.click.median, r.reclick.median);
  return 0;
}
