// operator_registry.h — builds every BlendshapeOperator of the representation table (representation.h), for the
// player's live switch, `facepack table` and the benchmarks. An unknown name gets an error listing the valid ones.
//
//   dense         dense_operator.h          3V·T floats
//   csr           sparse_operators.h        scalar CSR
//   vblock        sparse_operators.h        3x1 vertex blocks
//   vblock-fp16   sparse_operators.h        vertex blocks, half values
//   pca           pca_operators.h           PCA at options.pcaTau (paper Table 1: τ = 1e-2)
//   local-pca     pca_operators.h           PCA per face region (face_regions.h) at options.pcaTau
//   active-dense  sparse_operators.h        dense, skipping columns with w_j = 0
//   hss           hss_operator.h            needs an HssMatrix without banded bases (facepack compress --banded none)
//   hss-banded    hss_operator.h            needs an HssMatrix with banded bases
// Cost: building is the representation's own construction cost (PCA: a Gram matrix and eigensolve, O(3V·T²)).
#pragma once
#include <memory>
#include <string>

#include "core/blendshape_operator.h"
#include "core/hss_matrix.h"
#include "core/representation.h"
#include "core/rig.h"

namespace fplay::core {

struct OperatorOptions {
  float pcaTau = 1e-2f;   ///< PCA / local-PCA truncation τ, in [0, 1)
  float sparseEps = 0.0f; ///< CSR / vblock drop threshold (0 keeps every nonzero)
};

/// Builds representation r over rig.B; its name() is traits(r).name. hss: required for the HSS representations
/// (InvalidInput when missing, of another size, or when its banded-ness does not match r).
std::unique_ptr<BlendshapeOperator> makeOperator(Representation r, const Rig& rig, const HssMatrix* hss = nullptr,
                                                 const OperatorOptions& options = OperatorOptions());
/// By name (parseRepresentation: an unknown name → InvalidInput listing the valid ones).
std::unique_ptr<BlendshapeOperator> makeOperator(const std::string& name, const Rig& rig,
                                                 const HssMatrix* hss = nullptr,
                                                 const OperatorOptions& options = OperatorOptions());

}  // namespace fplay::core
