// format_number.h — one printf-style number cell for reports and tables (facepack table, `--repr auto`'s reasons).
#pragma once

#include <cstdio>
#include <string>

namespace fplay::core {

/// `v` through the printf format `f` (one double conversion, e.g. "%.3g"), at most 63 characters.
inline std::string formatNumber(const char* f, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, f, v);
  return buf;
}

}  // namespace fplay::core
