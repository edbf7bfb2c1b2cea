// gltf_decode.h — the glTF extensions FacePlay reads, turned into plain glTF before import (gltf_read.cpp), so the
// accessor reader only ever sees uncompressed bufferViews:
//   KHR_mesh_quantization       nothing to decode: integer / normalized attributes (positions, morph deltas, UVs)
//                               are read by the accessor reader; the dequantization is the node transform
//                               (gltf_read.cpp applies node transforms)
//   EXT_meshopt_compression     bufferView.extensions.EXT_meshopt_compression {buffer, byteOffset, byteLength,
//                               byteStride, count, mode ATTRIBUTES | TRIANGLES | INDICES, filter NONE | OCTAHEDRAL |
//                               QUATERNION | EXPONENTIAL} → decoded by libmeshoptimizer (meshopt_decodeVertexBuffer /
//                               IndexBuffer / IndexSequence, then the filter) into a new buffer the view points at
//   KHR_draco_mesh_compression  primitive.extensions.KHR_draco_mesh_compression {bufferView, attributes: {NAME: id}}
//                               → decoded by libdraco; each listed attribute's accessor (and indices) is rewritten
//                               as FLOAT (UNSIGNED_INT indices) over a new buffer. Morph targets stay uncompressed
//                               (the extension's rule) and must match the decoded vertex count.
// Any other extension in extensionsRequired is refused naming it (prepareForTinygltf); extensions that are only used (not required) are
// ignored and listed (the rig's `unused` list: facepack info and the player show it).
// Cost: linear in the compressed data; one decoded copy of each compressed view or primitive.
#pragma once
#include <tiny_gltf.h>

#include <cstdint>
#include <string>
#include <vector>

namespace fplay::core {

/// The extensions the reader decodes or understands: KHR_mesh_quantization, EXT_meshopt_compression,
/// KHR_draco_mesh_compression.
const std::vector<std::string>& readableGltfExtensions();

/// What tinygltf must not see, done on the file's JSON before it parses it (files that mention neither
/// extensionsRequired, EXT_meshopt_compression nor KHR_draco_mesh_compression come back unchanged, unparsed):
///  - a required extension FacePlay does not read is refused: InvalidInput "<where>: extensionsRequired: FacePlay
///    does not read extension "X" (it reads: …)" (before tinygltf, whose own message would be about the buffers);
///  - a meshopt fallback buffer (EXT_meshopt_compression.fallback: true, no uri) holds no bytes, which tinygltf
///    rejects ("invalid byteLength" in a GLB, "uri is missing" in a .gltf): it becomes a 1-byte data URI (nothing
///    reads it: every view on it is decoded from its compressed buffer);
///  - a Draco primitive's extension object is renamed so that tinygltf never sees it (Debian's tinygltf decodes
///    Draco itself, or not, depending on whether libdraco was loaded before it), and its index accessor, which
///    has no bufferView until decoded and which tinygltf rejects ("invalid bufferView"), is moved into it;
///    decodeGltfExtensions decodes it.
std::vector<std::uint8_t> prepareForTinygltf(std::vector<std::uint8_t> bytes, bool binary,
                                             const std::string& where);

/// Decodes meshopt views and Draco primitives in place (InvalidInput naming
/// the bufferView / mesh primitive and the decoder's message on corrupt data). Appends to `unused` one line per
/// used-but-unread extension.
void decodeGltfExtensions(tinygltf::Model& m, const std::string& where, std::vector<std::string>& unused);

}  // namespace fplay::core
