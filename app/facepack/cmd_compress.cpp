// cmd_compress.cpp — `facepack compress rig.glb [-t 1e-3] [--banded none|all|transfer] [--reorder kl|metis|none]
// -o rig.hss [--compare-reorder] [--json]`: reorder → HSS → banded Householder → .hss blob, with the paper's
// Table 2 timing breakdown (reorder / HSS / banded).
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
#include "core/hss_blob.h"
#include "core/hss_build.h"
#include "core/rig_io.h"

namespace fplay::app {
namespace {

struct CompressOptions {
  std::string input, output, banded = "all", reorder = "kl";
  float tau = 1e-3f;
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
  ProgressBar bar(o.quiet || o.json);
  const core::Rig rig = core::loadRig(o.input, bar.callback(), o.limits);
  if (rig.nTargets() == 0)
    throw InvalidInput(o.input + ": the rig has no morph targets (blendshapes), so there is nothing to compress: " +
                       "facepack compress stores a rig's blendshape matrix B, and this rig has only its neutral mesh" +
                       (rig.skin.present() ? " and a skeleton" : std::string()));
  core::HssOptions opt;
  opt.tau = o.tau;
  opt.levels = o.levels;
  opt.banded = core::parseBandedMode(o.banded);
  opt.reorder.method = core::parseReorderMethod(o.reorder);
  opt.reorder.levels = o.levels;
  opt.reorder.weightExponent = o.weightExponent;
  const BuildResult main = build(rig, opt, bar);
  core::saveHssBlob(o.output, main.H, opt, core::fingerprint(rig));
  const double dense = static_cast<double>(rig.B.size()) * 4.0;
  const double blob = static_cast<double>(std::filesystem::file_size(o.output));

  nlohmann::json j;
  j["rig"] = rig.name;
  j["synthetic"] = rig.synthetic;
  j["rows"] = rig.B.rows();
  j["cols"] = rig.B.cols();
  j["tau"] = o.tau;
  j["banded"] = core::toString(opt.banded);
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
  std::printf("options    tau %.1e, reorder %s, banded %s, %d levels\n", o.tau, core::toString(opt.reorder.method).c_str(),
              core::toString(opt.banded).c_str(), main.H.nLevels() - 1);
  std::printf("timing (s) reorder %8.2f | HSS %8.2f | banded %8.2f | total %8.2f   (paper Table 2)\n",
              main.t.reorderSeconds, main.t.hssSeconds, main.t.bandedSeconds, main.seconds);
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
      sub.add_option("--levels", o->levels, "HSS tree depth (-1 = default: leaves of ~256 vertices, ~16 with --banded all)");
      sub.add_option("--weight-exponent", o->weightExponent,
                     "reorder on |a|^e instead of the paper's |a| (e = 1); stored in the blob header")
          ->check(CLI::Range(0.0625, 4.0));
      sub.add_flag("--compare-reorder", o->compareReorder, "also build with KL and METIS and report both blob sizes");
      sub.add_flag("--json", o->json, "machine-readable output");
      sub.add_flag("-q,--quiet", o->quiet, "no progress bar");
      addReadLimitOptions(sub, o->limits);
      sub.callback([o] { runCompress(*o); });
    }};

}  // namespace
}  // namespace fplay::app
