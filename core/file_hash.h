// file_hash.h — the identity of a file's content: xxhash64 (seed 0) of its bytes, read in 1 MiB chunks. A review
// records it for each .hss blob it compares (review_results.h), so a resumed or summarized review can tell a
// re-compressed blob from the one the answers were given on. Cost: one sequential read of the file.
#pragma once
#include <cstdint>
#include <string>

namespace fplay::core {

/// Throws FileError("<path>: cannot open: ...") / read errors naming the path.
std::uint64_t fileHash64(const std::string& path);

/// 16 lower-case hex digits.
std::string hex64(std::uint64_t v);

}  // namespace fplay::core
