// gltf_quantize.h — KHR_mesh_quantization for the morph targets of a glTF file FacePlay wrote (gltfBytes with
// GltfWriteOptions::sparseTargets), as a pass over the file's bytes (like gltf-transform's quantize):
//
//   q = round(32767 d)   normalized SHORT, read back as d' = max(q / 32767, -1)   (glTF 2.0 §3.11; the reader decodes
//                        exactly this), so |d' − d| <= 1/65534 mesh units (ICT, cm: 0.15 µm)
//
// A target's sparse values are quantized when every component lies in [-1, 1] mesh units and every |d' − d| <=
// tolerance; other targets stay float (lossless). Its accessor becomes componentType SHORT, normalized, with
// min/max of the codes q (a normalized accessor's min/max hold its stored integers); the extension is listed as
// used and required when a target was quantized. Everything else — positions included — is kept: the dequantizing
// node transform KHR_mesh_quantization offers for positions is ignored on a skinned mesh (every rig with a jaw),
// and 16 bits over a head (ICT: 31.8 cm tall) step 4.8 µm, so
// positions stay float. The buffer is re-packed in bufferView order (each view 4-byte aligned); deterministic.
// Cost: one parse and one serialization of the file, O(size).
#pragma once
#include <cstdint>
#include <vector>

namespace fplay::core {

/// What quantizeMorphTargets did: targets quantized of all, and the largest |d' − d| over the quantized ones
/// (mesh units).
struct TargetQuantizationReport {
  int quantizedTargets = 0, targets = 0;
  double maxError = 0.0;
};

/// The GLB `glb` with its float sparse morph targets quantized (above). Throws InvalidInput for a tolerance that is
/// not finite and > 0, FileError when the bytes are no GLB tinygltf parses. Dense targets are left as they are.
std::vector<std::uint8_t> quantizeMorphTargets(const std::vector<std::uint8_t>& glb, float tolerance,
                                               TargetQuantizationReport* report = nullptr);

}  // namespace fplay::core
