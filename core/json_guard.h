// json_guard.h — one pass over JSON text before a parser builds a tree from it (tinygltf, nlohmann-json), so that
// input the parsers or our readers would mishandle is refused with its line and column:
//   - nesting deeper than maxDepth (tinygltf converts JSON to its Value type recursively, and so do dump() and our
//     extras reader: 50,000 nested arrays overflow the stack),
//   - integer literals outside the 32-bit int range (tinygltf reads indices, enums and every extras integer into an
//     int by truncation: 2^32 + 1 would become 1), except in `wideFields` (sizes it reads as size_t),
//   - numbers outside the float range (|x| > FLT_MAX; values end up as float, where the conversion is undefined).
// It also finds the line and column of a value by its path, for messages about values checked after parsing.
// Lenient where the parser is strict: text that is not JSON stops the pass and is left to the parser's own error
// (which then fails at or before that point, so nothing deeper is ever built). Cost: one pass, O(bytes); strings
// are skipped with memchr.
#pragma once
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include <nlohmann/json_fwd.hpp>

namespace fplay::core {

struct JsonGuard {
  int maxDepth = 64;  ///< most nested arrays/objects (the document's root object counts as 1)
  /// Fields whose integers may be anything below 2^64: (a top-level array, a key of its elements), e.g.
  /// {"accessors", "count"} accepts `accessors[i].count`. Every other integer must fit a 32-bit int.
  std::vector<std::pair<std::string, std::string>> wideFields;
};

/// 1-based line and column (in bytes) of a byte offset.
struct TextPosition {
  std::size_t line = 1, column = 1;
};
TextPosition textPosition(std::string_view text, std::size_t offset);
/// "line L, column C".
std::string lineColumn(const TextPosition& p);

/// Throws FileError("<where>: line L, column C: JSON nested deeper than 64 levels" / "integer 4294967297 is outside
/// the 32-bit range" / "number 1e+300 is outside the float range") for the first offending value.
void checkJsonText(std::string_view text, const std::string& where, const JsonGuard& guard = JsonGuard());

/// The one parse of JSON text from a file (clip JSON, pose, script, review poses, a glTF's JSON when it is read
/// without tinygltf): checkJsonText(text, where, guard) first, then nlohmann's parser. Throws FileError
/// "<where>: line L, column C: ..." (the guard) or "<where>: not a JSON <what>: <the parser's message>".
nlohmann::json parseCheckedJson(std::string_view text, const std::string& where, const std::string& what,
                                const JsonGuard& guard = JsonGuard());

/// Where the value at `path` starts (object keys and decimal array indices from the root: {"controls", "jawOpen"});
/// nullopt when there is no such value (keys are compared as written, escapes undecoded).
std::optional<TextPosition> jsonValuePosition(std::string_view text, const std::vector<std::string>& path);

}  // namespace fplay::core
