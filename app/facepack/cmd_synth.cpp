// cmd_synth.cpp — `facepack synth [base] -o paper.glb [--vertices 42000] [--correctives 600] [--seed 1]
// [--realism smooth|sculpted]`: the paper-scale SYNTHETIC rig (core/synth_rig.h, docs/synth.md) grown from real
// geometry (ICT-FaceKit by default), with the checks that it stresses compression the way production rigs do
// (block density, PCA / local-PCA storage).
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>
#include <unistd.h>

#include "app/facepack/command_registry.h"
#include "app/facepack/progress_bar.h"
#include "core/error.h"
#include "core/face_regions.h"
#include "core/pca_operators.h"
#include "core/rig_io.h"
#include "core/synth_rig.h"

namespace fplay::app {
namespace {

struct SynthCliOptions {
  std::string base, output, realism = "smooth";
  int vertices = 42000, correctives = 600;
  unsigned seed = 1;
  bool json = false, quiet = false, noChecks = false;
};

/// <dir of this executable>/../_data/ict/ict-facekit/FaceXModel: where CMake extracts ICT-FaceKit.
std::string defaultBase() {
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (ec) return "_data/ict/ict-facekit/FaceXModel";
  return (exe.parent_path().parent_path() / "_data" / "ict" / "ict-facekit" / "FaceXModel").string();
}

double since(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

void runSynth(const SynthCliOptions& o) {
  const std::string base = o.base.empty() ? defaultBase() : o.base;
  if (!std::filesystem::exists(base))
    throw FileError(base + ": base rig not found (give an OBJ folder or .glb; the default is the ICT-FaceKit folder "
                           "CMake extracts from ../shared/data/ict-facekit.tar.xz)");
  ProgressBar bar(o.quiet || o.json);
  auto t0 = std::chrono::steady_clock::now();
  const core::Rig baseRig = core::loadRig(base, bar.callback());
  const double loadS = since(t0);
  core::SynthOptions so;
  so.minVertices = o.vertices;
  so.correctives = o.correctives;
  so.seed = o.seed;
  so.realism = core::parseEnum(core::kSynthRealismNames, o.realism, "--realism");
  core::SynthStats st;
  t0 = std::chrono::steady_clock::now();
  const core::Rig rig = core::makeSynthRig(baseRig, so, bar.callback(), &st);
  const double genS = since(t0);
  bar.finish();

  nlohmann::json j;
  j["synthetic"] = true;
  j["name"] = rig.name;
  j["realism"] = o.realism;
  j["base"] = base;
  j["vertices"] = rig.nVertices();
  j["base_vertices"] = st.baseVertices;
  j["triangles"] = rig.nTriangles();
  j["rows"] = rig.B.rows();
  j["targets"] = {{"total", rig.nTargets()}, {"primary", st.primaries}, {"inbetween", st.inBetweens},
                  {"corrective", st.correctives}, {"two_way", st.twoWay}, {"three_way", st.threeWay},
                  {"inbetween_driven", st.inBetweenDriven}};
  const double density = core::blockDensity(rig.B);
  const double denseBytes = static_cast<double>(rig.B.size()) * 4.0;
  j["block_density"] = density;
  j["dense_bytes"] = denseBytes;
  j["seconds"] = {{"load", loadS}, {"generate", genS}};
  nlohmann::json checks = nlohmann::json::array();
  checks.push_back({{"check", "block density in [20%, 40%]"}, {"value", density}, {"pass", density >= 0.2 && density <= 0.4}});
  if (!o.noChecks) {
    t0 = std::chrono::steady_clock::now();
    const double m = static_cast<double>(rig.B.rows()), T = static_cast<double>(rig.B.cols());
    double pcaErr = 0;
    const int k = core::pcaTruncationRank(rig.B, 1e-2f, &pcaErr);
    const double pcaFrac = 4.0 * (m * k + k * T) / denseBytes;
    const std::vector<int> region = core::faceRegions(rig.B, rig.targetNames);
    double localBytes = 4.0 * rig.nVertices();
    nlohmann::json regions = nlohmann::json::array();
    for (int r = 0; r < core::kFaceRegionCount; ++r) {
      std::vector<int> vs;
      for (int v = 0; v < rig.nVertices(); ++v)
        if (region[v] == r) vs.push_back(v);
      Eigen::MatrixXf Ar(3 * static_cast<Eigen::Index>(vs.size()), rig.B.cols());
      for (std::size_t i = 0; i < vs.size(); ++i) Ar.middleRows(3 * i, 3) = rig.B.middleRows(3 * vs[i], 3);
      const int kr = core::pcaTruncationRank(Ar, 1e-2f);
      localBytes += 4.0 * (static_cast<double>(Ar.rows()) * kr + kr * T);
      regions.push_back({{"region", core::toString(static_cast<core::FaceRegion>(r))}, {"vertices", vs.size()}, {"rank", kr}});
    }
    const double localFrac = localBytes / denseBytes;
    j["pca"] = {{"tau", 1e-2}, {"rank", k}, {"storage_fraction", pcaFrac}, {"predicted_error", pcaErr}};
    j["local_pca"] = {{"tau", 1e-2}, {"regions", regions}, {"storage_fraction", localFrac}};
    j["seconds"]["checks"] = since(t0);
    checks.push_back({{"check", "PCA (tau=1e-2) storage >= 30% of dense"}, {"value", pcaFrac}, {"pass", pcaFrac >= 0.3}});
    checks.push_back({{"check", "local PCA (4 regions, tau=1e-2) storage >= 20% of dense"}, {"value", localFrac},
                      {"pass", localFrac >= 0.2}});
  }
  j["checks"] = checks;
  t0 = std::chrono::steady_clock::now();
  core::saveRig(rig, o.output);
  j["seconds"]["save"] = since(t0);
  j["output"] = o.output;
  if (o.json) {
    std::printf("%s\n", j.dump(2).c_str());
    return;
  }
  std::printf("SYNTHETIC rig (generated by facepack synth from %s; rig.synthetic = true)\n", base.c_str());
  std::printf("name           %s (realism %s)\n", rig.name.c_str(), o.realism.c_str());
  std::printf("vertices       %d (base %d), triangles %d, B %lld x %d\n", rig.nVertices(), st.baseVertices,
              rig.nTriangles(), static_cast<long long>(rig.B.rows()), rig.nTargets());
  std::printf("targets        %d primary, %d in-between, %d corrective (%d two-way, %d three-way, %d in-between "
              "driven)\n",
              st.primaries, st.inBetweens, st.correctives, st.twoWay, st.threeWay, st.inBetweenDriven);
  std::printf("dense B        %.1f MB\n", denseBytes / 1e6);
  if (!o.noChecks) {
    std::printf("PCA tau=1e-2   rank %d\n", j["pca"]["rank"].get<int>());
    std::printf("local PCA      ranks");
    for (const auto& r : j["local_pca"]["regions"])
      std::printf(" %s %d (%d v)", r["region"].get<std::string>().c_str(), r["rank"].get<int>(), r["vertices"].get<int>());
    std::printf("\n");
  }
  std::printf("checks:\n");
  for (const auto& c : checks)
    std::printf("  [%s] %-55s %.1f%%\n", c["pass"].get<bool>() ? "PASS" : "FAIL", c["check"].get<std::string>().c_str(),
                100.0 * c["value"].get<double>());
  std::printf("time           load %.1f s, generate %.1f s%s, save %.1f s\n", loadS, genS,
              o.noChecks ? "" : (", checks " + std::to_string(j["seconds"]["checks"].get<double>()).substr(0, 5) + " s").c_str(),
              j["seconds"]["save"].get<double>());
  std::printf("wrote          %s\n", o.output.c_str());
}

const RegisterCommand kSynth{
    "synth", "Generate the paper-scale SYNTHETIC rig (subdivided ICT, in-betweens, >= 600 correctives)",
    [](CLI::App& sub) {
      auto o = std::make_shared<SynthCliOptions>();
      sub.add_option("base", o->base, "base rig: OBJ folder or .glb (default: the extracted ICT-FaceKit FaceXModel)");
      sub.add_option("-o,--output", o->output, "output rig (.glb/.gltf)")->required();
      sub.add_option("--vertices", o->vertices, "minimum vertex count (face region subdivided)")->check(CLI::Range(0, 4000000));
      sub.add_option("--correctives", o->correctives, "number of correctives")->check(CLI::Range(0, 100000));
      sub.add_option("--seed", o->seed, "random seed");
      sub.add_option("--realism", o->realism,
                     "smooth: midpoints interpolated, correctives from the drivers' shapes (the paper-scale rig); "
                     "sculpted: every target's own detail at every vertex, correctives sculpted (docs/synth.md)")
          ->check(CLI::IsMember(core::enumNames(core::kSynthRealismNames)));
      sub.add_flag("--no-checks", o->noChecks, "skip the PCA / local-PCA storage checks (they cost a Gram matrix)");
      sub.add_flag("--json", o->json, "machine-readable output");
      sub.add_flag("-q,--quiet", o->quiet, "no progress bar");
      sub.callback([o] { runSynth(*o); });
    }};

}  // namespace
}  // namespace fplay::app
