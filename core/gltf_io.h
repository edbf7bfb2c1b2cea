// gltf_io.h — glTF 2.0 (.glb / .gltf) import and export of a Rig, via tinygltf (Khronos glTF 2.0 spec §3.7.2
// morph targets, §3.7.3 skins, §3.11 animations). The FacePlay rig schema (rules, jaw, identity, clip channels)
// lives in the root `extras.fplay` object; docs/rig-format.md documents it field by field.
//
// Import:
//   - every TRIANGLES primitive of every mesh whose morph-target signature (count + mesh.extras.targetNames)
//     equals that of the primitive with the most targets is merged into one rig (vertices and triangles are
//     concatenated in mesh/primitive order); primitives without targets are merged too, with zero deltas;
//     other signatures are ignored. Positions and deltas are taken in mesh space (node transforms ignored).
//   - morph target POSITION accessors become the columns of B (3V x T, xyz interleaved); dense and sparse
//     accessors are both read. Missing targetNames give "target<j>".
//   - skin: the joint named in extras.fplay.jaw.joint, else the joint whose name contains "jaw"; s_v = the sum of
//     WEIGHTS_0 over the slots whose JOINTS_0 is that joint. Jaw hinge parameters come from extras.fplay.jaw.
//   - animations targeting the mesh node's `weights` become Clips (STEP / LINEAR / CUBICSPLINE). The glTF
//     output holds T weights per key; the clip keeps the primary targets' values as control values x (a rig
//     without extras gets allPrimaryRules, so every target is a control). extras.fplay.clips[i].channels, when
//     present, declares the clip's channels; a channel naming no control is an InvalidInput.
// Export (.glb: one buffer in the BIN chunk; .gltf: one base64 data-URI buffer):
//   - POSITION (with min/max), TEXCOORD_0, COLOR_0 (Rig::colors, VEC3 float), JOINTS_0/WEIGHTS_0 (jaw), indices
//     (UNSIGNED_INT), morph targets (POSITION deltas with min/max: dense, or with GltfWriteOptions::sparseTargets
//     sparse accessors holding the vertices whose delta is not exactly 0, lossless), identity modes (plain accessors listed in extras.fplay.identity),
//     one animation per clip whose sampler output is w = f(x) for all T targets at each key (core::activate;
//     CUBICSPLINE tangents: exact for primaries, J_f · tangent by central differences for the others).
//   - every bufferView starts at a multiple of 4 bytes; accessor byteOffset is 0; the buffer is padded to 4.
// Clips only (loadGltfClips): extras.fplay, the primitive signature (T, target names), the rules and the animations;
// no vertex, index, morph-target, skin or identity accessor is decoded.
// Code: gltf_read.cpp (import, one function per phase), gltf_write.cpp (export), gltf_extras.h (extras ↔ JSON).
// Cost: linear in the file size; export O(V T + K T) for clips of K keys.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/progress.h"
#include "core/rig.h"

namespace fplay::core {

/// Current version of the extras.fplay schema written by saveGltf (readers accept versions <= this one).
constexpr int kRigSchemaVersion = 1;

/// Loads a .glb or .gltf (chosen by extension; `where` in messages is the path). Validates the result
/// (Rig::validate). Throws FileError (unreadable, truncated, not glTF) or InvalidInput (bad content: NaN/Inf in
/// an accessor, out-of-range indices, targetNames count mismatch, unknown clip channel, bad extras).
Rig loadGltf(const std::string& path, const Progress& progress = Progress());

/// Same, from bytes already in memory. binary: GLB container, else JSON text; baseDir resolves external URIs.
Rig loadGltfFromMemory(const std::vector<std::uint8_t>& bytes, bool binary, const std::string& where,
                       const std::string& baseDir = "", const Progress& progress = Progress());

/// The clips of a .glb or .gltf without loading the rig's geometry or B: each a control clip of the file's own rig
/// (channels name its controls; bind them to another rig with clip_binding.h). Validates what it reads: the
/// extras.fplay schema, the rules (validateRules), every animation accessor (sizes, finite values) and each clip
/// (Clip::validate). Throws FileError / InvalidInput like loadGltf; an empty vector when the file has no animation.
std::vector<Clip> loadGltfClips(const std::string& path);

struct GltfWriteOptions {
  /// Morph targets as sparse accessors (no base bufferView; UNSIGNED_SHORT indices when V <= 65536), lossless. ICT
  /// (57 targets) goes from 18.3 MB of dense targets to the ~40% of (vertex, target) pairs that move.
  bool sparseTargets = false;
};

/// The file saveGltf would write: GLB bytes (binary) or glTF JSON text with an embedded buffer.
std::vector<std::uint8_t> gltfBytes(const Rig& rig, bool binary, const GltfWriteOptions& options = {});

/// Writes `rig` to path (.glb or .gltf by extension) through writeFileAtomic. Throws InvalidInput when the rig
/// fails validate(), FileError when the extension is neither or the write fails.
void saveGltf(const Rig& rig, const std::string& path, const GltfWriteOptions& options = {});

}  // namespace fplay::core
