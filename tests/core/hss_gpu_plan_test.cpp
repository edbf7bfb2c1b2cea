// hss_gpu_plan_test.cpp — HssGpu's launch plan (gpu/hss_gpu_plan.h) without a GPU: every node is visited exactly
// once per sweep (each output of every up-sweep, down-sweep and leaf step is computed by exactly one block), in an
// order that respects the tree, and the shared-memory bounds hold — for dense, banded and expanded bases, tile
// widths 4 / 8 / 16, one vertex, odd sizes, leaf size ± 1 and trees deeper than log2 T. Options validation.
#include <catch2/catch.hpp>
#include <algorithm>
#include <string>
#include <tuple>
#include <vector>

#include "core/error.h"
#include "core/hss_build.h"
#include "gpu/hss_gpu_plan.h"
#include "hss_test_matrices.h"

using namespace fplay;
using Kind = gpu::HssGpuLaunch::Kind;

namespace {

core::HssMatrix build(int V, int T, int levels, core::BandedMode banded) {
  const Eigen::MatrixXf B = test::localizedTargets(V, T, 3) + 0.01f * test::randomMatrix(3 * V, T, 4);
  core::HssOptions o;
  o.tau = 1e-3f;
  o.banded = banded;
  o.levels = levels;
  o.reorder.method = core::ReorderMethod::KernighanLin;  // non-trivial p and q
  return core::buildHss(B, o);
}

enum Sweep { kUpSweep, kDownSweep, kLeafStep };
Sweep sweepOf(Kind k) {
  return k == Kind::UpTiled || k == Kind::UpBanded ? kUpSweep : k == Kind::DownTiled || k == Kind::DownBanded ? kDownSweep : kLeafStep;
}

/// Dynamic shared floats a banded block of this kind needs for node id, from H itself (the kernels' layouts:
/// up [V input], down [G f_p; g_a; g_b], leaf [G f_k; (Q w)(c_k)]).
int neededFloats(const core::HssMatrix& H, Kind kind, int id) {
  const core::HssNode& n = H.node(id);
  if (kind == Kind::UpBanded) return n.basisRows(core::Basis::V);
  if (kind == Kind::DownBanded) {
    const core::HssNode &a = H.child(id, 0), &b = H.child(id, 1);
    return a.ku() + b.ku() + a.kv() + b.kv();
  }
  return n.nRows + n.nCols;
}

/// Checks the plan against H: exactly-once coverage of every output, launch order, shared-memory bounds, tables.
void checkPlan(const core::HssMatrix& H, const gpu::HssGpuPlan& plan, const gpu::SharedMemoryLimits& limits) {
  const gpu::HssGpuOptions& o = plan.options;
  const int nn = static_cast<int>(H.nodes.size());
  REQUIRE(static_cast<int>(plan.nodes.size()) == nn);
  REQUIRE(plan.banded == H.anyBanded());
  // outputs: up = g_k[j] (kv per node), down = rows of [f_a; f_b] (mu per inner node), leaf = rows of the leaf
  std::vector<std::vector<int>> up(static_cast<std::size_t>(nn)), down(static_cast<std::size_t>(nn)),
      leaf(static_cast<std::size_t>(nn));
  std::vector<int> upLaunch(static_cast<std::size_t>(nn), -1), downLaunch(static_cast<std::size_t>(nn), -1);
  for (int id = 0; id < nn; ++id) {
    const core::HssNode& n = H.node(id);
    up[static_cast<std::size_t>(id)].assign(static_cast<std::size_t>(n.parent >= 0 ? n.kv() : 0), 0);
    if (!n.isLeaf())
      down[static_cast<std::size_t>(id)].assign(static_cast<std::size_t>(H.child(id, 0).ku() + H.child(id, 1).ku()), 0);
    else
      leaf[static_cast<std::size_t>(id)].assign(static_cast<std::size_t>(n.nRows), 0);
  }
  auto visit = [&](std::vector<int>& out, int from, int to) {
    for (int r = from; r < std::min(to, static_cast<int>(out.size())); ++r) ++out[static_cast<std::size_t>(r)];
  };
  Sweep last = kUpSweep;
  std::size_t maxShared = 0;
  const std::size_t sharedLimit = limits.perBlockOptin - sizeof(float) * gpu::HssGpuPlan::kReduceFloats;
  for (int li = 0; li < static_cast<int>(plan.launches.size()); ++li) {
    CAPTURE(li);
    const gpu::HssGpuLaunch& L = plan.launches[static_cast<std::size_t>(li)];
    const Sweep sw = sweepOf(L.kind);
    REQUIRE(sw >= last);  // all up-sweep launches, then all down-sweep ones, then the leaves
    last = sw;
    REQUIRE(L.count > 0);
    if (L.tiled()) {
      REQUIRE(L.threads == 32 * o.tileWarps);
      REQUIRE(L.shared == 0);
      REQUIRE(L.first + L.count <= static_cast<int>(plan.tiles.size()));
    } else {
      REQUIRE(!o.expandBanded);
      REQUIRE(L.threads % 32 == 0);
      REQUIRE(L.threads >= 32);
      REQUIRE(L.threads <= o.bandedMaxThreads);
      REQUIRE(L.shared <= sharedLimit);
      REQUIRE(L.first + L.count <= static_cast<int>(plan.ids.size()));
      maxShared = std::max(maxShared, L.shared);
    }
    for (int b = L.first; b < L.first + L.count; ++b) {
      const int id = L.tiled() ? plan.tiles[static_cast<std::size_t>(b)].node : plan.ids[static_cast<std::size_t>(b)];
      const int part = L.tiled() ? plan.tiles[static_cast<std::size_t>(b)].part : 0;
      REQUIRE(id >= 0);
      REQUIRE(id < nn);
      const core::HssNode& n = H.node(id);
      CAPTURE(id, part);
      if (L.level >= 0) REQUIRE(n.level == L.level);
      if (!L.tiled()) REQUIRE(sizeof(float) * static_cast<std::size_t>(neededFloats(H, L.kind, id)) <= L.shared);
      const int strip = gpu::HssGpuOptions::kStripRows;
      switch (sw) {
        case kUpSweep:
          REQUIRE(n.parent >= 0);
          REQUIRE((n.banded(core::Basis::V) && !o.expandBanded) == !L.tiled());
          if (L.tiled()) visit(up[static_cast<std::size_t>(id)], part * o.tileWarps, (part + 1) * o.tileWarps);
          else visit(up[static_cast<std::size_t>(id)], 0, n.kv());
          upLaunch[static_cast<std::size_t>(id)] = li;
          break;
        case kDownSweep:
          REQUIRE(!n.isLeaf());
          REQUIRE((n.parent >= 0 && n.ku() > 0 && n.uBanded && !o.expandBanded) == !L.tiled());
          if (L.tiled()) visit(down[static_cast<std::size_t>(id)], part * strip, (part + 1) * strip);
          else visit(down[static_cast<std::size_t>(id)], 0, static_cast<int>(down[static_cast<std::size_t>(id)].size()));
          downLaunch[static_cast<std::size_t>(id)] = li;
          break;
        case kLeafStep:
          REQUIRE(n.isLeaf());
          REQUIRE((n.parent >= 0 && n.ku() > 0 && n.uBanded && !o.expandBanded) == !L.tiled());
          if (L.tiled()) visit(leaf[static_cast<std::size_t>(id)], part * strip, (part + 1) * strip);
          else visit(leaf[static_cast<std::size_t>(id)], 0, n.nRows);
          break;
      }
    }
  }
  REQUIRE(plan.maxShared == maxShared);
  // exactly once, and the tree order: children's g before the parent's, the parent's f before the children's
  for (int id = 0; id < nn; ++id) {
    CAPTURE(id);
    const core::HssNode& n = H.node(id);
    for (int c : up[static_cast<std::size_t>(id)]) REQUIRE(c == 1);
    for (int c : down[static_cast<std::size_t>(id)]) REQUIRE(c == 1);
    for (int c : leaf[static_cast<std::size_t>(id)]) REQUIRE(c == 1);
    if (n.isLeaf()) continue;
    for (int i = 0; i < 2; ++i) {
      const int ch = n.child[i];
      if (!up[static_cast<std::size_t>(id)].empty() && !up[static_cast<std::size_t>(ch)].empty())
        REQUIRE(upLaunch[static_cast<std::size_t>(ch)] < upLaunch[static_cast<std::size_t>(id)]);
      if (!down[static_cast<std::size_t>(id)].empty() && !down[static_cast<std::size_t>(ch)].empty())
        REQUIRE(downLaunch[static_cast<std::size_t>(id)] < downLaunch[static_cast<std::size_t>(ch)]);
    }
  }
  // every output row o(P r_k) is written by exactly one leaf row
  std::vector<int> outRow(static_cast<std::size_t>(H.nRows), 0);
  for (int id = 0; id < nn; ++id) {
    const core::HssNode& n = H.node(id);
    if (!n.isLeaf()) continue;
    for (int r = 0; r < n.nRows; ++r)
      ++outRow[static_cast<std::size_t>(3 * H.p[static_cast<std::size_t>(n.row0 / 3 + r / 3)] + r % 3)];
  }
  for (int c : outRow) REQUIRE(c == 1);
  // the node table: ranks, sweep offsets inside the buffers, generators inside the uploaded arena
  const long long arena = static_cast<long long>(H.arenaFloats() + plan.expanded.size());
  for (int id = 0; id < nn; ++id) {
    CAPTURE(id);
    const core::HssNode& n = H.node(id);
    const gpu::HssGpuNode& d = plan.nodes[static_cast<std::size_t>(id)];
    REQUIRE(d.ku == n.ku());
    REQUIRE(d.kv == n.kv());
    REQUIRE(d.gOff + d.kv <= std::max(plan.gSize, 0));
    REQUIRE(d.fOff + d.ku <= std::max(plan.fSize, 0));
    if (d.flags & gpu::HssGpuNode::kHasU) {
      REQUIRE(d.U >= 0);
      const long long size = (d.flags & gpu::HssGpuNode::kUBanded) ? static_cast<long long>(n.Ub.v.size())
                                                                   : static_cast<long long>(d.uRows) * d.ku;
      REQUIRE(d.U + size <= arena);
      REQUIRE(bool(d.flags & gpu::HssGpuNode::kUBanded) == (n.uBanded && !plan.options.expandBanded));
    }
    if (d.flags & gpu::HssGpuNode::kHasV) {
      REQUIRE(d.V >= 0);
      const long long size = (d.flags & gpu::HssGpuNode::kVBanded) ? static_cast<long long>(n.Vb.v.size())
                                                                   : static_cast<long long>(d.vRows) * d.kv;
      REQUIRE(d.V + size <= arena);
    }
    if (n.isLeaf()) REQUIRE(d.D + static_cast<long long>(n.D.size()) <= arena);
  }
}

}  // namespace

TEST_CASE("hss_gpu_plan: every node once per sweep, tree order and shared-memory bounds", "[core]") {
  const auto banded = GENERATE(core::BandedMode::None, core::BandedMode::All, core::BandedMode::TransferOnly);
  // (V, T, levels): one vertex; odd sizes; default depth; leaves of 16 ± 1 vertices (31, 33: banded default) and
  // 256 ± 1 (511, 513: dense default); deeper than log2 T (leaves without columns); one level; a single leaf
  const auto shape = GENERATE(std::make_tuple(1, 1, 0), std::make_tuple(1, 7, 0), std::make_tuple(37, 13, -1),
                              std::make_tuple(31, 9, -1), std::make_tuple(33, 9, -1), std::make_tuple(511, 9, -1), std::make_tuple(513, 9, -1), std::make_tuple(600, 48, -1),
                              std::make_tuple(700, 20, 7), std::make_tuple(200, 5, 6), std::make_tuple(90, 30, 1),
                              std::make_tuple(40, 6, 0));
  const int V = std::get<0>(shape), T = std::get<1>(shape), L = std::get<2>(shape);
  CAPTURE(core::toString(banded), V, T, L);
  const core::HssMatrix H = build(V, T, L, banded);
  for (int warps : {4, 8, 16})
    for (bool expand : {false, true}) {
      CAPTURE(warps, expand);
      gpu::HssGpuOptions o;
      o.tileWarps = warps;
      o.expandBanded = expand;
      const gpu::SharedMemoryLimits limits;  // 48 KiB, the CUDA minimum
      const gpu::HssGpuPlan plan = gpu::makeHssGpuPlan(H, o, limits);
      checkPlan(H, plan, limits);
      if (expand && H.anyBanded()) {
        REQUIRE(!plan.expanded.empty());
        REQUIRE(plan.ids.empty());
      }
      if (!expand && banded == core::BandedMode::All && H.nLevels() > 1) REQUIRE(!plan.ids.empty());
      REQUIRE(!plan.describe().empty());
    }
}

TEST_CASE("hss_gpu_plan: narrow banded blocks and small shared memory", "[core]") {
  const core::HssMatrix H = build(600, 48, -1, core::BandedMode::All);
  gpu::HssGpuOptions o;
  o.bandedMaxThreads = 32;
  const gpu::HssGpuPlan plan = gpu::makeHssGpuPlan(H, o);
  checkPlan(H, plan, gpu::SharedMemoryLimits());
  REQUIRE(!plan.ids.empty());
  // a device with too little shared memory for the largest banded basis: refused with the node and the limit,
  // unless the banded bases are expanded
  gpu::SharedMemoryLimits tiny;
  tiny.perBlock = tiny.perBlockOptin = 256;
  REQUIRE_THROWS_AS(gpu::makeHssGpuPlan(H, gpu::HssGpuOptions(), tiny), InvalidInput);
  REQUIRE_THROWS_WITH(gpu::makeHssGpuPlan(H, gpu::HssGpuOptions(), tiny),
                      Catch::Contains("bytes of shared memory, expected at most 128") && Catch::Contains("expandBanded"));
  o = gpu::HssGpuOptions();
  o.expandBanded = true;
  checkPlan(H, gpu::makeHssGpuPlan(H, o, tiny), tiny);
}

TEST_CASE("hss_gpu_plan: options are validated and printable", "[core]") {
  gpu::HssGpuOptions o;
  REQUIRE(o.describe() == "tileWarps 8 (strips of 32 rows), bandedMaxThreads 256, graphCache 4, expandBanded off");
  REQUIRE_NOTHROW(o.validate());
  o.tileWarps = 5;
  REQUIRE_THROWS_WITH(o.validate(), Catch::Contains("tileWarps: expected 4, 8 or 16, got 5"));
  o = gpu::HssGpuOptions();
  o.bandedMaxThreads = 100;
  REQUIRE_THROWS_WITH(o.validate(), Catch::Contains("bandedMaxThreads: expected a multiple of 32 in [32, 1024], got 100"));
  o.bandedMaxThreads = 2048;
  REQUIRE_THROWS_WITH(o.validate(), Catch::Contains("got 2048"));
  o = gpu::HssGpuOptions();
  o.graphCache = -1;
  REQUIRE_THROWS_WITH(o.validate(), Catch::Contains("graphCache: expected 0..64, got -1"));
  o.graphCache = 0;
  o.expandBanded = true;
  REQUIRE(o.describe() == "tileWarps 8 (strips of 32 rows), bandedMaxThreads 256, graphCache 0, expandBanded on");
  const core::HssMatrix H = build(40, 6, 1, core::BandedMode::None);
  o.tileWarps = 3;
  REQUIRE_THROWS_AS(gpu::makeHssGpuPlan(H, o), InvalidInput);
}
