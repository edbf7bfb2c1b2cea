// operator_registry.cpp — name → BlendshapeOperator factory (operator_registry.h).
#include "core/operator_registry.h"

#include "core/dense_operator.h"
#include "core/error.h"
#include "core/face_regions.h"
#include "core/hss_operator.h"
#include "core/pca_operators.h"
#include "core/sparse_operators.h"

namespace fplay::core {

const std::vector<std::string>& operatorNames() {
  static const std::vector<std::string> names = {"dense", "csr",       "vblock",       "vblock-fp16", "pca",
                                                 "local-pca", "active-dense", "hss",    "hss-banded"};
  return names;
}

std::unique_ptr<BlendshapeOperator> makeOperator(const std::string& name, const Rig& rig, const HssMatrix* hss,
                                                 const OperatorOptions& options) {
  if (name == "dense") return makeDenseOperator(rig.B);
  if (name == "csr") return makeCsrOperator(rig.B, options.sparseEps);
  if (name == "vblock") return makeVertexBlockOperator(rig.B, options.sparseEps);
  if (name == "vblock-fp16") return makeVertexBlockFp16Operator(rig.B, options.sparseEps);
  if (name == "active-dense") return makeActiveDenseOperator(rig.B);
  if (name == "pca") return makePcaOperator(rig.B, options.pcaTau);
  if (name == "local-pca")
    return makeLocalPcaOperator(rig.B, faceRegions(rig.B, rig.targetNames), kFaceRegionCount, options.pcaTau);
  if (name == "hss" || name == "hss-banded") {
    if (!hss) throw InvalidInput("makeOperator: " + name + ": expected an HSS matrix (a .hss blob from facepack compress), got none");
    if (hss->nRows != rig.B.rows() || hss->nCols != rig.B.cols())
      throw InvalidInput("makeOperator: " + name + ": expected an HSS matrix of " + std::to_string(rig.B.rows()) + " x " +
                         std::to_string(rig.B.cols()) + ", got " + std::to_string(hss->nRows) + " x " +
                         std::to_string(hss->nCols));
    auto op = makeHssOperator(*hss);
    if (op->name() != name)
      throw InvalidInput("makeOperator: " + name + ": the HSS matrix given is \"" + op->name() +
                         "\" (compress with --banded " + (name == "hss" ? "none" : "all") + " for " + name + ")");
    return op;
  }
  std::string valid;
  for (const auto& n : operatorNames()) valid += (valid.empty() ? "" : ", ") + n;
  throw InvalidInput("makeOperator: unknown operator \"" + name + "\": expected one of " + valid);
}

}  // namespace fplay::core
