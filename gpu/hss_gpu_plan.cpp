// hss_gpu_plan.cpp — HssGpu's node table and launch plan (hss_gpu_plan.h), plain C++.
// Index: [options] [node table] [launches] [plan]
#include "gpu/hss_gpu_plan.h"

#include <algorithm>
#include <string>
#include <utility>

#include "core/error.h"
#include "core/hss_matvec.h"

namespace fplay::gpu {

// ---- [options] ------------------------------------------------------------------------------------------------

void HssGpuOptions::validate() const {
  if (tileWarps != 4 && tileWarps != 8 && tileWarps != 16)
    throw InvalidInput("HssGpuOptions: tileWarps: expected 4, 8 or 16, got " + std::to_string(tileWarps));
  if (bandedMaxThreads < 32 || bandedMaxThreads > 1024 || bandedMaxThreads % 32 != 0)
    throw InvalidInput("HssGpuOptions: bandedMaxThreads: expected a multiple of 32 in [32, 1024], got " +
                       std::to_string(bandedMaxThreads));
  if (graphCache < 0 || graphCache > 64)
    throw InvalidInput("HssGpuOptions: graphCache: expected 0..64, got " + std::to_string(graphCache));
}

std::string HssGpuOptions::describe() const {
  return "tileWarps " + std::to_string(tileWarps) + " (strips of " + std::to_string(kStripRows) +
         " rows), bandedMaxThreads " + std::to_string(bandedMaxThreads) + ", graphCache " +
         std::to_string(graphCache) + ", expandBanded " + (expandBanded ? "on" : "off");
}

namespace {

int ceilDiv(int a, int b) { return (a + b - 1) / b; }

// ---- [node table] ---------------------------------------------------------------------------------------------

/// Node k's basis `which` into its table entry: dense, banded, or (expandBanded) banded uploaded as its dense G,
/// appended to plan.expanded. The root and rank-0 bases stay absent.
void tableBasis(const core::HssMatrix& H, int k, core::Basis which, HssGpuPlan& plan) {
  const core::HssNode& n = H.node(k);
  HssGpuNode& d = plan.nodes[static_cast<std::size_t>(k)];
  const bool isU = which == core::Basis::U;
  long long& off = isU ? d.U : d.V;
  long long& tauOff = isU ? d.Utau : d.Vtau;
  int& rows = isU ? d.uRows : d.vRows;
  if (n.parent < 0 || n.rank(which) <= 0) return;
  d.flags |= isU ? HssGpuNode::kHasU : HssGpuNode::kHasV;
  rows = n.basisRows(which);
  if (!n.banded(which)) {
    off = static_cast<long long>(n.dense(which).offset);
  } else if (plan.options.expandBanded) {
    const Eigen::MatrixXf G = core::basisDense(H, k, which);
    off = static_cast<long long>(H.arenaFloats() + plan.expanded.size());
    plan.expanded.insert(plan.expanded.end(), G.data(), G.data() + G.size());
  } else {
    d.flags |= isU ? HssGpuNode::kUBanded : HssGpuNode::kVBanded;
    off = static_cast<long long>(n.bandedForm(which).v.offset);
    tauOff = static_cast<long long>(n.bandedForm(which).tau.offset);
  }
}

void nodeTable(const core::HssMatrix& H, const core::HssSweepPlan& sweep, HssGpuPlan& plan) {
  plan.nodes.assign(H.nodes.size(), HssGpuNode{});
  for (int k = 0; k < static_cast<int>(H.nodes.size()); ++k) {
    const core::HssNode& n = H.node(k);
    HssGpuNode& d = plan.nodes[static_cast<std::size_t>(k)];
    d.row0 = n.row0;
    d.nRows = n.nRows;
    d.col0 = n.col0;
    d.nCols = n.nCols;
    d.ku = n.ku();
    d.kv = n.kv();
    d.gOff = sweep.gOffset[static_cast<std::size_t>(k)];
    d.fOff = sweep.fOffset[static_cast<std::size_t>(k)];
    d.gChild = d.fChild = -1;
    d.D = d.U = d.Utau = d.V = d.Vtau = d.B01 = d.B10 = -1;
    if (n.isLeaf()) {
      d.D = static_cast<long long>(n.D.offset);
    } else {
      const core::HssNode& a = H.child(k, 0);
      const core::HssNode& b = H.child(k, 1);
      d.kuA = a.ku();
      d.kuB = b.ku();
      d.kvA = a.kv();
      d.kvB = b.kv();
      d.gChild = sweep.gOffset[static_cast<std::size_t>(n.child[0])];
      d.fChild = sweep.fOffset[static_cast<std::size_t>(n.child[0])];
      d.B01 = static_cast<long long>(n.B01.offset);
      d.B10 = static_cast<long long>(n.B10.offset);
    }
    tableBasis(H, k, core::Basis::U, plan);
    tableBasis(H, k, core::Basis::V, plan);
  }
  plan.banded = H.anyBanded();
}

// ---- [launches] -----------------------------------------------------------------------------------------------

/// What one step asks of a node: its tiles (tiled launches) or its shared floats and width (banded launches).
struct Step {
  HssGpuLaunch::Kind tiledKind, bandedKind;
  int flag;                               ///< the banded flag that sends a node to the banded launch
  int (*tilesOf)(const HssGpuNode&, int warps);
  int (*sharedFloatsOf)(const HssGpuNode&);
  int (*widthOf)(const HssGpuNode&);      ///< the widest reflector tail or row range the block loops over
};

// up-sweep: outputs g_k[j], tileWarps per tile; a banded V keeps vRows floats in shared, its tails are vRows - kv
const Step kUp{HssGpuLaunch::Kind::UpTiled, HssGpuLaunch::Kind::UpBanded, HssGpuNode::kVBanded,
               [](const HssGpuNode& d, int warps) { return (d.flags & HssGpuNode::kHasV) ? ceilDiv(d.kv, warps) : 0; },
               [](const HssGpuNode& d) { return d.vRows; }, [](const HssGpuNode& d) { return d.vRows - d.kv; }};
// down-sweep: the mu = kuA + kuB rows of [f_a; f_b]; banded: [G f_p; g_a; g_b] in shared
const Step kDown{HssGpuLaunch::Kind::DownTiled, HssGpuLaunch::Kind::DownBanded, HssGpuNode::kUBanded,
                 [](const HssGpuNode& d, int) { return ceilDiv(d.kuA + d.kuB, HssGpuOptions::kStripRows); },
                 [](const HssGpuNode& d) { return d.kuA + d.kuB + d.kvA + d.kvB; },
                 [](const HssGpuNode& d) { return d.kuA + d.kuB; }};
// leaves: the nRows output rows; banded: [G f_k; (Q w)(c_k)] in shared
const Step kLeaf{HssGpuLaunch::Kind::LeafTiled, HssGpuLaunch::Kind::LeafBanded, HssGpuNode::kUBanded,
                 [](const HssGpuNode& d, int) { return ceilDiv(d.nRows, HssGpuOptions::kStripRows); },
                 [](const HssGpuNode& d) { return d.uRows + d.nCols; }, [](const HssGpuNode& d) { return d.nRows; }};

/// The two launches of one step over `ids` (one level, or the leaves): the nodes without the step's banded basis
/// as tiles, the others as whole nodes. Empty launches are left out.
void addStep(const Step& step, int level, const std::vector<int>& ids, HssGpuPlan& plan) {
  const HssGpuOptions& o = plan.options;
  HssGpuLaunch tiled{step.tiledKind, level, static_cast<int>(plan.tiles.size()), 0, 32 * o.tileWarps, 0};
  HssGpuLaunch banded{step.bandedKind, level, static_cast<int>(plan.ids.size()), 0, 32, 0};
  int width = 0;
  for (int id : ids) {
    const HssGpuNode& d = plan.nodes[static_cast<std::size_t>(id)];
    if (!(d.flags & step.flag)) {
      for (int t = 0, nt = step.tilesOf(d, o.tileWarps); t < nt; ++t) plan.tiles.push_back({id, t});
      continue;
    }
    plan.ids.push_back(id);
    banded.shared = std::max(banded.shared, sizeof(float) * static_cast<std::size_t>(step.sharedFloatsOf(d)));
    width = std::max(width, step.widthOf(d));
  }
  tiled.count = static_cast<int>(plan.tiles.size()) - tiled.first;
  banded.count = static_cast<int>(plan.ids.size()) - banded.first;
  // enough threads for one pass over the widest reflector / row range, one warp at least
  banded.threads = std::min(o.bandedMaxThreads, std::max(32, ceilDiv(width, 32) * 32));
  if (tiled.count) plan.launches.push_back(tiled);
  if (banded.count) {
    plan.maxShared = std::max(plan.maxShared, banded.shared);
    plan.launches.push_back(banded);
  }
}

void checkShared(const core::HssMatrix& H, const HssGpuPlan& plan, const SharedMemoryLimits& limits) {
  const std::size_t staticBytes = sizeof(float) * HssGpuPlan::kReduceFloats;
  const std::size_t limit = limits.perBlockOptin > staticBytes ? limits.perBlockOptin - staticBytes : 0;
  if (plan.maxShared <= limit) return;
  for (const HssGpuLaunch& ln : plan.launches) {
    if (ln.tiled() || ln.shared <= limit) continue;
    const Step& step = ln.kind == HssGpuLaunch::Kind::UpBanded ? kUp : ln.kind == HssGpuLaunch::Kind::DownBanded ? kDown : kLeaf;
    for (int i = ln.first; i < ln.first + ln.count; ++i) {
      const int id = plan.ids[static_cast<std::size_t>(i)];
      const std::size_t need = sizeof(float) * static_cast<std::size_t>(step.sharedFloatsOf(plan.nodes[static_cast<std::size_t>(id)]));
      if (need > limit)
        throw InvalidInput("HssGpu: node " + std::to_string(id) + " (level " + std::to_string(H.node(id).level) +
                           "): its banded basis needs " + std::to_string(need) +
                           " bytes of shared memory, expected at most " + std::to_string(limit) +
                           " (the device's per-block limit); HssGpuOptions::expandBanded uploads it dense instead");
    }
  }
}

}  // namespace

// ---- [plan] ---------------------------------------------------------------------------------------------------

HssGpuPlan makeHssGpuPlan(const core::HssMatrix& H, const HssGpuOptions& options, const SharedMemoryLimits& limits) {
  options.validate();
  H.validate();
  if (H.anyHalf())  // the device kernels read float32 arenas (HssGpu decodes a half matrix before planning)
    throw InvalidInput("makeHssGpuPlan: H has fp16 / bf16 blocks: expected float32 (core::decodedToFp32)");
  HssGpuPlan plan;
  plan.options = options;
  const core::HssSweepPlan sweep = core::makeSweepPlan(H);
  plan.gSize = sweep.gSize;
  plan.fSize = sweep.fSize;
  nodeTable(H, sweep, plan);
  const int L = H.nLevels() - 1;
  for (int l = L; l >= 1; --l) addStep(kUp, l, H.levels[static_cast<std::size_t>(l)], plan);
  std::vector<int> leaves;
  for (int l = 0; l <= L; ++l) {
    std::vector<int> inner;
    for (int id : H.levels[static_cast<std::size_t>(l)]) (H.node(id).isLeaf() ? leaves : inner).push_back(id);
    if (l < L) addStep(kDown, l, inner, plan);
  }
  addStep(kLeaf, -1, leaves, plan);
  checkShared(H, plan, limits);
  return plan;
}

std::string HssGpuPlan::describe() const {
  int tiled[3] = {0, 0, 0}, banded[3] = {0, 0, 0};
  for (const HssGpuLaunch& ln : launches) {
    const int step = ln.kind == HssGpuLaunch::Kind::UpTiled || ln.kind == HssGpuLaunch::Kind::UpBanded ? 0
                     : ln.kind == HssGpuLaunch::Kind::DownTiled || ln.kind == HssGpuLaunch::Kind::DownBanded ? 1 : 2;
    ++(ln.tiled() ? tiled : banded)[step];
  }
  const char* names[3] = {"up", "down", "leaves"};
  std::string s = std::to_string(launches.size()) + " launches:";
  for (int i = 0; i < 3; ++i)
    s += std::string(i ? "," : "") + " " + names[i] + " " + std::to_string(tiled[i] + banded[i]) + " (tiled " +
         std::to_string(tiled[i]) + ", banded " + std::to_string(banded[i]) + ")";
  return s + "; " + std::to_string(tiles.size()) + " tiles, " + std::to_string(ids.size()) + " banded blocks, shared <= " +
         std::to_string(maxShared) + " B";
}

}  // namespace fplay::gpu
