// gltf_io.h — glTF 2.0 (.glb / .gltf) import and export of a Rig, via tinygltf (Khronos glTF 2.0 spec §3.7.2
// morph targets, §3.7.3 skins, §3.11 animations). The FacePlay rig schema (rules, jaw, identity, clip channels)
// lives in the root `extras.fplay` object; docs/rig-format.md documents it field by field.
//
// Import (docs/rig-format.md §3):
//   - extensions: KHR_mesh_quantization, EXT_meshopt_compression, KHR_draco_mesh_compression are decoded
//     (gltf_decode.h); a required extension FacePlay does not read is an InvalidInput naming it.
//   - every TRIANGLES primitive of every mesh instance is merged into one rig (vertices and triangles concatenated
//     in node order); the rig's targets are the targets of the mesh with the most, then the new names of the other
//     meshes (matched by name); a mesh whose primitives differ in target count is an InvalidInput naming them.
//   - node transforms (the whole hierarchy, TRS or matrix) are applied: n' = G n, d' = L d (no translation), the
//     winding reversed where det G < 0; the mesh node's G is kept in Rig::meshTransform.
//   - morph target POSITION accessors become the columns of B (3V x T, xyz interleaved); dense and sparse
//     accessors are both read. Missing targetNames give "target<j>".
//   - skin: the joint named in extras.fplay.jaw.joint, else the joint whose name contains "jaw"; s_v = the sum of
//     WEIGHTS_0 over the slots whose JOINTS_0 is that joint. Jaw hinge parameters come from extras.fplay.jaw. A
//     skin that does more than the jaw is kept as Rig::skin, its TRS animations as Rig::skeletalClips.
//   - the default weights are Rig::restPose; the first material's base colour is Rig::material; what is not used
//     is listed in Rig::unused.
//   - animations targeting the mesh node's `weights` become Clips (STEP / LINEAR / CUBICSPLINE). The glTF
//     output holds T weights per key; the clip keeps the primary targets' values as control values x (a rig
//     without extras gets allPrimaryRules, so every target is a control). extras.fplay.clips[i].channels, when
//     present, declares the clip's channels; a channel naming no control is an InvalidInput.
// Export (.glb: one buffer in the BIN chunk; .gltf: one base64 data-URI buffer; 0 errors and 0 warnings under the
// Khronos glTF-Validator):
//   - the mesh node's TRS from Rig::meshTransform (geometry in the node's space), the skin and skeletal clips, the
//     rest pose as mesh weights, the base colour as material 0.
//   - POSITION (with min/max), TEXCOORD_0, COLOR_0 (Rig::colors, VEC3 float), JOINTS_0/WEIGHTS_0 (jaw), indices
//     (UNSIGNED_INT), morph targets (POSITION deltas with min/max: dense, or with GltfWriteOptions::sparseTargets
//     sparse accessors holding the vertices whose delta is not exactly 0, lossless), identity modes (plain
//     accessors listed in extras.fplay.identity),
//     one animation per clip whose sampler output is w = f(x) for all T targets at each key (core::activate;
//     CUBICSPLINE tangents: exact for primaries, J_f · tangent by central differences for the others).
//   - every bufferView starts at a multiple of 4 bytes; accessor byteOffset is 0; the buffer is padded to 4.
// Clip files (saveGltfClips): the clips of a rig without its geometry, for animators who keep one rig file and many
// takes — a valid glTF 2.0 file whose one node and mesh carry the rig's name and target names (so a glTF tool binds
// the animations to the rig by name), extras.fplay holds the rig's name, controls, rules and "clipsOnly": true, the
// mesh is one degenerate placeholder triangle at the origin with T all-zero morph targets, and the animations are
// what saveGltf writes for those clips (w = f(x) per key) plus, for a rig with a skin, the clips' joint tracks on
// nodes named as the rig's skeleton (the placeholder's three vertices weighted to a "static" joint). loadGltfClips reads them; loadGltf refuses them.
// Clips only (loadGltfClips): extras.fplay, the primitive signature (T, target names), the rules and the animations;
// no vertex, index, morph-target, skin or identity accessor is decoded.
// Code: gltf_read.cpp (import, one function per phase), gltf_write.cpp (export), gltf_extras.h (extras ↔ JSON).
// Cost: linear in the file size; export O(V T + K T) for clips of K keys.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "core/bounded_read.h"
#include "core/progress.h"
#include "core/rig.h"

namespace fplay::core {

/// Current version of the extras.fplay schema written by saveGltf (readers accept versions <= this one).
constexpr int kRigSchemaVersion = 1;

/// Loads a .glb or .gltf (chosen by extension; `where` in messages is the path). Validates the result
/// (Rig::validate). Throws FileError (unreadable, truncated, not glTF) or InvalidInput (bad content: NaN/Inf in
/// an accessor, out-of-range indices, targetNames count mismatch, unknown clip channel, bad extras).
/// Untrusted files (docs/rig-format.md "Limits"): the JSON is checked before tinygltf parses it (nesting deeper than
/// 64, integers wider than their field, numbers beyond float: json_guard.h); buffer and image uris must resolve
/// inside the file's folder (confined_path.h; data: uris are fine); every accessor's count x element size is checked
/// against its bufferView without overflow before anything is allocated, and accessors without bufferView, V and T
/// are capped by `limits` (each refusal names the file, the accessor and the size).
Rig loadGltf(const std::string& path, const Progress& progress = Progress(), const ReadLimits& limits = ReadLimits());

/// Same, from bytes already in memory. binary: GLB container, else JSON text; baseDir resolves external URIs
/// (empty: only data: uris are accepted).
Rig loadGltfFromMemory(const std::vector<std::uint8_t>& bytes, bool binary, const std::string& where,
                       const std::string& baseDir = "", const Progress& progress = Progress(),
                       const ReadLimits& limits = ReadLimits());

/// The clips of a .glb or .gltf without loading the rig's geometry or B: each a control clip of the file's own rig
/// (channels name its controls; bind them to another rig with clip_binding.h). Validates what it reads: the
/// extras.fplay schema, the rules (validateRules), every animation accessor (sizes, finite values) and each clip
/// (Clip::validate). Throws FileError / InvalidInput like loadGltf; an empty vector when the file has no animation.
std::vector<Clip> loadGltfClips(const std::string& path);

/// Every animation of a .glb / .gltf, to bind to another rig (rig_animation.h): its control clips (loadGltfClips)
/// and its translation / rotation / scale channels on any node as skeletal clips whose track nodes index
/// `nodeNames` (the file's node names, "node<i>" when unnamed), so they bind to a rig's skeleton by name. Throws
/// like loadGltfClips, and InvalidInput for a bad TRS sampler (naming the animation and channel).
struct GltfAnimations {
  std::vector<Clip> clips;
  std::vector<SkeletalClip> skeletal;
  std::vector<std::string> nodeNames;
};
GltfAnimations loadGltfAnimations(const std::string& path);

/// A clip file for `rig` holding `clips` (control clips of rig, see above) and `skeletal` (joint tracks on rig.skin:
/// the file then carries the rig's skeleton nodes by name, with a placeholder skin, and each skeletal clip's TRS
/// channels in the animation of its name, so loadGltfAnimations binds them to the rig's joints by name). Throws
/// InvalidInput when a clip names a control the rig lacks or has no keys, or joint tracks are given for a rig
/// without a skin.
std::vector<std::uint8_t> gltfClipBytes(const Rig& rig, const std::vector<Clip>& clips, bool binary,
                                        const std::vector<SkeletalClip>& skeletal = {});
/// Writes gltfClipBytes to path (.glb or .gltf by extension) through writeFileAtomic.
void saveGltfClips(const Rig& rig, const std::vector<Clip>& clips, const std::string& path,
                   const std::vector<SkeletalClip>& skeletal = {});
/// True when path is a clip file (extras.fplay.clipsOnly); reads only the JSON of the file. Throws FileError when it
/// cannot be read or is not glTF.
bool isGltfClipFile(const std::string& path);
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
