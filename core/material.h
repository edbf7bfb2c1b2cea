// material.h — the rig's surface: its materials (glTF pbrMetallicRoughness base colour, base colour texture on
// TEXCOORD_0, alphaMode, doubleSided), the triangle range each material covers (one range per glTF primitive the
// reader merged, in the merged order), and the decoded textures. Read by gltf_read (every primitive's material),
// drawn by render/ (one draw per range: albedo = COLOR_0 · baseColorFactor · texture(uv)), written back by
// gltf_write (one primitive per range over the shared vertex accessors; images embedded in the buffer).
#pragma once
#include <Eigen/Core>
#include <cstdint>
#include <string>
#include <vector>

namespace fplay::core {

/// A decoded texture: its image as 8-bit RGBA rows (row 0 = the image's top row = v 0) and the glTF sampler.
struct Texture {
  std::string name;                   ///< the glTF texture's name (else its image's)
  std::string mimeType;               ///< "image/png" or "image/jpeg": what `encoded` is
  std::vector<std::uint8_t> encoded;  ///< the image file's bytes as read (written back unchanged)
  int width = 0, height = 0;
  std::vector<std::uint8_t> rgba;     ///< width x height x 4 bytes
  /// glTF sampler values (10497 REPEAT, 33071 CLAMP_TO_EDGE, 33648 MIRRORED_REPEAT; filters 9728 NEAREST, 9729
  /// LINEAR, 9984..9987 mipmapped; -1 = unset, drawn as LINEAR / LINEAR_MIPMAP_LINEAR)
  int wrapS = 10497, wrapT = 10497, magFilter = -1, minFilter = -1;
};

/// One glTF material as FacePlay draws it.
struct Material {
  std::string name;
  Eigen::Vector4f baseColor = Eigen::Vector4f::Ones();  ///< pbrMetallicRoughness.baseColorFactor, RGBA in [0, 1]
  int baseColorTexture = -1;                            ///< index into Surface::textures, -1 = none
  std::string alphaMode = "OPAQUE";                     ///< OPAQUE, MASK or BLEND (kept; drawn opaque)
  float alphaCutoff = 0.5f;
  bool doubleSided = false;  ///< kept (FacePlay draws both sides of every triangle)
};

/// Triangles [firstTriangle, firstTriangle + nTriangles) drawn with materials[material] (-1: no material, the
/// player's skin colour or the vertex colours).
struct MaterialRange {
  int firstTriangle = 0, nTriangles = 0;
  int material = -1;
};

/// The materials of a rig. Empty (no materials, no ranges): the mesh has no material. Otherwise the ranges cover
/// the triangles in order without gaps.
struct Surface {
  std::vector<Material> materials;
  std::vector<MaterialRange> ranges;
  std::vector<Texture> textures;
  bool empty() const { return materials.empty(); }
  /// One material over all nTriangles triangles.
  static Surface single(const Material& m, int nTriangles);
};

/// Checks the surface against a mesh of V vertices, F triangles and uvRows texture coordinates: ranges in order
/// covering [0, F), material and texture indices in range, base colours in [0, 1], texture sizes, alphaMode, UVs
/// present where a material has a texture. Throws InvalidInput naming `where`, the element and the value.
void validateSurface(const Surface& s, long V, long F, long uvRows, const std::string& where);

}  // namespace fplay::core
