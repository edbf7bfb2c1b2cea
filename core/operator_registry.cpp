// operator_registry.cpp — Representation → BlendshapeOperator factory (operator_registry.h).
#include "core/operator_registry.h"

#include "core/dense_operator.h"
#include "core/error.h"
#include "core/face_regions.h"
#include "core/hss_operator.h"
#include "core/pca_operators.h"
#include "core/sparse_operators.h"

namespace fplay::core {

namespace {
std::unique_ptr<BlendshapeOperator> makeHss(Representation r, const Rig& rig, const HssMatrix* hss) {
  const std::string name = representationName(r);
  if (!hss) throw InvalidInput("makeOperator: " + name + ": expected an HSS matrix (a .hss blob from facepack compress), got none");
  if (hss->nRows != rig.B.rows() || hss->nCols != rig.B.cols())
    throw InvalidInput("makeOperator: " + name + ": expected an HSS matrix of " + std::to_string(rig.B.rows()) + " x " +
                       std::to_string(rig.B.cols()) + ", got " + std::to_string(hss->nRows) + " x " +
                       std::to_string(hss->nCols));
  auto op = makeHssOperator(*hss);
  if (op->name() != name)
    throw InvalidInput("makeOperator: " + name + ": the HSS matrix given is \"" + op->name() +
                       "\" (compress with --banded " + (traits(r).banded ? "all" : "none") + " for " + name + ")");
  return op;
}
}  // namespace

std::unique_ptr<BlendshapeOperator> makeOperator(Representation r, const Rig& rig, const HssMatrix* hss,
                                                 const OperatorOptions& options) {
  switch (r) {
    case Representation::Dense: return makeDenseOperator(rig.B);
    case Representation::Csr: return makeCsrOperator(rig.B, options.sparseEps);
    case Representation::VBlock: return makeVertexBlockOperator(rig.B, options.sparseEps);
    case Representation::VBlockFp16: return makeVertexBlockFp16Operator(rig.B, options.sparseEps);
    case Representation::ActiveDense: return makeActiveDenseOperator(rig.B);
    case Representation::Pca: return makePcaOperator(rig.B, options.pcaTau);
    case Representation::LocalPca:
      return makeLocalPcaOperator(rig.B, faceRegions(rig.B, rig.targetNames), kFaceRegionCount, options.pcaTau);
    case Representation::Hss:
    case Representation::HssBanded: return makeHss(r, rig, hss);
  }
  FPLAY_ASSERT(false, "Representation value outside the table");
  return nullptr;
}

std::unique_ptr<BlendshapeOperator> makeOperator(const std::string& name, const Rig& rig, const HssMatrix* hss,
                                                 const OperatorOptions& options) {
  return makeOperator(parseRepresentation(name), rig, hss, options);
}

}  // namespace fplay::core
