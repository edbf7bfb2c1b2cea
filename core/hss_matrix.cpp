// hss_matrix.cpp — arena management, storage accounting and structural validation of HssMatrix.
#include "core/hss_matrix.h"

#include <cstring>
#include <limits>
#include <string>

#include "core/bounded_read.h"
#include "core/error.h"

namespace fplay::core {

std::size_t HssMatrix::grow(std::size_t nWords) {
  if (!owned_) {
    if (arena_) throw InvalidInput("HssMatrix::append: the arena is external (mapped); appending is not allowed");
    owned_ = std::make_shared<std::vector<float>>();
    keepAlive_ = owned_;
  }
  const std::size_t at = owned_->size();
  owned_->resize(at + nWords);
  arena_ = owned_->data();
  arenaFloats_ = owned_->size();
  return at;
}

Block HssMatrix::append(const Eigen::Ref<const Eigen::MatrixXf>& m) {
  Block b;
  b.rows = static_cast<int>(m.rows());
  b.cols = static_cast<int>(m.cols());
  b.offset = grow(b.size());
  Eigen::Map<Eigen::MatrixXf>(owned_->data() + b.offset, b.rows, b.cols) = m;
  return b;
}

Block HssMatrix::appendAs(const Eigen::Ref<const Eigen::MatrixXf>& m, Precision p) {
  if (p == Precision::F32) return append(m);
  const Eigen::MatrixXf v = m;  // column-major, contiguous
  std::vector<std::uint16_t> h(static_cast<std::size_t>(v.size()) + 1, 0);  // + the zero upper half of an odd count
  for (Eigen::Index i = 0; i < v.size(); ++i) h[static_cast<std::size_t>(i)] = encodeHalf(p, v.data()[i]);
  Block b;
  b.rows = static_cast<int>(m.rows());
  b.cols = static_cast<int>(m.cols());
  b.precision = p;
  b.offset = grow(b.words());
  if (b.words()) std::memcpy(owned_->data() + b.offset, h.data(), b.words() * 4);  // raw words, never read as floats
  return b;
}

void HssMatrix::decodeInto(const Block& b, float* dst) const {
  if (b.empty()) return;
  if (b.precision == Precision::F32)
    std::memcpy(dst, arena_ + b.offset, b.size() * sizeof(float));
  else
    decodeHalves(b.precision, arena_ + b.offset, b.size(), dst);
}

Eigen::MatrixXf HssMatrix::decode(const Block& b) const {
  Eigen::MatrixXf out(b.rows, b.cols);
  decodeInto(b, out.data());
  return out;
}

bool HssMatrix::anyHalf() const {
  for (const HssNode& n : nodes)
    for (const Block* b : nodeBlocks(n))
      if (b->precision != Precision::F32) return true;
  return false;
}

void HssMatrix::reserveArena(std::size_t nFloats) {
  if (!owned_) {
    if (arena_) return;
    owned_ = std::make_shared<std::vector<float>>();
    keepAlive_ = owned_;
  }
  owned_->reserve(nFloats);
  arena_ = owned_->data();
}

void HssMatrix::adoptArena(std::shared_ptr<const void> keepAlive, const float* data, std::size_t nFloats) {
  owned_.reset();
  keepAlive_ = std::move(keepAlive);
  arena_ = data;
  arenaFloats_ = nFloats;
}

bool HssMatrix::anyBanded() const {
  for (const HssNode& n : nodes)
    if (n.uBanded || n.vBanded) return true;
  return false;
}

std::size_t HssMatrix::storageBytes() const {
  std::size_t floats = 0;
  for (const HssNode& n : nodes) {
    floats += n.D.words() + n.B01.words() + n.B10.words();
    floats += n.uBanded ? n.Ub.v.words() + n.Ub.tau.words() : n.U.words();
    floats += n.vBanded ? n.Vb.v.words() + n.Vb.tau.words() : n.V.words();
  }
  return floats * sizeof(float) + (p.size() + q.size()) * sizeof(std::int32_t);
}

namespace {

std::string nodeName(int k) { return "HssMatrix node " + std::to_string(k); }

/// A block of the expected shape (both sizes >= 0) inside the arena, offset + size without overflow.
void checkBlock(const HssMatrix& h, const Block& b, std::int64_t rows, std::int64_t cols, int node, const char* field) {
  const std::string where = nodeName(node) + " " + field;
  if (b.rows != rows || b.cols != cols || rows < 0 || cols < 0)
    throw InvalidInput(where + ": expected " + std::to_string(rows) + "x" + std::to_string(cols) + ", got " +
                       std::to_string(b.rows) + "x" + std::to_string(b.cols));
  if (!rangeInside(b.offset, b.words(), h.arenaFloats()))
    throw InvalidInput(where + ": block [" + std::to_string(b.offset) + ", +" + std::to_string(b.words()) +
                       ") lies outside the arena of " + std::to_string(h.arenaFloats()) + " floats");
}

/// An unused block or basis is all zero (docs/hss-blob.md: "Unused blocks are all zero").
void checkUnused(const Block& b, int node, const char* field) {
  if (b.offset != 0 || b.rows != 0 || b.cols != 0 || b.precision != Precision::F32)
    throw InvalidInput(nodeName(node) + " " + field + ": expected an unused (all-zero) block, got [" +
                       std::to_string(b.offset) + ", " + std::to_string(b.rows) + "x" + std::to_string(b.cols) + ", " +
                       enumName(kPrecisionNames, b.precision) + "]");
}
void checkUnused(const BandedBlock& b, int node, const char* field) {
  if (b.m != 0 || b.n != 0)
    throw InvalidInput(nodeName(node) + " " + field + ": expected an unused basis, got " + std::to_string(b.m) + "x" +
                       std::to_string(b.n));
  checkUnused(b.v, node, field);
  checkUnused(b.tau, node, field);
}

/// A basis with m rows (its rank n = cols in [0, m], orthonormal columns), dense or banded; the other form unused.
void checkBasis(const HssMatrix& h, bool banded, const Block& dense, const BandedBlock& b, std::int64_t m, int node,
                const char* denseName, const char* bandedName) {
  if (!banded) {
    checkUnused(b, node, bandedName);
    if (dense.cols < 0 || dense.cols > m)
      throw InvalidInput(nodeName(node) + " " + denseName + ": rank " + std::to_string(dense.cols) + " outside 0.." +
                         std::to_string(m) + " (the basis has " + std::to_string(m) + " rows)");
    checkBlock(h, dense, m, dense.cols, node, denseName);
    return;
  }
  checkUnused(dense, node, denseName);
  if (b.m != m || b.n < 0 || b.n > m)
    throw InvalidInput(nodeName(node) + " " + bandedName + ": expected a " + std::to_string(m) + "-row basis of rank 0.." +
                       std::to_string(m) + ", got " + std::to_string(b.m) + "x" + std::to_string(b.n));
  checkBlock(h, b.v, std::int64_t(b.m) - b.n, b.n, node, bandedName);
  checkBlock(h, b.tau, b.n, 1, node, bandedName);
  if (b.tau.precision != Precision::F32)  // tau = 2 / (v_iᵀ v_i) of the stored v: kept exact
    throw InvalidInput(nodeName(node) + " " + bandedName + " tau: expected fp32, got " +
                       enumName(kPrecisionNames, b.tau.precision));
}

}  // namespace

void HssMatrix::validate() const {
  if (nRows < 0 || nCols < 0 || nRows % 3 != 0)
    throw InvalidInput("HssMatrix: size: expected 3V x T with V, T >= 0, got " + std::to_string(nRows) + " x " +
                       std::to_string(nCols));
  if (static_cast<std::int64_t>(p.size()) * 3 != nRows)
    throw InvalidInput("HssMatrix: p: expected " + std::to_string(nRows / 3) + " entries, got " + std::to_string(p.size()));
  if (static_cast<std::int64_t>(q.size()) != nCols)
    throw InvalidInput("HssMatrix: q: expected " + std::to_string(nCols) + " entries, got " + std::to_string(q.size()));
  auto checkPerm = [](const std::vector<int>& v, const char* name) {
    std::vector<char> seen(v.size(), 0);
    for (std::size_t i = 0; i < v.size(); ++i) {
      const int x = v[i];
      if (x < 0 || static_cast<std::size_t>(x) >= v.size() || seen[static_cast<std::size_t>(x)])
        throw InvalidInput(std::string("HssMatrix: ") + name + ": not a permutation (entry " + std::to_string(i) +
                           " = " + std::to_string(x) + ")");
      seen[static_cast<std::size_t>(x)] = 1;
    }
  };
  checkPerm(p, "p");
  checkPerm(q, "q");
  if (nodes.empty()) throw InvalidInput("HssMatrix: no nodes");
  if (nodes.size() > static_cast<std::size_t>(std::numeric_limits<int>::max()))
    throw InvalidInput("HssMatrix: " + std::to_string(nodes.size()) + " nodes: expected at most 2^31 - 1");
  const int nn = static_cast<int>(nodes.size());
  const HssNode& r = nodes[0];
  if (r.row0 != 0 || r.nRows != nRows || r.col0 != 0 || r.nCols != nCols || r.parent != -1 || r.level != 0)
    throw InvalidInput("HssMatrix: root (node 0): expected rows [0, " + std::to_string(nRows) + "), columns [0, " +
                       std::to_string(nCols) + "), parent -1, level 0; got rows [" + std::to_string(r.row0) + ", +" +
                       std::to_string(r.nRows) + "), columns [" + std::to_string(r.col0) + ", +" +
                       std::to_string(r.nCols) + "), parent " + std::to_string(r.parent) + ", level " +
                       std::to_string(r.level));

  // ---- levels: levels[l] = the nodes of level l in increasing order; every leaf on the last level (the sweeps
  // treat every node above it as inner), at most kMaxHssLevels
  const int L = nLevels();
  if (L < 1 || L > kMaxHssLevels)
    throw InvalidInput("HssMatrix: levels: expected 1.." + std::to_string(kMaxHssLevels) + " levels, got " +
                       std::to_string(L));
  std::size_t listed = 0;
  for (int l = 0; l < L; ++l) {
    const std::vector<int>& lev = levels[static_cast<std::size_t>(l)];
    if (lev.empty()) throw InvalidInput("HssMatrix: level " + std::to_string(l) + ": expected nodes, got none");
    for (std::size_t i = 0; i < lev.size(); ++i) {
      const int id = lev[i];
      if (id < 0 || id >= nn || nodes[static_cast<std::size_t>(id)].level != l || (i > 0 && id <= lev[i - 1]))
        throw InvalidInput("HssMatrix: level " + std::to_string(l) + ": entry " + std::to_string(i) + " = node " +
                           std::to_string(id) + ": expected the nodes of level " + std::to_string(l) +
                           " in increasing order");
    }
    listed += lev.size();
  }
  if (listed != nodes.size())
    throw InvalidInput("HssMatrix: levels list " + std::to_string(listed) + " nodes, expected all " +
                       std::to_string(nodes.size()));

  // parents first (a node's children are checked against them below)
  for (int k = 1; k < nn; ++k) {
    const int par = nodes[static_cast<std::size_t>(k)].parent;
    if (par < 0 || par >= k)
      throw InvalidInput(nodeName(k) + ": parent " + std::to_string(par) + " must precede it");
  }
  std::int64_t sumKu = 0, sumKv = 0;
  for (int k = 0; k < nn; ++k) {
    const HssNode& n = nodes[static_cast<std::size_t>(k)];
    const std::string where = nodeName(k);
    if (n.row0 < 0 || n.nRows < 0 || n.col0 < 0 || n.nCols < 0 ||
        std::int64_t(n.row0) + n.nRows > nRows || std::int64_t(n.col0) + n.nCols > nCols)
      throw InvalidInput(where + ": rows [" + std::to_string(n.row0) + ", +" + std::to_string(n.nRows) +
                         "), columns [" + std::to_string(n.col0) + ", +" + std::to_string(n.nCols) +
                         ") outside the " + std::to_string(nRows) + " x " + std::to_string(nCols) + " matrix");
    if (n.row0 % 3 || n.nRows % 3) throw InvalidInput(where + ": row range not in whole vertices");
    if (k > 0) {  // n.parent in [0, k): checked above
      const HssNode& par = nodes[static_cast<std::size_t>(n.parent)];
      if (par.child[0] != k && par.child[1] != k)
        throw InvalidInput(where + ": parent " + std::to_string(n.parent) + " does not list it as a child (orphan)");
      if (par.level + 1 != n.level)
        throw InvalidInput(where + ": level " + std::to_string(n.level) + ", expected its parent's + 1 = " +
                           std::to_string(par.level + 1));
    }
    const bool lastLevel = n.level == L - 1;
    if (n.isLeaf() != lastLevel)
      throw InvalidInput(where + ": " + (n.isLeaf() ? "a leaf above" : "an inner node on") + " the last level " +
                         std::to_string(L - 1) + " (expected every leaf there, and only leaves)");
    if (n.isLeaf()) {
      if (n.child[1] != -1) throw InvalidInput(where + ": has exactly one child");
      checkBlock(*this, n.D, n.nRows, n.nCols, k, "D");
      checkUnused(n.B01, k, "B01");
      checkUnused(n.B10, k, "B10");
    } else {
      const int a = n.child[0], b = n.child[1];
      if (a <= k || b <= k || a >= nn || b >= nn || a == b)
        throw InvalidInput(where + ": child index out of order or range (" + std::to_string(a) + ", " +
                           std::to_string(b) + ")");
      const HssNode& A = nodes[static_cast<std::size_t>(a)];
      const HssNode& Bn = nodes[static_cast<std::size_t>(b)];
      if (A.parent != k || Bn.parent != k) throw InvalidInput(where + ": children do not point back to it");
      if (A.row0 != n.row0 || std::int64_t(Bn.row0) != std::int64_t(A.row0) + A.nRows ||
          std::int64_t(A.nRows) + Bn.nRows != n.nRows || A.col0 != n.col0 ||
          std::int64_t(Bn.col0) != std::int64_t(A.col0) + A.nCols || std::int64_t(A.nCols) + Bn.nCols != n.nCols)
        throw InvalidInput(where + ": children do not split its ranges");
      checkUnused(n.D, k, "D");
      checkBlock(*this, n.B01, A.ku(), Bn.kv(), k, "B01");
      checkBlock(*this, n.B10, Bn.ku(), A.kv(), k, "B10");
    }
    if (k == 0) {  // the root has no bases
      checkUnused(n.U, k, "U");
      checkUnused(n.V, k, "V");
      checkUnused(n.Ub, k, "Ub");
      checkUnused(n.Vb, k, "Vb");
      if (n.uBanded || n.vBanded) throw InvalidInput(where + " (root): expected no banded basis");
      continue;
    }
    std::int64_t mu = n.nRows, mv = n.nCols;  // a leaf's bases span its rows / columns
    if (!n.isLeaf()) {  // an inner node's transfer matrices map its children's bases
      const HssNode& A = nodes[static_cast<std::size_t>(n.child[0])];
      const HssNode& Bn = nodes[static_cast<std::size_t>(n.child[1])];
      mu = std::int64_t(A.ku()) + Bn.ku();
      mv = std::int64_t(A.kv()) + Bn.kv();
    }
    checkBasis(*this, n.uBanded, n.U, n.Ub, mu, k, "U", "Ub");
    checkBasis(*this, n.vBanded, n.V, n.Vb, mv, k, "V", "Vb");
    sumKu += n.ku();
    sumKv += n.kv();
  }
  if (sumKu > std::numeric_limits<int>::max() || sumKv > std::numeric_limits<int>::max())
    throw InvalidInput("HssMatrix: the ranks add up to " + std::to_string(sumKu) + " (U) and " +
                       std::to_string(sumKv) + " (V): expected below 2^31 (the sweeps' workspace)");
}

std::vector<HssLevelStats> levelStats(const HssMatrix& H) {
  std::vector<HssLevelStats> out(H.levels.size());
  for (std::size_t l = 0; l < H.levels.size(); ++l) {
    HssLevelStats& st = out[l];
    st.level = static_cast<int>(l);
    for (int id : H.levels[l]) {
      const HssNode& n = H.node(id);
      ++st.nodes;
      if (n.isLeaf()) {
        ++st.leaves;
        st.emptyLeaves += n.nCols == 0;
      }
      st.dFloats += n.D.words();
      st.bFloats += n.B01.words() + n.B10.words();
      st.uFloats += n.uBanded ? n.Ub.v.words() + n.Ub.tau.words() : n.U.words();
      st.vFloats += n.vBanded ? n.Vb.v.words() + n.Vb.tau.words() : n.V.words();
      st.bandedBases += static_cast<int>(n.uBanded) + static_cast<int>(n.vBanded);
      st.avgKu += n.ku();
      st.avgKv += n.kv();
    }
    if (l > 0 && st.nodes > 0) {
      st.avgKu /= st.nodes;
      st.avgKv /= st.nodes;
    } else {
      st.avgKu = st.avgKv = 0;  // the root has no bases
    }
  }
  return out;
}

}  // namespace fplay::core
