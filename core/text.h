// text.h — the small string helpers every error message and name lookup uses (one copy each):
//   describe(v)        a number as messages print it: "NaN", "inf", "-inf", else the shortest round-trip form
//   toLower(s)         ASCII lower case (file extensions, case-insensitive names)
//   quoted(s)          "\"s\""
//   listNames(names)   "a, b, c" (at most maxShown, then ", ... (N in all)")
#pragma once
#include <string>
#include <vector>

namespace fplay::core {

std::string describe(double v);
std::string describe(float v);  ///< shortest form that round-trips as a float (0.1f → "0.1")
std::string toLower(std::string s);
std::string quoted(const std::string& s);
/// The same for a non-const string: without it, a call quoted(s) on a non-const std::string in a file that sees
/// <iomanip> (which <filesystem>, nlohmann/json.hpp and the precompiled headers bring in) finds std::quoted by
/// argument-dependent lookup as the better match and does not compile.
inline std::string quoted(std::string& s) { return quoted(static_cast<const std::string&>(s)); }
std::string listNames(const std::vector<std::string>& names, std::size_t maxShown = 12);

}  // namespace fplay::core
