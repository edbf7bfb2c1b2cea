// cmd_compress.cpp — `facepack compress rig.glb [-t 1e-3] [--banded none|all|transfer] [--reorder kl|metis|none]
// -o rig.hss [--compare-reorder] [--json]`: reorder → HSS → banded Householder → .hss blob, with the paper's
// Table 2 timing breakdown (reorder / HSS / banded). With an error budget (--rel-error e, --max-error-mm d
// [--mesh-unit U]) τ is searched (core/hss_budget.h) for the least storage meeting it, starting at -t, and the blob
// records the budget and what it met (format version 2, docs/hss-blob.md). --precision fp32|fp16|bf16|auto stores
// the generators and D blocks in half precision (core/hss_precision.h; format version 3); auto (the default) is
// fp32 without a budget (the paper's blob, byte-identical to earlier builds) and, with a budget, the smaller of the
// fp16 and fp32 searches that meet it (docs/hss.md, "Mixed precision").
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "app/facepack/command_registry.h"
#include "app/facepack/finite_number.h"
#include "app/facepack/progress_bar.h"
#include "app/facepack/read_limits_option.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/mesh_unit.h"
#include "core/hss_blob.h"
#include "core/hss_budget.h"
#include "core/hss_build.h"
#include "core/hss_precision.h"
#include "core/stopwatch.h"
#include "core/text.h"
#include "core/rig_io.h"

namespace fplay::app {
namespace {

struct CompressOptions {
  std::string input, output, banded = "all", reorder = "kl", meshUnit, precision = "auto";
  float tau = 1e-3f, globalTau = 0.0f;
  double relError = 0, maxErrorMm = 0;
  int levels = -1;
  float weightExponent = 1.0f;
  bool compareReorder = false, json = false, quiet = false;
  core::ReadLimits limits;
};

struct BuildResult {
  core::HssMatrix H;
  core::HssBuildTimings t;
  double seconds = 0;
};

BuildResult build(const core::Rig& rig, const core::HssOptions& opt, ProgressBar& bar) {
  BuildResult r;
  const auto t0 = std::chrono::steady_clock::now();
  r.H = core::buildHss(rig.B, opt, bar.callback(), &r.t);
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

nlohmann::json timingJson(const BuildResult& r) {
  return {{"reorder_seconds", r.t.reorderSeconds}, {"hss_seconds", r.t.hssSeconds},
          {"banded_seconds", r.t.bandedSeconds}, {"total_seconds", r.seconds}};
}

void runCompress(const CompressOptions& o) {
  core::checkOutputIsNotInput(o.output, {o.input});
  if (o.compareReorder && (o.relError > 0 || o.maxErrorMm > 0))  // before any work, and before the blob is written
    throw InvalidInput("--compare-reorder: not with an error budget (one tau search per reordering)");
  ProgressBar bar(o.quiet || o.json);
  const core::Rig rig = core::loadRig(o.input, bar.callback(), o.limits);
  if (rig.nTargets() == 0)
    throw InvalidInput(o.input + ": the rig has no morph targets (blendshapes), so there is nothing to compress: " +
                       "facepack compress stores a rig's blendshape matrix B, and this rig has only its neutral mesh" +
                       (rig.skin.present() ? " and a skeleton" : std::string()));
  core::HssOptions opt;
  opt.tau = o.tau;
  opt.globalTau = o.globalTau;
  opt.levels = o.levels;
  opt.banded = core::parseBandedMode(o.banded);
  opt.reorder.method = core::parseReorderMethod(o.reorder);
  opt.reorder.levels = o.levels;
  opt.reorder.weightExponent = o.weightExponent;
  const bool budgeted = o.relError > 0 || o.maxErrorMm > 0;
  const bool autoPrecision = o.precision == "auto";
  if (!autoPrecision) opt.precision = core::parsePrecision(o.precision);
  core::ErrorBudget record;
  nlohmann::json budgetJson;
  BuildResult main;
  if (budgeted) {
    const core::ReportUnit unit = core::reportUnit(rig.name, o.meshUnit);
    if (o.maxErrorMm > 0 && unit.name != "mm")
      throw InvalidInput("--max-error-mm: the unit of rig " + core::quoted(rig.name) + " is unknown (" + unit.source +
                         "): pass --mesh-unit mm|cm|m");
    core::HssBudget budget;
    budget.relativeError = o.relError;
    budget.maxVertexError = o.maxErrorMm > 0 ? o.maxErrorMm / unit.perMeshUnit : 0.0;
    const core::Stopwatch sw;
    const std::vector<core::Precision> candidates =
        autoPrecision ? std::vector<core::Precision>{core::Precision::F16, core::Precision::F32}
                      : std::vector<core::Precision>{opt.precision};
    core::BudgetedHss b = core::buildHssToBudget(rig, opt, budget, 5, bar.callback(), candidates);
    main.seconds = sw.seconds();
    main.H = std::move(b.H);
    opt = b.options;
    record.relativeError = static_cast<float>(budget.relativeError);
    record.maxVertexError = static_cast<float>(budget.maxVertexError);
    record.metRelativeError = static_cast<float>(b.error.relativeError);
    record.metMaxVertexError = static_cast<float>(b.error.maxVertexError);
    record.mmPerMeshUnit = unit.name == "mm" ? static_cast<float>(unit.perMeshUnit) : 0.0f;
    budgetJson["relative_error_limit"] = o.relError > 0 ? nlohmann::json(o.relError) : nlohmann::json(nullptr);
    budgetJson["max_error_mm_limit"] = o.maxErrorMm > 0 ? nlohmann::json(o.maxErrorMm) : nlohmann::json(nullptr);
    budgetJson["relative_error"] = b.error.relativeError;
    budgetJson["max_vertex_error"] = b.error.maxVertexError;
    budgetJson["mm_per_mesh_unit"] = record.mmPerMeshUnit > 0 ? nlohmann::json(unit.perMeshUnit) : nlohmann::json(nullptr);
    budgetJson["search_seconds"] = main.seconds;
    for (const core::BudgetTrial& t : b.trials)
      budgetJson["trials"].push_back({{"tau", t.tau}, {"global_tau", t.globalTau}, {"precision", core::toString(t.precision)},
                                      {"storage_bytes", t.storageBytes},
                                      {"relative_error", t.error.relativeError},
                                      {"max_vertex_error", t.error.maxVertexError}, {"met", t.met}});
  } else {
    main = build(rig, opt, bar);
  }
  core::saveHssBlob(o.output, main.H, opt, core::fingerprint(rig), budgeted ? &record : nullptr);
  const double dense = static_cast<double>(rig.B.size()) * 4.0;
  const double blob = static_cast<double>(std::filesystem::file_size(o.output));

  nlohmann::json j;
  j["rig"] = rig.name;
  j["synthetic"] = rig.synthetic;
  j["rows"] = rig.B.rows();
  j["cols"] = rig.B.cols();
  j["tau"] = opt.tau;
  j["global_tau"] = opt.globalTau;
  if (budgeted) j["budget"] = budgetJson;
  j["banded"] = core::toString(opt.banded);
  j["precision"] = core::toString(core::storedPrecision(main.H));
  j["reorder"] = core::toString(opt.reorder.method);
  j["levels"] = main.H.nLevels() - 1;
  j["timing"] = timingJson(main);
  j["dense_bytes"] = dense;
  j["storage_bytes"] = main.H.storageBytes();
  j["blob_bytes"] = blob;
  j["output"] = o.output;
  if (o.compareReorder) {
    nlohmann::json cmp = nlohmann::json::object();
    for (core::ReorderMethod m : {core::ReorderMethod::KernighanLin, core::ReorderMethod::Metis}) {
      core::HssOptions alt = opt;
      alt.reorder.method = m;
      const BuildResult r = m == opt.reorder.method ? BuildResult{} : build(rig, alt, bar);
      const BuildResult& use = m == opt.reorder.method ? main : r;
      const std::string tmp = o.output + ".compare-" + core::toString(m) + ".tmp";
      core::saveHssBlob(tmp, use.H, alt, core::fingerprint(rig));
      const double bytes = static_cast<double>(std::filesystem::file_size(tmp));
      std::filesystem::remove(tmp);
      cmp[core::toString(m)] = {{"blob_bytes", bytes}, {"storage_bytes", use.H.storageBytes()},
                                {"timing", timingJson(use)}};
    }
    const bool klSmaller = cmp["kl"]["blob_bytes"].get<double>() <= cmp["metis"]["blob_bytes"].get<double>();
    cmp["smaller"] = klSmaller ? "kl" : "metis";
    j["compare_reorder"] = cmp;
  }
  bar.finish();
  if (o.json) {
    std::printf("%s\n", j.dump(2).c_str());
    return;
  }
  std::printf("rig        %s%s, B %lld x %lld\n", rig.name.c_str(), rig.synthetic ? " (SYNTHETIC)" : "",
              static_cast<long long>(rig.B.rows()), static_cast<long long>(rig.B.cols()));
  std::printf("options    tau %.3e, global tau %.3e, reorder %s, banded %s, precision %s, %d levels\n", opt.tau, opt.globalTau,
              core::toString(opt.reorder.method).c_str(), core::toString(opt.banded).c_str(),
              j["precision"].get<std::string>().c_str(), main.H.nLevels() - 1);
  if (budgeted) {
    for (const auto& t : budgetJson["trials"])
      std::printf("budget     tau %.3e global %.3e %s: %.2f MB, relative error %.3e, max vertex error %.3e mesh units%s\n",
                  t["tau"].get<double>(), t["global_tau"].get<double>(), t["precision"].get<std::string>().c_str(),
                  t["storage_bytes"].get<double>() / 1e6, t["relative_error"].get<double>(),
                  t["max_vertex_error"].get<double>(), t["met"].get<bool>() ? " (meets the budget)" : "");
    std::printf("budget     met: relative error %.3e (limit %s), max vertex error %.3e mm (limit %s); search %.2f s\n",
                record.metRelativeError, o.relError > 0 ? core::describe(o.relError).c_str() : "none",
                record.mmPerMeshUnit > 0 ? record.metMaxVertexError * record.mmPerMeshUnit : -1.0,
                o.maxErrorMm > 0 ? (core::describe(o.maxErrorMm) + " mm").c_str() : "none", main.seconds);
  } else {
    std::printf("timing (s) reorder %8.2f | HSS %8.2f | banded %8.2f | total %8.2f   (paper Table 2)\n",
                main.t.reorderSeconds, main.t.hssSeconds, main.t.bandedSeconds, main.seconds);
  }
  std::printf("storage    dense %.2f MB -> HSS %.2f MB (%.2f%%), blob file %.2f MB (%.2f%%)\n", dense / 1e6,
              static_cast<double>(main.H.storageBytes()) / 1e6, 100.0 * static_cast<double>(main.H.storageBytes()) / dense,
              blob / 1e6, 100.0 * blob / dense);
  if (o.compareReorder) {
    const auto& c = j["compare_reorder"];
    for (const char* m : {"kl", "metis"})
      std::printf("reorder %-6s blob %.3f MB, reorder %.2f s, total %.2f s\n", m, c[m]["blob_bytes"].get<double>() / 1e6,
                  c[m]["timing"]["reorder_seconds"].get<double>(), c[m]["timing"]["total_seconds"].get<double>());
    std::printf("smaller blob: %s\n", c["smaller"].get<std::string>().c_str());
  }
  std::printf("wrote      %s\n", o.output.c_str());
}

const RegisterCommand kCompress{
    "compress", "Compress a rig's B to an HSS blob (.hss): reorder, HSS, banded Householder; timing breakdown",
    [](CLI::App& sub) {
      auto o = std::make_shared<CompressOptions>();
      sub.add_option("rig", o->input, "rig (.glb/.gltf or OBJ folder)")->required();
      sub.add_option("-o,--output", o->output, "output .hss blob")->required();
      sub.add_option("-t,--tau", o->tau, "relative truncation tolerance per block (paper: 1e-3)")->check(finiteNumber() & CLI::Range(0.0, 1.0));
      sub.add_option("--banded", o->banded, "banded Householder form: none | all | transfer")
          ->check(CLI::IsMember(core::enumNames(core::kBandedModeNames)));
      sub.add_option("--reorder", o->reorder, "reordering: kl | metis | none")
          ->check(CLI::IsMember(core::enumNames(core::kReorderMethodNames)));
      sub.add_option("--global-tau", o->globalTau,
                     "also drop singular values <= g * ||B||_F in every compression (one absolute bar for all blocks; "
                     "0 = off). With a budget, the search moves g instead of tau")
          ->check(finiteNumber() & CLI::Range(0.0, 0.5));
      std::vector<std::string> precisions = core::enumNames(core::kPrecisionNames);
      precisions.push_back("auto");
      sub.add_option("--precision", o->precision,
                     "storage of generators and D blocks: fp32 | fp16 | bf16 (float32 accumulation) | auto (default: fp32 "
                     "without a budget; with one, the smaller of fp16 and fp32 that meets it)")
          ->check(CLI::IsMember(precisions));
      sub.add_option("--levels", o->levels, "HSS tree depth (-1 = default: leaves of ~256 vertices, ~16 with --banded all)");
      sub.add_option("--weight-exponent", o->weightExponent,
                     "reorder on |a|^e instead of the paper's |a| (e = 1); stored in the blob header")
          ->check(CLI::Range(0.0625, 4.0));
      sub.add_option("--rel-error", o->relError,
                     "error budget: the least storage with ||B - PHQ||_F / ||B||_F <= e (searches tau from -t)")
          ->check(CLI::Range(1e-9, 0.999));
      sub.add_option("--max-error-mm", o->maxErrorMm,
                     "error budget: the least storage with max vertex error <= d mm (worst target at weight 1)")
          ->check(CLI::Range(1e-9, 1e9));
      sub.add_option("--mesh-unit", o->meshUnit, "the rig's unit for --max-error-mm: mm, cm, m (default: known rigs "
                                                 "are cm)");
      sub.add_flag("--compare-reorder", o->compareReorder, "also build with KL and METIS and report both blob sizes");
      sub.add_flag("--json", o->json, "machine-readable output");
      sub.add_flag("-q,--quiet", o->quiet, "no progress bar");
      addReadLimitOptions(sub, o->limits);
      sub.callback([o] { runCompress(*o); });
    }};

}  // namespace
}  // namespace fplay::app
