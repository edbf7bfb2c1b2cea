// json_guard.cpp — the JSON pre-pass (json_guard.h): an iterative tokenizer (RFC 8259) with an explicit stack.
#include "core/json_guard.h"

#include <cstdlib>
#include <cstring>
#include <limits>

#include <nlohmann/json.hpp>

#include "core/bounded_read.h"
#include "core/error.h"
#include "core/text.h"

namespace fplay::core {

namespace {

/// One open array or object: its current key (objects) or element index (arrays).
struct Frame {
  bool object = false;
  std::string_view key;
  std::size_t index = 0;
};

enum class Kind { Container, String, Number, Literal };

/// Walks the text and calls visit(stack, begin, end, kind) for every value: containers when they open (end = begin),
/// scalars once read. visit returns true to stop. Returns when the text ends, stops being JSON, or visit stops it.
template <class Visit>
void scanJson(std::string_view t, Visit&& visit) {
  const char* const s = t.data();
  const std::size_t n = t.size();
  std::size_t i = 0;
  if (n >= 3 && std::memcmp(s, "\xEF\xBB\xBF", 3) == 0) i = 3;  // nlohmann accepts a UTF-8 byte-order mark
  std::vector<Frame> stack;
  auto skipWs = [&] {
    while (i < n && (s[i] == ' ' || s[i] == '\t' || s[i] == '\n' || s[i] == '\r')) ++i;
  };
  // end of the string starting at s[at] == '"' (one past the closing quote), or npos
  auto stringEnd = [&](std::size_t at) -> std::size_t {
    std::size_t p = at + 1;
    for (;;) {
      const void* q = p < n ? std::memchr(s + p, '"', n - p) : nullptr;
      if (!q) return std::string_view::npos;
      const std::size_t qi = static_cast<std::size_t>(static_cast<const char*>(q) - s);
      std::size_t bs = 0;
      while (qi - bs > at + 1 && s[qi - bs - 1] == '\\') ++bs;
      if (bs % 2 == 0) return qi + 1;
      p = qi + 1;
    }
  };
  auto digits = [&](std::size_t& p) {
    const std::size_t from = p;
    while (p < n && s[p] >= '0' && s[p] <= '9') ++p;
    return p > from;
  };
  // state: expecting a value (after '[', ',' in an array, ':' or at the top)
  bool expectValue = true;
  for (;;) {
    skipWs();
    if (i >= n) return;
    if (expectValue) {
      const std::size_t begin = i;
      const char c = s[i];
      if (c == '{' || c == '[') {
        if (visit(stack, begin, begin, Kind::Container)) return;
        stack.push_back(Frame{c == '{', {}, 0});
        ++i;
        skipWs();
        if (i < n && s[i] == (c == '{' ? '}' : ']')) {  // empty container
          ++i;
          stack.pop_back();
          expectValue = false;
          if (stack.empty()) return;
          continue;
        }
        if (c == '{') {  // first key
          if (i >= n || s[i] != '"') return;
          const std::size_t e = stringEnd(i);
          if (e == std::string_view::npos) return;
          stack.back().key = std::string_view(s + i + 1, e - i - 2);
          i = e;
          skipWs();
          if (i >= n || s[i] != ':') return;
          ++i;
        }
        continue;  // expectValue stays true
      }
      if (c == '"') {
        const std::size_t e = stringEnd(i);
        if (e == std::string_view::npos) return;
        i = e;
        if (visit(stack, begin, i, Kind::String)) return;
      } else if (c == '-' || (c >= '0' && c <= '9')) {
        std::size_t p = i + (c == '-' ? 1 : 0);
        if (p < n && s[p] == '0') {
          ++p;
        } else if (!digits(p)) {
          return;
        }
        if (p < n && s[p] == '.') {
          ++p;
          if (!digits(p)) return;
        }
        if (p < n && (s[p] == 'e' || s[p] == 'E')) {
          ++p;
          if (p < n && (s[p] == '+' || s[p] == '-')) ++p;
          if (!digits(p)) return;
        }
        i = p;
        if (visit(stack, begin, i, Kind::Number)) return;
      } else {
        bool lit = false;
        for (const char* w : {"true", "false", "null"}) {
          const std::size_t len = std::strlen(w);
          if (n - i >= len && std::memcmp(s + i, w, len) == 0) {
            i += len;
            lit = true;
            break;
          }
        }
        if (!lit) return;
        if (visit(stack, begin, i, Kind::Literal)) return;
      }
      expectValue = false;
      if (stack.empty()) return;  // the whole document was one scalar
      continue;
    }
    // after a value inside a container: ',' or the closing bracket
    Frame& f = stack.back();
    const char c = s[i];
    if (c == ',') {
      ++i;
      if (f.object) {
        skipWs();
        if (i >= n || s[i] != '"') return;
        const std::size_t e = stringEnd(i);
        if (e == std::string_view::npos) return;
        f.key = std::string_view(s + i + 1, e - i - 2);
        i = e;
        skipWs();
        if (i >= n || s[i] != ':') return;
        ++i;
      } else {
        ++f.index;
      }
      expectValue = true;
      continue;
    }
    if (c == (f.object ? '}' : ']')) {
      ++i;
      stack.pop_back();
      if (stack.empty()) return;
      continue;
    }
    return;  // not JSON: the parser reports it
  }
}

bool isWideField(const std::vector<Frame>& stack, const JsonGuard& g) {
  if (g.wideFields.empty() || stack.size() != 3 || !stack[0].object || stack[1].object || !stack[2].object)
    return false;
  for (const auto& [array, key] : g.wideFields)
    if (stack[0].key == array && stack[2].key == key) return true;
  return false;
}

}  // namespace

TextPosition textPosition(std::string_view text, std::size_t offset) {
  TextPosition p;
  if (offset > text.size()) offset = text.size();
  for (std::size_t i = 0; i < offset; ++i) {
    if (text[i] == '\n') {
      ++p.line;
      p.column = 1;
    } else {
      ++p.column;
    }
  }
  return p;
}

nlohmann::json parseCheckedJson(std::string_view text, const std::string& where, const std::string& what,
                                const JsonGuard& guard) {
  checkJsonText(text, where, guard);
  try {
    return nlohmann::json::parse(text.begin(), text.end());
  } catch (const nlohmann::json::parse_error& e) {
    throw FileError(where + ": not a JSON " + what + ": " + e.what());
  }
}

std::string lineColumn(const TextPosition& p) {
  return "line " + std::to_string(p.line) + ", column " + std::to_string(p.column);
}

void checkJsonText(std::string_view text, const std::string& where, const JsonGuard& guard) {
  auto fail = [&](std::size_t at, const std::string& what) {
    return FileError(where + ": " + lineColumn(textPosition(text, at)) + ": " + what);
  };
  scanJson(text, [&](const std::vector<Frame>& stack, std::size_t b, std::size_t e, Kind kind) {
    if (kind == Kind::Container) {
      if (static_cast<int>(stack.size()) >= guard.maxDepth)
        throw fail(b, "JSON nested deeper than " + std::to_string(guard.maxDepth) + " levels (refused before parsing)");
      return false;
    }
    if (kind != Kind::Number) return false;
    const std::string_view lit = text.substr(b, e - b);
    const bool integer = lit.find_first_of(".eE") == std::string_view::npos;
    if (integer) {
      if (isWideField(stack, guard)) return false;  // size_t in the reader; beyond 2^64 the parser says it is no integer
      const bool neg = lit[0] == '-';
      const std::string_view mag = lit.substr(neg ? 1 : 0);
      // |v| ≤ 2^31 − 1 (2^31 when negative); 10 digits at most, so compare as numbers only then
      bool fits = mag.size() < 10;
      if (mag.size() == 10) {
        const unsigned long long v = std::strtoull(std::string(mag).c_str(), nullptr, 10);
        fits = v <= (neg ? 2147483648ull : 2147483647ull);
      }
      if (!fits)
        throw fail(b, "integer " + std::string(lit) + " is outside the 32-bit range [-2147483648, 2147483647]");
      return false;
    }
    const double v = std::strtod(std::string(lit).c_str(), nullptr);  // ±HUGE_VAL on overflow
    if (!fitsFloat(v))
      throw fail(b, "number " + std::string(lit) + " is outside the float range (|x| <= " +
                        describe(std::numeric_limits<float>::max()) + ")");
    return false;
  });
}

std::optional<TextPosition> jsonValuePosition(std::string_view text, const std::vector<std::string>& path) {
  std::optional<std::size_t> found;
  scanJson(text, [&](const std::vector<Frame>& stack, std::size_t b, std::size_t, Kind) {
    if (stack.size() != path.size()) return false;
    for (std::size_t k = 0; k < stack.size(); ++k) {
      const Frame& f = stack[k];
      if (f.object ? f.key != path[k] : std::to_string(f.index) != path[k]) return false;
    }
    found = b;
    return true;
  });
  if (!found) return std::nullopt;
  return textPosition(text, *found);
}

}  // namespace fplay::core
