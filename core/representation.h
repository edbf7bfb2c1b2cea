// representation.h — the representations of the blendshape matrix B, as one typed table: each one's stable name
// (the CLI's --repr / --only, the player's menus, `facepack table` rows, BlendshapeOperator::name()), its traits
// and a one-line description. Every list of representations in FacePlay is this table: operator_registry.h builds
// them, report.h measures them, the player (app/faceplay/representation_set.h) switches between them and the CUDA
// evaluator asks `cudaRuns`. Nothing chooses behaviour by a name's prefix.
//
//   name           isHss banded cudaRuns  built by
//   dense          -     -      yes       dense_operator.h (the reference)
//   csr            -     -      -         sparse_operators.h
//   vblock         -     -      -         sparse_operators.h
//   vblock-fp16    -     -      -         sparse_operators.h
//   pca            -     -      -         pca_operators.h
//   local-pca      -     -      -         pca_operators.h (+ face_regions.h)
//   active-dense   -     -      -         sparse_operators.h
//   hss            yes   -      yes       hss_operator.h over an HssMatrix (BandedMode::None)
//   hss-banded     yes   yes    yes       hss_operator.h over an HssMatrix with banded bases
#pragma once
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace fplay::core {

class BlendshapeOperator;

enum class Representation { Dense, Csr, VBlock, VBlockFp16, Pca, LocalPca, ActiveDense, Hss, HssBanded };

struct RepresentationTraits {
  Representation id;
  const char* name;         ///< stable name (CLI, menus, tables, BlendshapeOperator::name())
  bool isHss;               ///< wraps an HssMatrix (a .hss blob or core::buildHss), not built from B directly
  bool banded;              ///< an HSS representation whose bases are banded (BandedMode::All)
  bool cudaRuns;            ///< app::CudaFrameEvaluator has a device path for it
  const char* description;  ///< one line: what it stores
};

/// The table, in menu / table order. kRepresentations[i].id == Representation(i).
inline constexpr RepresentationTraits kRepresentations[] = {
    {Representation::Dense, "dense", false, false, true, "dense B, 3V x T floats (the reference)"},
    {Representation::Csr, "csr", false, false, false, "compressed sparse rows of B"},
    {Representation::VBlock, "vblock", false, false, false, "3x1 vertex blocks, one column index per block"},
    {Representation::VBlockFp16, "vblock-fp16", false, false, false, "vertex blocks with half-precision values"},
    {Representation::Pca, "pca", false, false, false, "PCA of B at tau (paper Table 1)"},
    {Representation::LocalPca, "local-pca", false, false, false, "PCA per face region at tau"},
    {Representation::ActiveDense, "active-dense", false, false, false, "dense B, skipping columns with w_j = 0"},
    {Representation::Hss, "hss", true, false, true, "HSS P*H*Q with dense bases (paper 3.2)"},
    {Representation::HssBanded, "hss-banded", true, true, true, "HSS P*H*Q with banded bases (Irving 2011)"},
};
inline constexpr std::size_t kRepresentationCount = sizeof(kRepresentations) / sizeof(kRepresentations[0]);

/// The traits of r. O(1).
const RepresentationTraits& traits(Representation r);
inline const char* representationName(Representation r) { return traits(r).name; }
/// Every representation in table order.
std::vector<Representation> allRepresentations();
/// Every name in table order ("dense", "csr", ..., "hss-banded").
std::vector<std::string> representationNames();
/// The names of the representations with `cudaRuns`, joined: "dense, hss, hss-banded".
std::string cudaRepresentationNames();

/// The representation called `name`, or none.
std::optional<Representation> findRepresentation(const std::string& name);
/// The representation called `name`. Throws InvalidInput("makeOperator: unknown operator \"x\": expected one of
/// dense, csr, ...") — the wording facepack and faceplay have always printed for an unknown --repr / --only.
Representation parseRepresentation(const std::string& name);
/// The representation an operator implements (by its name()), or none for operators outside the table (tests).
std::optional<Representation> representationOf(const BlendshapeOperator& op);
/// Hss or HssBanded.
inline Representation hssRepresentation(bool banded) {
  return banded ? Representation::HssBanded : Representation::Hss;
}

}  // namespace fplay::core
