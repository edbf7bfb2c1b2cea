// hss_precision.cpp — re-encoding an HssMatrix's blocks in fp16 / bf16 (hss_precision.h).
#include "core/hss_precision.h"

#include <cmath>

#include "core/error.h"

namespace fplay::core {
namespace {

/// The precision a block is stored in: p, unless p cannot represent one of its values (fp16 range).
Precision fitting(const Eigen::MatrixXf& m, Precision p) {
  if (m.size() == 0) return Precision::F32;  // nothing to store
  if (p == Precision::F16 && !(m.cwiseAbs().maxCoeff() <= 65504.0f)) return Precision::F32;
  return p;
}

Block copyBlock(const HssMatrix& H, const Block& b, HssMatrix& out, Precision p) {
  if (b.empty() && b.offset == 0 && b.rows == 0 && b.cols == 0) return Block();  // unused stays all zero
  const Eigen::MatrixXf m = H.decode(b);
  return out.appendAs(m, fitting(m, p));
}

/// A banded basis with its tails in p and its taus recomputed from the stored tails (exactly orthogonal reflectors).
BandedBlock copyBanded(const HssMatrix& H, const BandedBlock& b, HssMatrix& out, Precision p) {
  BandedBlock r;
  r.m = b.m;
  r.n = b.n;
  const Eigen::MatrixXf v = H.decode(b.v);
  const Eigen::MatrixXf tau = H.decode(b.tau);
  r.v = out.appendAs(v, fitting(v, p));
  const Eigen::MatrixXf vs = out.decode(r.v);
  Eigen::MatrixXf t(tau.rows(), tau.cols());
  for (Eigen::Index i = 0; i < tau.size(); ++i)
    t(i) = tau(i) == 0.0f ? 0.0f
                          : static_cast<float>(2.0 / (1.0 + vs.col(i).cast<double>().squaredNorm()));
  r.tau = out.append(t);
  return r;
}

/// A matrix with H's structure (sizes, p, q, τ, tree, node records) and an empty arena reserved for `words`.
HssMatrix sameStructure(const HssMatrix& H, std::size_t words) {
  HssMatrix out;
  out.nRows = H.nRows;
  out.nCols = H.nCols;
  out.p = H.p;
  out.q = H.q;
  out.tau = H.tau;
  out.levels = H.levels;
  out.nodes = H.nodes;
  out.reserveArena(words);
  return out;
}

}  // namespace

HssMatrix withPrecision(const HssMatrix& H, Precision p) {
  H.validate();
  HssMatrix out = sameStructure(H, H.arenaFloats());
  for (std::size_t k = 0; k < H.nodes.size(); ++k) {  // the builder's order: D, U, V, B01, B10 per node
    const HssNode& n = H.nodes[k];
    HssNode& m = out.nodes[k];
    m.D = copyBlock(H, n.D, out, p);
    if (n.uBanded)
      m.Ub = copyBanded(H, n.Ub, out, p);
    else
      m.U = copyBlock(H, n.U, out, p);
    if (n.vBanded)
      m.Vb = copyBanded(H, n.Vb, out, p);
    else
      m.V = copyBlock(H, n.V, out, p);
    m.B01 = copyBlock(H, n.B01, out, p);
    m.B10 = copyBlock(H, n.B10, out, p);
  }
  out.validate();
  return out;
}

HssMatrix decodedToFp32(const HssMatrix& H) {
  HssMatrix out = sameStructure(H, H.arenaFloats() * 2);
  auto copy = [&](const Block& b) {
    if (b.empty() && b.offset == 0 && b.rows == 0 && b.cols == 0) return Block();
    return out.append(H.decode(b));
  };
  for (std::size_t k = 0; k < H.nodes.size(); ++k) {
    const HssNode& n = H.nodes[k];
    HssNode& m = out.nodes[k];
    m.D = copy(n.D);
    m.U = copy(n.U);
    m.V = copy(n.V);
    m.B01 = copy(n.B01);
    m.B10 = copy(n.B10);
    for (auto [src, dst] : {std::pair{&n.Ub, &m.Ub}, std::pair{&n.Vb, &m.Vb}}) {
      dst->v = copy(src->v);
      dst->tau = copy(src->tau);
    }
  }
  out.validate();
  return out;
}

Precision storedPrecision(const HssMatrix& H) {
  bool bf = false;
  for (const HssNode& n : H.nodes)
    for (int i = 0; i < kNodeValueBlocks; ++i) {  // the taus are always float32
      const Block* b = nodeBlocks(n)[static_cast<std::size_t>(i)];
      if (b->precision == Precision::F16) return Precision::F16;
      bf = bf || b->precision == Precision::BF16;
    }
  return bf ? Precision::BF16 : Precision::F32;
}

Precision parsePrecision(const std::string& name) { return parseEnum(kPrecisionNames, name, "precision"); }
std::string toString(Precision p) { return enumName(kPrecisionNames, p); }

}  // namespace fplay::core
