// compression_bench.cpp — every representation of B side by side in one run (the paper's Tables 1–4 on this
// machine): (a) the ICT rig (57 expressions), (b) ICT expressions + identities (157 columns), (c) the paper-scale
// SYNTHETIC rig (facepack synth). Storage, relative / max / p99 / clip vertex error (mm) and CPU matvec time for
// each, with every lossy baseline (vblock, vblock-fp16, pca, local-pca) tuned to each HSS row's relative error
// (core/baseline_tuning.h, within 2%) so storage is compared at equal error; the compression time breakdown
// (reorder / HSS / banded) and the HSS vs dense matvec speedup. Checked against issue 14's targets: ICT <= 10% of
// dense at relative error <= 0.2% and max vertex error <= 0.05 mm, the synthetic rig <= 4% at <= 0.6% and <= 0.1 mm,
// smaller than every tuned baseline at the same error, matvec >= 3x dense; and the older paper-scale targets
// (HSS+banded <= 8% at <= 0.6%, compression <= 120 s, speedup >= 5x).
// (d, e, ...: further --synth rigs, e.g. `facepack synth --realism sculpted`.)
//   fplay_bench_compression_bench [--ict DIR] [--synth paper.glb [--synth sculpted.glb]] [--tau 1e-3] [--runs 21]
//                                 [--skip-ict] [--json F]
#include <CLI/CLI.hpp>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "core/error.h"
#include "bench/bench_inputs.h"
#include "core/file_io.h"
#include "core/hss_build.h"
#include "core/hss_precision.h"
#include "core/identity_targets.h"
#include "core/report.h"
#include "core/rig_io.h"
#include "core/synth_rig.h"
#include "core/mesh_unit.h"

using namespace fplay;

namespace {

struct Built {
  core::HssMatrix H;
  core::HssBuildTimings t;
  double seconds = 0;
};

Built buildHss(const core::Rig& rig, float tau, core::BandedMode banded) {
  core::HssOptions opt;
  opt.tau = tau;
  opt.banded = banded;
  Built b;
  const auto t0 = std::chrono::steady_clock::now();
  b.H = core::buildHss(rig.B, opt, {}, &b.t);
  b.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return b;
}

struct Targets {
  double maxFraction, maxRelError, maxVertexMm;
};

nlohmann::json benchRig(const std::string& label, const core::Rig& rig, float tau, int runs, bool checkPaperTargets,
                        const Targets& targets, const std::string& unitOf) {
  std::printf("\n== (%s) %s%s: B %lld x %lld, dense %.1f MB, block density %.1f%%\n", label.c_str(), rig.name.c_str(),
              rig.synthetic ? " [SYNTHETIC]" : "", static_cast<long long>(rig.B.rows()),
              static_cast<long long>(rig.B.cols()), 4.0 * static_cast<double>(rig.B.size()) / 1e6,
              100.0 * core::blockDensity(rig.B));
  std::fflush(stdout);
  const core::ReportUnit unit = core::reportUnit(unitOf, "");  // the rig it was made from (identities: ICT)
  const double mm = unit.perMeshUnit;
  const Built plain = buildHss(rig, tau, core::BandedMode::None);
  const Built banded = buildHss(rig, tau, core::BandedMode::All);
  core::TableOptions to;
  to.runs = runs;
  // and both in fp16 (core/hss_precision.h: the same matrices with half-precision generators, rows "... fp16")
  const core::HssMatrix plain16 = core::withPrecision(plain.H, core::Precision::F16);
  const core::HssMatrix banded16 = core::withPrecision(banded.H, core::Precision::F16);
  const auto rows = core::representationTable(rig, {&plain.H, &banded.H, &plain16, &banded16}, to);
  nlohmann::json j;
  j["rig"] = rig.name;
  j["synthetic"] = rig.synthetic;
  j["rows"] = rig.B.rows();
  j["cols"] = rig.B.cols();
  j["vertex_error_unit"] = unit.name + " (" + unit.source + ")";
  std::printf("vertex errors in %s (%s); matvec ms: median, noisy on a shared machine\n", unit.name.c_str(),
              unit.source.c_str());
  std::printf("%-26s %11s %9s %11s %9s %11s %11s %11s %11s\n", "representation", "storage MB", "% dense", "rel. error",
              "param", "max vtx", "p99 vtx", "clip max", "matvec ms");
  double denseMs = 0, hssMs = 0, bandedMs = 0, bandedFrac = 0, bandedErr = 0;
  for (const auto& r : rows) {
    const std::string name = r.tunedTo.empty() ? r.name : r.name + " @" + r.tunedTo + (r.targetMet ? "" : "*");
    std::printf("%-26s %11.3f %8.2f%% %11.3e %9.2e %11.3e %11.3e %11.3e %11.3f\n", name.c_str(),
                static_cast<double>(r.storageBytes) / 1e6, 100.0 * r.fractionOfDense, r.error.relativeError,
                r.parameter, mm * r.error.maxVertexError, mm * r.error.p99VertexError,
                r.error.clipMaxVertexError >= 0 ? mm * r.error.clipMaxVertexError : -1.0, r.matvecMs);
    nlohmann::json o = {{"name", r.name}, {"storage_bytes", r.storageBytes},
                        {"percent_of_dense", 100.0 * r.fractionOfDense}, {"relative_error", r.error.relativeError},
                        {"max_vertex_error", mm * r.error.maxVertexError},
                        {"p99_vertex_error", mm * r.error.p99VertexError},
                        {"clip_max_vertex_error", r.error.clipMaxVertexError >= 0 ? nlohmann::json(mm * r.error.clipMaxVertexError)
                                                                                  : nlohmann::json(nullptr)},
                        {"matvec_ms", r.matvecMs}};
    if (!r.tunedTo.empty())
      o.update({{"tuned_to", r.tunedTo}, {"target_error", r.targetError}, {"parameter", r.parameter},
                {"target_met", r.targetMet}});
    j["representations"].push_back(o);
    if (r.name == "dense") denseMs = r.matvecMs;
    if (r.name == "hss") hssMs = r.matvecMs;
    if (r.name == "hss-banded") bandedMs = r.matvecMs, bandedFrac = r.fractionOfDense, bandedErr = r.error.relativeError;
  }
  std::printf("(* = the target was not reachable within 2%%: PCA ranks step coarsely, fp16 rounding sets a floor)\n");
  for (const auto* b : {&plain, &banded})
    std::printf("compression %-10s reorder %7.2f s | HSS %7.2f s | banded %6.2f s | total %7.2f s\n",
                b == &plain ? "(hss)" : "(banded)", b->t.reorderSeconds, b->t.hssSeconds, b->t.bandedSeconds,
                b->seconds);
  const double speedup = hssMs > 0 ? denseMs / hssMs : 0, speedupBanded = bandedMs > 0 ? denseMs / bandedMs : 0;
  std::printf("matvec speedup vs dense GEMV (the project's dense operator): hss %.2fx, hss-banded %.2fx\n", speedup,
              speedupBanded);
  j["compression_seconds"] = {{"reorder", banded.t.reorderSeconds}, {"hss", banded.t.hssSeconds},
                              {"banded", banded.t.bandedSeconds}, {"total", banded.seconds},
                              {"total_unbanded", plain.seconds}};
  j["speedup_hss"] = speedup;
  j["speedup_hss_banded"] = speedupBanded;
  auto mark = [](bool ok) { return ok ? "PASS" : "FAIL"; };
  // Equal error: each HSS row against the smallest baseline tuned to its error.
  for (const auto& h : rows) {
    if (h.name != "hss" && h.name != "hss-banded") continue;
    const core::TableRow* best = nullptr;
    for (const auto& r : rows)
      if (r.tunedTo == h.name && (!best || r.storageBytes < best->storageBytes)) best = &r;
    const bool smaller = !best || h.storageBytes < best->storageBytes;
    std::printf("equal error %-10s %.2f%% of dense at %.3e; smallest tuned baseline %s %.2f%% -> [%s] HSS smaller\n",
                h.name.c_str(), 100 * h.fractionOfDense, h.error.relativeError, best ? best->name.c_str() : "(none)",
                best ? 100 * best->fractionOfDense : 0.0, mark(smaller));
    const bool sizeOk = h.fractionOfDense <= targets.maxFraction && h.error.relativeError <= targets.maxRelError &&
                        mm * h.error.maxVertexError <= targets.maxVertexMm;
    std::printf("  issue 14 [%s] %s <= %.0f%% of dense (%.2f%%) at rel. error <= %.1f%% (%.3f%%) and max vertex "
                "error <= %.2f mm (%.3f)\n",
                mark(sizeOk), h.name.c_str(), 100 * targets.maxFraction, 100 * h.fractionOfDense,
                100 * targets.maxRelError, 100 * h.error.relativeError, targets.maxVertexMm, mm * h.error.maxVertexError);
    std::printf("  issue 14 [%s] %s matvec >= 3x the project's dense GEMV (%.2fx; not yet the best of Eigen/OpenBLAS)\n",
                mark(h.matvecMs > 0 && denseMs / h.matvecMs >= 3), h.name.c_str(),
                h.matvecMs > 0 ? denseMs / h.matvecMs : 0.0);
  }
  if (checkPaperTargets) {
    std::printf("targets: [%s] HSS+banded %.2f%% of dense (<= 8%%) at relative error %.3f%% (<= 0.6%%)\n",
                mark(bandedFrac <= 0.08 && bandedErr <= 0.006), 100 * bandedFrac, 100 * bandedErr);
    std::printf("         [%s] compression %.1f s (<= 120 s on 2 cores)\n", mark(banded.seconds <= 120), banded.seconds);
    std::printf("         [%s] HSS matvec %.2fx faster than dense GEMV (>= 5x)\n", mark(speedup >= 5), speedup);
  }
  std::fflush(stdout);
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"compression_bench: every representation of B on ICT, ICT+identities and the synthetic rig"};
  bench::RigInputs in;
  std::string jsonOut;
  std::vector<std::string> synth;
  int runs = 21;
  bool skipIct = false;
  bench::addRigOptions(cli, in, bench::kIctOption | bench::kTauOption);
  const std::string& ict = in.ict;
  const float& tau = in.tau;
  cli.add_option("--synth", synth,
                 "synthetic rig(s) (.glb from facepack synth; repeatable: smooth, sculpted, ...); default: generate "
                 "the smooth one in-process");
  cli.add_option("--runs", runs, "matvec timing runs (median)");
  cli.add_flag("--skip-ict", skipIct, "only the synthetic rig");
  cli.add_option("--json", jsonOut, "also write the figures as JSON");
  CLI11_PARSE(cli, argc, argv);
  try {
    std::printf("compression_bench: %u hardware threads, tau %.0e, PCA tau 1e-2, matvec = median of %d runs\n",
                std::thread::hardware_concurrency(), tau, runs);
    nlohmann::json all;
    core::Rig ictRig;
    const bool needIct = !skipIct || synth.empty();
    if (needIct) ictRig = core::loadRig(ict);
    if (!skipIct) {
      all["ict"] = benchRig("a", ictRig, tau, runs, false, {0.10, 0.002, 0.05}, ictRig.name);
      const core::Rig withId = core::identityModesAsTargets(ictRig);
      all["ict_identities"] = benchRig("b", withId, tau, runs, false, {0.10, 0.002, 0.05}, ictRig.name);
    }
    if (synth.empty()) synth.push_back("");  // generated in-process
    for (std::size_t i = 0; i < synth.size(); ++i) {
      const core::Rig synthRig = bench::loadOrMakeSynthRig(synth[i], ictRig);
      if (i + 1 == synth.size()) ictRig = core::Rig();
      const std::string label(1, static_cast<char>('c' + i));
      all[i == 0 ? std::string("synthetic") : "synthetic_" + label] =
          benchRig(label, synthRig, tau, runs, true, {0.04, 0.006, 0.1}, synthRig.name);
    }
    if (!jsonOut.empty()) core::writeFileAtomic(jsonOut, all.dump(2));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "compression_bench: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
