// cmd_verify.cpp — `facepack verify rig.glb rig.hss [--json]`: loads and validates the blob (checksums, node table,
// rig fingerprint) and measures how far P·H·Q is from the rig's dense B (core/report.h). A blob compressed to an
// error budget (version 2) also shows the budget, what compress measured, and whether this measurement meets it.
// A blob with fp16 / bf16 blocks (version 3, core/hss_precision.h) is measured as stored: the sweeps decode it.
// The τ shown is the one the build used: -t's, and the global truncation (--global-tau) when the blob records one
// (version 4).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

#include "app/facepack/command_registry.h"
#include "app/facepack/progress_bar.h"
#include "core/hss_blob.h"
#include "core/hss_operator.h"
#include "core/hss_precision.h"
#include "core/report.h"
#include "core/text.h"
#include "core/rig_io.h"

namespace fplay::app {
namespace {

struct VerifyOptions {
  std::string rig, blob;
  bool json = false, quiet = false;
};

nlohmann::json errorJson(const core::ErrorReport& e) {
  nlohmann::json j;
  j["relative_error"] = e.relativeError;
  j["max_vertex_error"] = e.maxVertexError;
  j["p99_vertex_error"] = e.p99VertexError;
  j["clip_max_vertex_error"] = e.clipMaxVertexError >= 0 ? nlohmann::json(e.clipMaxVertexError) : nlohmann::json(nullptr);
  j["clip_frames"] = e.clipFramesSampled;
  j["pose_max_vertex_error"] = e.poseMaxVertexError;
  j["all_on_max_vertex_error"] = e.allOnMaxVertexError;
  return j;
}

void runVerify(const VerifyOptions& o) {
  ProgressBar bar(o.quiet || o.json);
  const core::Rig rig = core::loadRig(o.rig, bar.callback());
  bar.finish();
  const core::HssBlob blob = core::loadHssBlobFor(o.blob, rig);
  auto op = core::makeHssOperator(blob.H);
  const core::ErrorReport e = core::compareToDense(rig, *op);
  nlohmann::json j = errorJson(e);
  j["rig"] = rig.name;
  j["synthetic"] = rig.synthetic;
  j["operator"] = op->name();
  j["tau"] = blob.options.tau;
  j["global_tau"] = blob.options.globalTau;  // 0 = off (format versions 1-3 never record one)
  j["banded"] = core::toString(blob.options.banded);
  j["precision"] = core::toString(core::storedPrecision(blob.H));
  j["reorder"] = core::toString(blob.options.reorder.method);
  j["version"] = blob.version;
  j["dense_bytes"] = static_cast<double>(rig.B.size()) * 4.0;
  j["blob_bytes"] = static_cast<double>(std::filesystem::file_size(o.blob));
  j["storage_bytes"] = blob.H.storageBytes();
  bool budgetMet = true;
  if (blob.budget) {
    const core::ErrorBudget& b = *blob.budget;
    core::ErrorBudget now = b;  // the recorded limits against this measurement
    now.metRelativeError = static_cast<float>(e.relativeError);
    now.metMaxVertexError = static_cast<float>(e.maxVertexError);
    budgetMet = now.met();
    auto limit = [](float v) { return v > 0 ? nlohmann::json(v) : nlohmann::json(nullptr); };
    j["budget"] = {{"relative_error_limit", limit(b.relativeError)},
                   {"max_vertex_error_limit", limit(b.maxVertexError)},
                   {"recorded_relative_error", b.metRelativeError},
                   {"recorded_max_vertex_error", b.metMaxVertexError},
                   {"mm_per_mesh_unit", limit(b.mmPerMeshUnit)},
                   {"met", budgetMet}};
  } else {
    j["budget"] = nullptr;
  }
  if (o.json) {
    std::printf("%s\n", j.dump(2).c_str());
    return;
  }
  const double dense = j["dense_bytes"].get<double>();
  std::printf("rig                 %s%s\n", rig.name.c_str(), rig.synthetic ? " (SYNTHETIC)" : "");
  std::printf("blob                %s: version %u, %s, tau %.1e%s, reorder %s, banded %s, precision %s\n",
              o.blob.c_str(), blob.version, op->name().c_str(), blob.options.tau,
              blob.options.globalTau > 0 ? (", global tau " + core::describe(blob.options.globalTau)).c_str() : "",
              j["reorder"].get<std::string>().c_str(), j["banded"].get<std::string>().c_str(),
              j["precision"].get<std::string>().c_str());
  std::printf("storage             dense %.2f MB, HSS %.2f MB (%.2f%%), blob file %.2f MB (%.2f%%)\n", dense / 1e6,
              static_cast<double>(blob.H.storageBytes()) / 1e6, 100.0 * static_cast<double>(blob.H.storageBytes()) / dense,
              j["blob_bytes"].get<double>() / 1e6, 100.0 * j["blob_bytes"].get<double>() / dense);
  std::printf("relative error      %.4e  (||B - PHQ||_F / ||B||_F)\n", e.relativeError);
  std::printf("vertex error        max %.4e, p99 %.4e (mesh units, worst single target at weight 1)\n",
              e.maxVertexError, e.p99VertexError);
  if (e.clipMaxVertexError >= 0)
    std::printf("clip frames         max vertex error %.4e over %d sampled frames\n", e.clipMaxVertexError,
                e.clipFramesSampled);
  else
    std::printf("clip frames         (rig has no clips)\n");
  std::printf("random poses        max vertex error %.4e\n", e.poseMaxVertexError);
  std::printf("all controls at 1   max vertex error %.4e\n", e.allOnMaxVertexError);
  if (blob.budget) {
    const core::ErrorBudget& b = *blob.budget;
    const float mm = b.mmPerMeshUnit;
    std::string limits;
    if (b.relativeError > 0) limits += "relative error <= " + core::describe(b.relativeError);
    if (b.maxVertexError > 0)
      limits += std::string(limits.empty() ? "" : ", ") + "max vertex error <= " + core::describe(b.maxVertexError) +
                " mesh units" + (mm > 0 ? " (" + core::describe(b.maxVertexError * mm) + " mm)" : "");
    std::printf("error budget        %s: %s (compress measured relative %.4e, max vertex %.4e mesh units)\n",
                limits.c_str(), budgetMet ? "MET" : "NOT MET", b.metRelativeError, b.metMaxVertexError);
  } else {
    std::printf("error budget        none recorded (compressed with -t only)\n");
  }
}

const RegisterCommand kVerify{"verify", "Check an .hss blob against its rig: relative and per-vertex error, sizes",
                              [](CLI::App& sub) {
                                auto o = std::make_shared<VerifyOptions>();
                                sub.add_option("rig", o->rig, "rig (.glb/.gltf or OBJ folder)")->required();
                                sub.add_option("blob", o->blob, ".hss blob made by facepack compress")->required();
                                sub.add_flag("--json", o->json, "machine-readable output");
                                sub.add_flag("-q,--quiet", o->quiet, "no progress bar");
                                sub.callback([o] { runVerify(*o); });
                              }};

}  // namespace
}  // namespace fplay::app
