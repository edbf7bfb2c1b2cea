// hss_gpu_plan.h — the launch plan of HssGpu (gpu/hss_gpu.h) in plain C++: the node table the kernels read, the
// work items of every launch, and the launch configuration (HssGpuOptions). No CUDA here, so a core test
// (tests/core/hss_gpu_plan_test.cpp) checks without a GPU that every node is visited exactly once per sweep and
// that the shared-memory bounds hold. Library fplay_gpu_plan, built with or without CUDA.
//
// Launches, in order (paper 3.3: the nodes of one level are independent; each level waits for the one before):
//   up-sweep    levels L..1      g_k = V_kᵀ (Q w)(c_k) (leaf), g_p = V_pᵀ [g_a; g_b] (inner)
//   down-sweep  levels 0..L-1    [f_a; f_b] = U_p f_p + [B01 g_b; B10 g_a] (inner nodes; U_root f = 0)
//   leaves      one launch       o(P r_k) = base(P r_k) + D_k (Q w)(c_k) + U_k f_k
// Each step of a level is one launch per kind of basis:
//   tiled   (dense or absent basis): work items (node, part); up-sweep part = a group of `tileWarps` outputs g_k[j],
//           one warp each; down-sweep / leaves part = a strip of kStripRows (32) output rows, the block's warps
//           splitting the generator's columns. Blocks of 32·tileWarps threads, static shared memory only.
//   banded  (basis in banded Householder form, expandBanded off): one block per node, the basis applied in dynamic
//           shared memory one reflector after the other; the block size is the widest reflector or row range of
//           the launch rounded up to a warp, at most bandedMaxThreads.
// The g and f buffers use the CPU sweep plan's offsets (core::makeSweepPlan), so both sides lay them out alike.
#pragma once
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "core/hss_matrix.h"

namespace fplay::gpu {

/// Launch configuration of HssGpu (printable, like FrameGpuOptions; STYLE §4: a kernel launch config is a small
/// struct that can be printed and is logged).
struct HssGpuOptions {
  /// Rows of one tile of a down-sweep / leaf launch: one warp's lanes (the tiled kernels are built for it).
  static constexpr int kStripRows = 32;
  int tileWarps = 8;           ///< warps per tiled block: 4, 8 or 16 (the tiled kernels are instantiated for these)
  int bandedMaxThreads = 256;  ///< most threads per banded block: a multiple of 32 in [32, 1024] (small blocks keep
                               ///< the reflector chain's barriers cheap)
  int graphCache = 4;          ///< CUDA graphs kept per (w, out, base) pointer triple, oldest dropped: 0..64; 0 =
                               ///< launch the kernels directly on every apply()
  bool expandBanded = false;   ///< upload every banded basis as its dense m x n G (same product; no reflector
                               ///< chains, the device holds the unbanded size)
  /// Throws fplay::InvalidInput naming the field, its valid values and the value given.
  void validate() const;
  /// "tileWarps 8 (strips of 32 rows), bandedMaxThreads 256, graphCache 4, expandBanded off".
  std::string describe() const;
};

/// One node as the kernels read it. Arena offsets in floats, -1 = absent.
struct HssGpuNode {
  static constexpr int kUBanded = 1, kVBanded = 2, kHasU = 4, kHasV = 8;  ///< flags
  int row0, nRows, col0, nCols;
  int ku, kv;              ///< this node's ranks
  int kuA, kuB, kvA, kvB;  ///< the children's ranks (inner nodes; 0 at leaves)
  int gOff, fOff;          ///< this node's g / f offsets (nodes with a parent)
  int gChild, fChild;      ///< offsets of child 0's g / f (child 1's follow); -1 at leaves
  int uRows, vRows;        ///< rows of U (leaf: nRows, inner: kuA + kuB) and of V (leaf: nCols, inner: kvA + kvB)
  int flags;
  long long D, U, Utau, V, Vtau, B01, B10;
};

/// One work item of a tiled launch: `part` of node `node` (an up-sweep output group or a 32-row strip).
struct alignas(8) HssGpuTile {
  int node;
  int part;
};

/// One kernel launch of the product.
struct HssGpuLaunch {
  enum class Kind { UpTiled, UpBanded, DownTiled, DownBanded, LeafTiled, LeafBanded };
  Kind kind;
  int level;                ///< tree level (leaves: -1, they may sit on several levels)
  int first, count;         ///< blocks: items tiles[first, first + count) (tiled) or node ids[first, ...) (banded)
  int threads;              ///< per block
  std::size_t shared;       ///< dynamic shared memory per block, bytes (0 for tiled launches)
  bool tiled() const { return kind == Kind::UpTiled || kind == Kind::DownTiled || kind == Kind::LeafTiled; }
};

/// What the device holds and runs for one HssMatrix.
struct HssGpuPlan {
  /// Static shared memory of a banded block: the block-sum scratch of 32 floats.
  static constexpr int kReduceFloats = 32;
  HssGpuOptions options;
  std::vector<HssGpuNode> nodes;      ///< one per node of H, same ids
  std::vector<HssGpuTile> tiles;      ///< work items of the tiled launches
  std::vector<int> ids;               ///< node ids of the banded launches
  std::vector<HssGpuLaunch> launches; ///< in order: up-sweep L..1, down-sweep 0..L-1, leaves
  std::vector<float> expanded;        ///< dense G of the banded bases (expandBanded), appended after H's arena
  int gSize = 0, fSize = 0;           ///< sweep buffer floats (core::HssSweepPlan)
  std::size_t maxShared = 0;          ///< largest dynamic shared memory of any launch, bytes
  bool banded = false;                ///< H has a banded basis (also when expanded)
  /// Launches by kind, e.g. "up 7 (tiled 5, banded 2), down 6 (...), leaves 2 (...)".
  std::string describe() const;
};

/// Shared memory a block may use, from the device (cudaDevAttrMaxSharedMemoryPerBlock / ...Optin).
struct SharedMemoryLimits {
  std::size_t perBlock = 48 * 1024;       ///< without opting in (cudaFuncAttributeMaxDynamicSharedMemorySize)
  std::size_t perBlockOptin = 48 * 1024;  ///< the most a kernel may opt in to
};

/// The plan for H (H.validate() first). Throws InvalidInput for bad options, or when a banded node needs more
/// dynamic shared memory than limits.perBlockOptin minus the static kReduceFloats (naming the node, the bytes and
/// the limit; expandBanded avoids it). Cost O(nodes + tiles); expandBanded also materializes each banded basis.
HssGpuPlan makeHssGpuPlan(const core::HssMatrix& H, const HssGpuOptions& options = HssGpuOptions(),
                          const SharedMemoryLimits& limits = SharedMemoryLimits());

}  // namespace fplay::gpu
