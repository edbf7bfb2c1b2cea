// hss_matrix.cpp — arena management, storage accounting and structural validation of HssMatrix.
#include "core/hss_matrix.h"

#include <string>

#include "core/error.h"

namespace fplay::core {

Block HssMatrix::append(const Eigen::Ref<const Eigen::MatrixXf>& m) {
  if (!owned_) {
    if (arena_) throw InvalidInput("HssMatrix::append: the arena is external (mapped); appending is not allowed");
    owned_ = std::make_shared<std::vector<float>>();
    keepAlive_ = owned_;
  }
  Block b;
  b.offset = owned_->size();
  b.rows = static_cast<int>(m.rows());
  b.cols = static_cast<int>(m.cols());
  owned_->resize(owned_->size() + b.size());
  Eigen::Map<Eigen::MatrixXf>(owned_->data() + b.offset, b.rows, b.cols) = m;
  arena_ = owned_->data();
  arenaFloats_ = owned_->size();
  return b;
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
    floats += n.D.size() + n.B01.size() + n.B10.size();
    floats += n.uBanded ? n.Ub.v.size() + n.Ub.tau.size() : n.U.size();
    floats += n.vBanded ? n.Vb.v.size() + n.Vb.tau.size() : n.V.size();
  }
  return floats * sizeof(float) + (p.size() + q.size()) * sizeof(std::int32_t);
}

namespace {
void checkBlock(const HssMatrix& h, const Block& b, int rows, int cols, int node, const char* field) {
  const std::string where = "HssMatrix node " + std::to_string(node) + " " + field;
  if (b.rows != rows || b.cols != cols)
    throw InvalidInput(where + ": expected " + std::to_string(rows) + "x" + std::to_string(cols) + ", got " +
                       std::to_string(b.rows) + "x" + std::to_string(b.cols));
  if (b.offset + b.size() > h.arenaFloats())
    throw InvalidInput(where + ": block [" + std::to_string(b.offset) + ", +" + std::to_string(b.size()) +
                       ") lies outside the arena of " + std::to_string(h.arenaFloats()) + " floats");
}
void checkBanded(const HssMatrix& h, const BandedBlock& b, int m, int n, int node, const char* field) {
  if (b.m != m || b.n != n)
    throw InvalidInput("HssMatrix node " + std::to_string(node) + " " + field + ": expected " + std::to_string(m) + "x" +
                       std::to_string(n) + " basis, got " + std::to_string(b.m) + "x" + std::to_string(b.n));
  if (m < n) throw InvalidInput("HssMatrix node " + std::to_string(node) + " " + field + ": banded basis with m < n");
  checkBlock(h, b.v, m - n, n, node, field);
  checkBlock(h, b.tau, n, 1, node, field);
}
}  // namespace

void HssMatrix::validate() const {
  if (nRows % 3 != 0) throw InvalidInput("HssMatrix: nRows: expected a multiple of 3, got " + std::to_string(nRows));
  if (static_cast<int>(p.size()) * 3 != nRows)
    throw InvalidInput("HssMatrix: p: expected " + std::to_string(nRows / 3) + " entries, got " + std::to_string(p.size()));
  if (static_cast<int>(q.size()) != nCols)
    throw InvalidInput("HssMatrix: q: expected " + std::to_string(nCols) + " entries, got " + std::to_string(q.size()));
  auto checkPerm = [](const std::vector<int>& v, const char* name) {
    std::vector<char> seen(v.size(), 0);
    for (std::size_t i = 0; i < v.size(); ++i) {
      const int x = v[i];
      if (x < 0 || x >= static_cast<int>(v.size()) || seen[static_cast<std::size_t>(x)])
        throw InvalidInput(std::string("HssMatrix: ") + name + ": not a permutation (entry " + std::to_string(i) +
                           " = " + std::to_string(x) + ")");
      seen[static_cast<std::size_t>(x)] = 1;
    }
  };
  checkPerm(p, "p");
  checkPerm(q, "q");
  if (nodes.empty()) throw InvalidInput("HssMatrix: no nodes");
  if (nodes[0].row0 != 0 || nodes[0].nRows != nRows || nodes[0].col0 != 0 || nodes[0].nCols != nCols)
    throw InvalidInput("HssMatrix: root does not cover the whole matrix");
  const int nn = static_cast<int>(nodes.size());
  for (int k = 0; k < nn; ++k) {
    const HssNode& n = nodes[static_cast<std::size_t>(k)];
    const std::string where = "HssMatrix node " + std::to_string(k);
    if (n.row0 % 3 || n.nRows % 3) throw InvalidInput(where + ": row range not in whole vertices");
    if (n.isLeaf()) {
      if (n.child[1] >= 0) throw InvalidInput(where + ": has exactly one child");
      checkBlock(*this, n.D, n.nRows, n.nCols, k, "D");
      if (k != 0) {
        if (n.uBanded) checkBanded(*this, n.Ub, n.nRows, n.ku(), k, "Ub"); else checkBlock(*this, n.U, n.nRows, n.U.cols, k, "U");
        if (n.vBanded) checkBanded(*this, n.Vb, n.nCols, n.kv(), k, "Vb"); else checkBlock(*this, n.V, n.nCols, n.V.cols, k, "V");
      }
      continue;
    }
    const int a = n.child[0], b = n.child[1];
    if (a <= k || b <= k || a >= nn || b >= nn)
      throw InvalidInput(where + ": child index out of order or range (" + std::to_string(a) + ", " + std::to_string(b) + ")");
    const HssNode& A = nodes[static_cast<std::size_t>(a)];
    const HssNode& Bn = nodes[static_cast<std::size_t>(b)];
    if (A.parent != k || Bn.parent != k) throw InvalidInput(where + ": children do not point back to it");
    if (A.row0 != n.row0 || Bn.row0 != A.row0 + A.nRows || A.nRows + Bn.nRows != n.nRows || A.col0 != n.col0 ||
        Bn.col0 != A.col0 + A.nCols || A.nCols + Bn.nCols != n.nCols)
      throw InvalidInput(where + ": children do not split its ranges");
    checkBlock(*this, n.B01, A.ku(), Bn.kv(), k, "B01");
    checkBlock(*this, n.B10, Bn.ku(), A.kv(), k, "B10");
    if (k != 0) {
      const int mu = A.ku() + Bn.ku(), mv = A.kv() + Bn.kv();
      if (n.uBanded) checkBanded(*this, n.Ub, mu, n.ku(), k, "Ub"); else checkBlock(*this, n.U, mu, n.U.cols, k, "U");
      if (n.vBanded) checkBanded(*this, n.Vb, mv, n.kv(), k, "Vb"); else checkBlock(*this, n.V, mv, n.V.cols, k, "V");
    }
  }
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
      st.dFloats += n.D.size();
      st.bFloats += n.B01.size() + n.B10.size();
      st.uFloats += n.uBanded ? n.Ub.v.size() + n.Ub.tau.size() : n.U.size();
      st.vFloats += n.vBanded ? n.Vb.v.size() + n.Vb.tau.size() : n.V.size();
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
