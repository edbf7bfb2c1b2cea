// hss_matrix.h — the HSS representation H of a reordered rectangular blendshape matrix (paper 3.2, Fig. 3 and 5).
//
//   B ≈ P · H · Q        P: vertex permutation (3x3 identity blocks), Q: column permutation
//   (Q w)_j = w[q[j]]    (P y) rows of original vertex p[i] = rows of permuted vertex i of y
//
// Tree: the cluster tree of cluster_tree.h over the permuted scalar rows (rowsPerItem 3: whole vertices) and
// columns: its leaves partition the rows into consecutive row blocks r_k and the columns into the same number of
// column blocks c_k; block (r_k, c_k) plays the diagonal. Every node k covers r_k / c_k = the union of its children's
// ranges. Each node has 0 or 2 children. An HssNode is its ClusterNode plus the generators.
//
// Generators (the paper's notation, which stacks Chandrasekaran's R_a;R_b into the parent's U and W_a;W_b into V):
//   leaf k:   D   = H(r_k, c_k)                      |r_k| x |c_k|
//             U   column basis of H(r_k, ~c_k)         |r_k| x ku_k     (orthonormal columns)
//             V   row basis of    H(~r_k, c_k)         |c_k| x kv_k     (orthonormal columns)
//   inner p with children a = child(0), b = child(1):
//             B01 = coupling of (r_a, c_b)             ku_a x kv_b      H(r_a,c_b) ≈ Û_a B01 V̂_bᵀ
//             B10 = coupling of (r_b, c_a)             ku_b x kv_a      H(r_b,c_a) ≈ Û_b B10 V̂_aᵀ
//             U   = [R_a; R_b] transfer               (ku_a + ku_b) x ku_p   Û_p = diag(Û_a, Û_b) U
//             V   = [W_a; W_b] transfer               (kv_a + kv_b) x kv_p   V̂_p = diag(V̂_a, V̂_b) V
//   root:     no U, V (0 x 0).
//   where Û_k is the full-row basis of node k (leaf: U_k; inner: the product above).
//
// Matvec y = H x (hss_matvec.h):
//   upSweep:   leaf g_k = V_kᵀ x(c_k);  inner g_p = V_pᵀ [g_a; g_b]
//   downSweep: root f_root = 0 (empty); for inner p:  [f_a'; f_b'] = U_p f_p  (split ku_a | ku_b),
//              f_a = f_a' + B01 g_b,  f_b = f_b' + B10 g_a
//              leaf y(r_k) = D_k x(c_k) + U_k f_k
//
// Banded Householder form (Irving 2011, banded_householder.h): any node's U or V (m x n, m >= n) may be replaced
// by G = H_1···H_n [I_n; 0] with reflectors H_i = I - tau_i v_i v_iᵀ, v_i nonzero only in rows i..i+m-n,
// v_i[i] = 1 implicit, so G needs n(m-n) floats (+ n taus). The n x n rotation C with U = G C is absorbed into the
// neighbouring generators at build time, so the matvec uses G exactly where it used U.
//
// Storage: every generator is a column-major block inside one arena of 32-bit words (HssMatrix::arena()), so a blob
// can be memory-mapped and used without copying (hss_blob.h) and uploaded to the GPU in one transfer. A block is
// float32 (one value per word) or, for a matrix built with a reduced precision (hss_precision.h), fp16 / bf16: two
// values per word, little-endian 16-bit values in column-major order, the last word's upper half zero when the count
// is odd. The sweeps decode half blocks on the fly and accumulate in float32 (hss_matvec.h).
#pragma once
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <vector>

#include "core/cluster_tree.h"
#include "core/enum_names.h"
#include "core/half_float.h"

namespace fplay::core {

/// Most tree levels HssMatrix::validate() accepts (the builder makes at most 31; the sweeps recurse once per level).
constexpr int kMaxHssLevels = 64;

/// The one name table of Precision: CLI values (--precision), reports, and (by position: 0, 1, 2) the .hss v3 code.
inline constexpr EnumName<Precision> kPrecisionNames[] = {
    {Precision::F32, "fp32"}, {Precision::F16, "fp16"}, {Precision::BF16, "bf16"}};

/// A dense column-major block in the arena: rows x cols values starting at word arena()[offset], stored in
/// `precision` (F32: one float per word; F16 / BF16: two 16-bit values per word).
struct Block {
  std::size_t offset = 0;
  int rows = 0;
  int cols = 0;
  Precision precision = Precision::F32;
  std::size_t size() const { return static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols); }
  /// Arena words the block occupies.
  std::size_t words() const { return precision == Precision::F32 ? size() : (size() + 1) / 2; }
  bool empty() const { return size() == 0; }
};

/// An m x n orthonormal basis in banded Householder form. `v` is an (m-n) x n block: column i holds reflector i's
/// entries at rows i+1 .. i+m-n (its entry at row i is an implicit 1). `tau` is an n x 1 block of 2/(v_iᵀv_i).
struct BandedBlock {
  int m = 0;
  int n = 0;
  Block v;
  Block tau;
  bool empty() const { return n == 0; }
};

/// Which basis of a node: its row basis U (ku columns) or its column basis V (kv columns).
enum class Basis { U, V };

/// One node of H: its place in the cluster tree (child, parent, level; row0 / nRows: scalar rows of the permuted
/// matrix, multiples of 3; col0 / nCols: permuted columns) and its generators. Leaves use D, U, V; inner nodes use
/// B01, B10, U, V. A basis is dense (U / V) or banded (Ub / Vb): uBanded / vBanded say which.
struct HssNode : ClusterNode {
  Block D;                  ///< leaf: nRows x nCols
  Block U;                  ///< leaf: nRows x ku; inner: (ku_a + ku_b) x ku; root: empty
  Block V;                  ///< leaf: nCols x kv; inner: (kv_a + kv_b) x kv; root: empty
  Block B01;                ///< inner: ku(child0) x kv(child1)
  Block B10;                ///< inner: ku(child1) x kv(child0)
  BandedBlock Ub, Vb;       ///< banded replacements of U / V
  bool uBanded = false, vBanded = false;

  int ku() const { return uBanded ? Ub.n : U.cols; }  ///< rank of this node's row basis
  int kv() const { return vBanded ? Vb.n : V.cols; }  ///< rank of this node's column basis

  bool banded(Basis b) const { return b == Basis::U ? uBanded : vBanded; }
  const Block& dense(Basis b) const { return b == Basis::U ? U : V; }              ///< when !banded(b)
  const BandedBlock& bandedForm(Basis b) const { return b == Basis::U ? Ub : Vb; }  ///< when banded(b)
  int rank(Basis b) const { return b == Basis::U ? ku() : kv(); }
  /// Rows m of the basis (leaf U: nRows, leaf V: nCols, inner: the children's ranks stacked).
  int basisRows(Basis b) const { return banded(b) ? bandedForm(b).m : dense(b).rows; }
};

/// The one list of a node's stored blocks, in the blob's order (docs/hss-blob.md): D, U, V, B01, B10, Ub v, Vb v —
/// the kNodeValueBlocks that carry a storage precision — then the banded Householder taus Ub tau, Vb tau (always
/// float32). Every loop over "all of a node's blocks" (precision codes, finiteness checks, anyHalf, storedPrecision)
/// walks nodeBlocks(n) with kNodeBlockNames.
inline constexpr int kNodeValueBlocks = 7, kNodeBlocks = 9;
inline constexpr const char* kNodeBlockNames[kNodeBlocks] = {"D",    "U",    "V",      "B01",   "B10",
                                                             "Ub v", "Vb v", "Ub tau", "Vb tau"};
template <class Node>  // HssNode or const HssNode: Block* or const Block*
auto nodeBlocks(Node& n) {
  return std::array<decltype(&n.D), kNodeBlocks>{&n.D, &n.U, &n.V, &n.B01, &n.B10, &n.Ub.v, &n.Vb.v, &n.Ub.tau, &n.Vb.tau};
}

/// H plus the permutations. nodes[0] is the root; children come after their parent; levels[l] lists the node
/// indices of level l (independent work in either sweep).
class HssMatrix {
 public:
  int nRows = 0;                   ///< 3V
  int nCols = 0;                   ///< T
  std::vector<int> p;              ///< V entries: permuted vertex i is original vertex p[i]
  std::vector<int> q;              ///< T entries: permuted column j is original column q[j]
  std::vector<HssNode> nodes;
  std::vector<std::vector<int>> levels;
  float tau = 0.0f;                ///< truncation tolerance it was built with

  const HssNode& root() const { return nodes[0]; }
  int nLevels() const { return static_cast<int>(levels.size()); }
  const HssNode& node(int id) const { return nodes[static_cast<std::size_t>(id)]; }
  HssNode& node(int id) { return nodes[static_cast<std::size_t>(id)]; }
  /// Child i (0 or 1) of inner node id.
  const HssNode& child(int id, int i) const { return node(node(id).child[i]); }
  /// Whether any node's U or V is stored in banded Householder form.
  bool anyBanded() const;

  // ---- arena ------------------------------------------------------------------------------------------------
  const float* arena() const { return arena_; }
  std::size_t arenaFloats() const { return arenaFloats_; }
  /// A view of a float32 block (valid while this HssMatrix, or a copy sharing its storage, lives). A half block has
  /// no float view: decode() it (AssertionError here).
  Eigen::Map<const Eigen::MatrixXf> map(const Block& b) const {
    FPLAY_ASSERT(b.precision == Precision::F32, "HssMatrix::map: a float32 block (decode() a half one)");
    return Eigen::Map<const Eigen::MatrixXf>(arena_ + b.offset, b.rows, b.cols);
  }
  /// The values of any block as float32 (a copy; half blocks decoded exactly).
  Eigen::MatrixXf decode(const Block& b) const;
  /// The same into dst (b.size() floats).
  void decodeInto(const Block& b, float* dst) const;
  /// Appends m in precision p (F16 / BF16: rounded to nearest even, hss_precision.h) and returns its block.
  Block appendAs(const Eigen::Ref<const Eigen::MatrixXf>& m, Precision p);
  /// Whether any block is stored in fp16 or bf16.
  bool anyHalf() const;
  /// Appends a matrix to the owned arena (build time only) and returns its block. Invalidates earlier map()s.
  /// Copies of an HssMatrix share its storage (cheap to copy, immutable after build).
  Block append(const Eigen::Ref<const Eigen::MatrixXf>& m);
  /// Reserves arena capacity (floats) before a sequence of append()s.
  void reserveArena(std::size_t nFloats);
  /// Uses external storage (e.g. a memory-mapped blob): `keepAlive` owns the memory `data` points into.
  void adoptArena(std::shared_ptr<const void> keepAlive, const float* data, std::size_t nFloats);

  /// Payload bytes as the paper's Table 1 counts them: every generator's arena words (D, U/V or banded tails +
  /// taus, B01, B10; 4 bytes per float32 value, 2 per fp16 / bf16 value rounded up to a word) plus the
  /// permutations p, q as 32-bit ints.
  std::size_t storageBytes() const;
  /// The structure every sweep relies on; throws InvalidInput naming the node and field when it does not hold:
  /// p and q permutations of V and T entries; the root covers the matrix; every node's row and column ranges lie
  /// inside it (rows in whole vertices) and its children split them; parents precede children, list them and sit
  /// one level up (no orphans); levels[l] lists exactly the nodes of level l in increasing order, 1..kMaxHssLevels
  /// levels, every leaf on the last one; each block has its node's shape, ranks lie in [0, rows of the basis], and
  /// lies inside the arena (offset + words without overflow); unused blocks are all zero (precision fp32); banded
  /// taus are fp32. O(nodes + V + T); the
  /// arena's values are not read (hss_blob.h checks that they are finite).
  void validate() const;

 private:
  /// Appends nWords zero words to the owned arena; returns their offset.
  std::size_t grow(std::size_t nWords);
  std::shared_ptr<std::vector<float>> owned_;  ///< build-time storage (also held by keepAlive_)
  std::shared_ptr<const void> keepAlive_;
  const float* arena_ = nullptr;
  std::size_t arenaFloats_ = 0;
};

/// Per level of H: where its storage goes (facepack info on a .hss, docs/hss.md "Tree depth").
struct HssLevelStats {
  int level = 0;
  int nodes = 0;
  int leaves = 0;
  int emptyLeaves = 0;           ///< leaves without columns (trees deeper than log2 T)
  double avgKu = 0, avgKv = 0;   ///< mean rank of the nodes' row / column bases (non-root)
  std::size_t dFloats = 0, uFloats = 0, vFloats = 0, bFloats = 0;  ///< arena words: D; U or banded U; V or banded V; B01 + B10
  int bandedBases = 0;           ///< bases stored in banded Householder form
  std::size_t floats() const { return dFloats + uFloats + vFloats + bFloats; }
};
/// One entry per level, root first. Σ floats()·4 + (|p| + |q|)·4 = storageBytes().
std::vector<HssLevelStats> levelStats(const HssMatrix& H);

}  // namespace fplay::core
