// finite_number.h — a CLI11 check that refuses "nan", "inf" and other non-finite numbers (CLI11 parses them as
// doubles, and CLI::Range lets NaN through: NaN < min and NaN > max are both false).
#pragma once
#include <CLI/CLI.hpp>
#include <cmath>
#include <string>

namespace fplay::app {

inline CLI::Validator finiteNumber() {
  return CLI::Validator(
      [](std::string& s) -> std::string {
        double v = 0.0;
        if (!CLI::detail::lexical_cast(s, v)) return "expected a number, got \"" + s + "\"";
        if (!std::isfinite(v)) return "expected a finite number, got \"" + s + "\"";
        return std::string();
      },
      "FINITE");
}

}  // namespace fplay::app
