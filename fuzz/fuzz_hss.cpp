// fuzz_hss.cpp — the .hss loader (core/hss_blob.h) on bytes from memory, then one matvec on what it accepts (a blob
// that passes validation must be safe to sweep). Built twice: fuzz_hss as is, and fuzz_hss_structure with
// FPLAY_FUZZ_FIX_CHECKSUMS, which recomputes every section and header checksum of the mutated bytes first, so
// mutations get past the checksums to the header, section-table and structure checks (docs/hss-blob.md).
#include <xxhash.h>

#include <cstring>
#include <vector>

#include "core/hss_blob.h"
#include "core/hss_matvec.h"
#include "fuzz/fuzz_harness.h"

namespace {
[[maybe_unused]] void fixChecksums(std::vector<std::uint8_t>& b) {
  if (b.size() < 256) return;
  for (std::size_t s = 0; s < 4; ++s) {
    std::uint64_t off = 0, size = 0;
    std::memcpy(&off, b.data() + 88 + 32 * s, 8);
    std::memcpy(&size, b.data() + 88 + 32 * s + 8, 8);
    if (off > b.size() || size > b.size() - off) continue;
    const std::uint64_t h = XXH64(b.data() + off, size, 0);
    std::memcpy(b.data() + 88 + 32 * s + 16, &h, 8);
  }
  const std::uint64_t h = XXH64(b.data(), 216, 0);
  std::memcpy(b.data() + 216, &h, 8);
}
}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return fplay::fuzz::runHarness([&] {
    std::vector<std::uint8_t> b(data, data + size);
#ifdef FPLAY_FUZZ_FIX_CHECKSUMS
    fixChecksums(b);
#endif
    const fplay::core::HssBlob blob = fplay::core::loadHssBlobFromMemory(b.data(), b.size(), "fuzz.hss");
    if (blob.H.nCols > 4096 || blob.H.nRows > 3 * 100'000) return;  // keep runs fast; validation is what is fuzzed
    std::vector<float> x(static_cast<std::size_t>(blob.H.nCols), 1.0f), y(static_cast<std::size_t>(blob.H.nRows));
    fplay::core::hssMatvec(blob.H, x.data(), 1, y.data());
  });
}
