// block_ranks.cpp — how much local low rank a rig's B has: the numerical rank of every HSS block row, as a
// fraction of the largest rank it could have, per tree level (issue 14 item 6: compare a synthetic rig's
// statistics with ICT-FaceKit's). The HSS build (core/hss_build.h, dense bases, KL reordering as `facepack compress`
// does) keeps σ_i > τ σ_1 of each block row, so node k's rank is
//   leaf k:  ku_k = numerical rank of A(r_k, ~c_k)                     (3|v_k| x (T − |c_k|), exact SVD)
//   inner p: ku_p = numerical rank of [Ũ_a; Ũ_b](:, ~c_p)              (the block row seen through the children's
//                                                                       bases: A(r_p, ~c_p) up to their truncation)
// and the fraction reported is ku / min(|r|, T − |c|), |r| = scalar rows of the node. Per level: nodes, p10 /
// median / p90 of the fraction, and Σ ku / Σ possible.
//   fplay_bench_block_ranks RIG [RIG ...] [--identities] [--synth smooth|sculpted ...] [--tau 1e-3]
//                           [--leaf-vertices 16] [--json F]
// RIG: an OBJ folder or .glb (`facepack import`, `facepack synth`); --identities also reports every rig that has
// identity modes with them appended as targets (core/identity_targets.h: ICT's 157 columns); --synth also the
// synthetic rig of that realism generated in-process from each RIG (core/synth_rig.h, default size).
// Cost: one HSS build per rig (seconds for ICT, ~10–60 s for the 126,000 x 695 synthetic rig on 2 cores).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <cstdio>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/cluster_tree.h"
#include "core/file_io.h"
#include "core/hss_build.h"
#include "core/identity_targets.h"
#include "core/rig_io.h"
#include "core/stopwatch.h"
#include "core/synth_rig.h"

using namespace fplay;

namespace {

/// The q-quantile (0..1) of v by nearest rank; v non-empty.
double quantile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  const std::size_t i = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(i, v.size() - 1)];
}

nlohmann::json blockRanks(const core::Rig& rig, float tau, int leafVertices) {
  const int V = rig.nVertices(), T = rig.nTargets();
  core::HssOptions opt;
  opt.tau = tau;
  opt.banded = core::BandedMode::None;
  opt.levels = core::defaultTreeLevels(V, T, leafVertices);
  const core::Stopwatch sw;
  const core::HssMatrix H = core::buildHss(rig.B, opt);
  const double seconds = sw.seconds();
  std::printf("\n== %s%s: B %lld x %d, %d levels (leaves of ~%d vertices), tau %.0e, build %.1f s\n", rig.name.c_str(),
              rig.synthetic ? " [SYNTHETIC]" : "", static_cast<long long>(rig.B.rows()), T, H.nLevels() - 1,
              leafVertices, static_cast<double>(tau), seconds);
  std::printf("%5s %6s %10s %10s %10s %10s %12s\n", "level", "nodes", "p10", "median", "p90", "sum ratio", "mean rank");
  nlohmann::json j;
  j["rig"] = rig.name;
  j["synthetic"] = rig.synthetic;
  j["rows"] = rig.B.rows();
  j["cols"] = T;
  j["tau"] = tau;
  j["leaf_vertices"] = leafVertices;
  j["build_seconds"] = seconds;
  for (int l = H.nLevels() - 1; l >= 1; --l) {
    std::vector<double> frac;
    double sumRank = 0, sumPossible = 0;
    for (int id : H.levels[static_cast<std::size_t>(l)]) {
      const core::HssNode& n = H.node(id);
      const int possible = std::min(n.nRows, T - n.nCols);
      if (possible <= 0) continue;
      frac.push_back(static_cast<double>(n.ku()) / possible);
      sumRank += n.ku();
      sumPossible += possible;
    }
    if (frac.empty()) continue;
    const double p10 = quantile(frac, 0.1), med = quantile(frac, 0.5), p90 = quantile(frac, 0.9);
    std::printf("%5d %6zu %10.3f %10.3f %10.3f %10.3f %12.1f%s\n", l, frac.size(), p10, med, p90,
                sumRank / sumPossible, sumRank / static_cast<double>(frac.size()),
                l == H.nLevels() - 1 ? "   (leaves)" : "");
    j["levels"].push_back({{"level", l}, {"nodes", frac.size()}, {"p10", p10}, {"median", med}, {"p90", p90},
                           {"sum_ratio", sumRank / sumPossible},
                           {"mean_rank", sumRank / static_cast<double>(frac.size())}});
  }
  std::fflush(stdout);
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"block_ranks: numerical ranks of a rig's HSS block rows as fractions of the possible, per level"};
  std::vector<std::string> rigs;
  std::string jsonOut;
  float tau = 1e-3f;
  int leafVertices = core::kBandedLeafVertices;
  bool identities = false;
  std::vector<std::string> synth;
  cli.add_option("rig", rigs, "rigs: OBJ folder or .glb")->required();
  cli.add_option("--tau", tau, "truncation tolerance per block (compress's default 1e-3)")->check(CLI::Range(0.0, 1.0));
  cli.add_option("--leaf-vertices", leafVertices, "vertices per leaf (16: banded default depth; 256: dense bases)")
      ->check(CLI::Range(1, 1000000));
  cli.add_flag("--identities", identities, "also each rig with its identity modes appended as targets");
  cli.add_option("--synth", synth,
                 "also the synthetic rig of each given realism (smooth, sculpted) generated in-process from each rig "
                 "with the default facepack synth options")
      ->check(CLI::IsMember(core::enumNames(core::kSynthRealismNames)));
  cli.add_option("--json", jsonOut, "also write the figures as JSON");
  CLI11_PARSE(cli, argc, argv);
  try {
    nlohmann::json all = nlohmann::json::array();
    for (const std::string& path : rigs) {
      core::Rig rig = core::loadRig(path);
      all.push_back(blockRanks(rig, tau, leafVertices));
      for (const std::string& realism : synth) {
        core::SynthOptions so;
        so.realism = core::parseEnum(core::kSynthRealismNames, realism, "--synth");
        all.push_back(blockRanks(core::makeSynthRig(rig, so), tau, leafVertices));
      }
      if (identities && rig.identity.nModes() > 0)
        all.push_back(blockRanks(core::identityModesAsTargets(std::move(rig)), tau, leafVertices));
    }
    if (!jsonOut.empty()) core::writeFileAtomic(jsonOut, all.dump(2));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "block_ranks: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
