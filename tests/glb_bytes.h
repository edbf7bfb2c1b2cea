// glb_bytes.h — reading the JSON chunk of a FacePlay-exported .glb and finding where an accessor element's bytes
// are, so tests can poke bad values (NaN, out-of-range indices) into otherwise valid files.
#pragma once
#include <cstdint>
#include <cstring>
#include <nlohmann/json.hpp>
#include <vector>

namespace fplay::test {

struct Glb {
  nlohmann::json j;               ///< the JSON chunk
  std::vector<std::uint8_t> bin;  ///< the BIN chunk's data
  size_t binOffset = 0;           ///< where the BIN chunk's data starts in the file
};

/// Splits a GLB (12-byte header, JSON chunk, BIN chunk) into its JSON and BIN data.
inline Glb splitGlb(const std::vector<std::uint8_t>& bytes) {
  Glb g;
  std::uint32_t jsonLen;
  std::memcpy(&jsonLen, bytes.data() + 12, 4);
  g.j = nlohmann::json::parse(bytes.begin() + 20, bytes.begin() + 20 + jsonLen);
  g.binOffset = 20 + jsonLen + 8;
  g.bin.assign(bytes.begin() + static_cast<long>(g.binOffset), bytes.end());
  return g;
}

/// Byte offset in the file of element `e` of accessor `a` (tightly packed, as FacePlay exports).
inline size_t elementOffset(const Glb& g, int a, size_t e, size_t elemBytes) {
  const auto& acc = g.j["accessors"][static_cast<size_t>(a)];
  const auto& bv = g.j["bufferViews"][acc["bufferView"].get<size_t>()];
  return g.binOffset + bv.value("byteOffset", size_t(0)) + acc.value("byteOffset", size_t(0)) + e * elemBytes;
}

/// Overwrites element `e` (component c) of FLOAT accessor `a` with v.
inline void pokeFloat(std::vector<std::uint8_t>& bytes, const Glb& g, int a, size_t e, size_t components, size_t c,
                      float v) {
  std::memcpy(bytes.data() + elementOffset(g, a, e, 4 * components) + 4 * c, &v, 4);
}

}  // namespace fplay::test
