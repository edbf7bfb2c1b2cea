// enum_names.h — one name table per enum, used to print it, parse it, list the CLI choices and word the error for
// an unknown name (STYLE §5: list the accepted values).
//
//   inline constexpr EnumName<BandedMode> kBandedModeNames[] = {{BandedMode::None, "none"}, ...};
//   enumName(kBandedModeNames, m)                    → "none"
//   parseEnum(kBandedModeNames, "all", "--banded")   → BandedMode::All, or InvalidInput
//       "--banded: expected one of none, all, transfer, got \"x\""
//   enumNames(kBandedModeNames)                      → {"none", "all", "transfer"}
#pragma once
#include <cstddef>
#include <string>
#include <vector>

#include "core/error.h"

namespace fplay::core {

template <class E>
struct EnumName {
  E value;
  const char* name;
};

template <class E, std::size_t N>
std::vector<std::string> enumNames(const EnumName<E> (&table)[N]) {
  std::vector<std::string> out;
  for (const auto& e : table) out.emplace_back(e.name);
  return out;
}

template <class E, std::size_t N>
const char* enumName(const EnumName<E> (&table)[N], E value) {
  for (const auto& e : table)
    if (e.value == value) return e.name;
  FPLAY_ASSERT(false, "enum value missing from its name table");
  return "";
}

template <class E, std::size_t N>
E parseEnum(const EnumName<E> (&table)[N], const std::string& name, const std::string& what) {
  for (const auto& e : table)
    if (name == e.name) return e.value;
  std::string list;
  for (std::size_t i = 0; i < N; ++i) list += (i ? ", " : "") + std::string(table[i].name);
  throw InvalidInput(what + ": expected one of " + list + ", got \"" + name + "\"");
}

}  // namespace fplay::core
