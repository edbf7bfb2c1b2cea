// hss_blob.h — the versioned little-endian `.hss` file: header (magic, version, options, τ, rig fingerprint),
// permutations p and q, node table, arena of float32 generators; an xxhash64 checksum per section.
// Layout and field list: docs/hss-blob.md. Loading memory-maps the file and validates everything; the returned
// HssMatrix's arena points into the mapping (no copy). Same input and options → byte-identical file.
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>

#include "core/hss_build.h"
#include "core/hss_matrix.h"
#include "core/rig.h"

namespace fplay::core {

/// Identifies the rig a blob was made from: V, T and a hash of n and B (xxhash64 of their float bytes).
struct RigFingerprint {
  std::uint32_t nVertices = 0;
  std::uint32_t nTargets = 0;
  std::uint64_t hash = 0;
  bool operator==(const RigFingerprint& o) const {
    return nVertices == o.nVertices && nTargets == o.nTargets && hash == o.hash;
  }
  bool operator!=(const RigFingerprint& o) const { return !(*this == o); }
};
RigFingerprint fingerprint(const Rig& rig);
RigFingerprint fingerprint(const Positions& n, const Eigen::MatrixXf& B);

/// The error budget a blob was compressed to (facepack compress --rel-error / --max-error-mm) and what it met,
/// measured against the rig's B when it was written (format version 2; a version-1 blob has none).
///   relative error  ‖B − P H Q‖_F / ‖B‖_F;  max vertex error  max_v max_j ‖(B − PHQ)(v, j)‖ (report.h), mesh units
/// The one budget rule (ErrorBudget::met for a blob's record, HssBudget::metBy for the search, hss_budget.h): every
/// limit that is set (> 0) holds for its measured value.
inline bool meetsErrorLimits(double relativeLimit, double maxVertexLimit, double relativeError, double maxVertexError) {
  return (relativeLimit <= 0 || relativeError <= relativeLimit) && (maxVertexLimit <= 0 || maxVertexError <= maxVertexLimit);
}

struct ErrorBudget {
  float relativeError = 0;      ///< the limit asked for (0 = none)
  float maxVertexError = 0;     ///< the limit asked for, mesh units (0 = none)
  float metRelativeError = 0;   ///< measured
  float metMaxVertexError = 0;  ///< measured, mesh units
  float mmPerMeshUnit = 0;      ///< mm per mesh unit the mm limit was converted with (0 = unknown / not in mm)
  /// Both limits (where set) hold for the measured values.
  bool met() const { return meetsErrorLimits(relativeError, maxVertexError, metRelativeError, metMaxVertexError); }
};

struct HssBlob {
  HssMatrix H;
  HssOptions options;        ///< the options it was built with (τ, levels, banded mode, reorder method)
  RigFingerprint rig;
  std::uint32_t version = 0;
  std::optional<ErrorBudget> budget;  ///< versions 2, 3, 4 (flag): the budget record; version 1: none
};

/// Writes atomically (file_io.h). Throws FileError naming the path; InvalidInput (nothing written) when H fails
/// validateHssBlob or its size disagrees with the fingerprint. The file is the oldest format version that holds
/// what it records (hss-blob.md), so files without the newer fields stay byte-identical to earlier builds': version
/// 1 (no budget, fp32), 2 (+ the budget record), 3 (+ half-precision blocks), 4 (+ options.globalTau > 0, the
/// global truncation the matrix was built with). A budget with a negative or non-finite field, or an
/// options.globalTau outside [0, 1) → InvalidInput naming the path and field.
void saveHssBlob(const std::string& path, const HssMatrix& H, const HssOptions& options, const RigFingerprint& rig,
                 const ErrorBudget* budget = nullptr);

/// Maps and validates (versions 1 to 4; version 4 sets options.globalTau, else it is 0). Throws FileError naming the path and what is wrong: bad magic, unsupported version,
/// truncated (expected N bytes, got M), checksum mismatch in section S, inconsistent node table, ...
/// A FIFO, device or other non-regular file is refused without blocking. Every count in the file is checked against
/// the file's size before anything is allocated, and validateHssBlob passes before the blob is returned.
HssBlob loadHssBlob(const std::string& path);

/// Same from bytes in memory (copied once into 64-byte aligned storage the blob keeps; `where` names it in messages).
HssBlob loadHssBlobFromMemory(const std::uint8_t* data, std::size_t size, const std::string& where);

/// The structural checks of a decoded blob, in one place for every loader and version (docs/hss-blob.md
/// "Validated"): HssMatrix::validate() (the whole node table against the header: levels, parents and children,
/// row and column ranges, every block inside the arena without overflow, ranks against block sizes, p and q
/// permutations), the header's banded flag against the nodes, and a finite arena. Throws InvalidInput
/// ("inconsistent node table: HssMatrix node 3 D: ...", "arena: expected finite values, got NaN at float 17").
/// A blob that passes is safe for every sweep (hss_matvec.h, hss_flat.h, the GPU evaluators).
void validateHssBlob(const HssBlob& blob, bool headerBanded);

/// Loads and also checks the fingerprint against `rig`; throws FileError("<path>: made for another rig: ...").
HssBlob loadHssBlobFor(const std::string& path, const Rig& rig);

}  // namespace fplay::core
