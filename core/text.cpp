// text.cpp — see text.h.
#include "core/text.h"

#include <charconv>
#include <cmath>

namespace fplay::core {

namespace {
template <class T>
std::string describeNumber(T v) {
  if (std::isnan(v)) return "NaN";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  return std::string(buf, r.ptr);
}
}  // namespace

std::string describe(double v) { return describeNumber(v); }
std::string describe(float v) { return describeNumber(v); }

std::string toLower(std::string s) {
  for (char& c : s)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return s;
}

std::string quoted(const std::string& s) { return "\"" + s + "\""; }

std::string listNames(const std::vector<std::string>& names, std::size_t maxShown) {
  std::string s;
  for (std::size_t i = 0; i < names.size() && i < maxShown; ++i) s += (i ? ", " : "") + names[i];
  if (names.size() > maxShown) s += ", ... (" + std::to_string(names.size()) + " in all)";
  return s;
}

}  // namespace fplay::core
