// bounded_read.cpp — ReadLimits::validate (the rest of bounded_read.h is inline).
#include "core/bounded_read.h"

#include "core/error.h"

namespace fplay::core {

void ReadLimits::validate(const std::string& what) const {
  constexpr std::size_t kMost = 1'000'000'000;
  if (maxVertices < 1 || maxVertices > kMost)
    throw InvalidInput(what + ": max vertices: expected 1.." + std::to_string(kMost) + ", got " +
                       std::to_string(maxVertices));
  if (maxTargets < 1 || maxTargets > kMost)
    throw InvalidInput(what + ": max targets: expected 1.." + std::to_string(kMost) + ", got " +
                       std::to_string(maxTargets));
  const auto bytes = checkedMul(maxVertices, maxTargets);
  if (!bytes || !checkedMul(*bytes, 12))
    throw InvalidInput(what + ": max vertices x max targets: " + std::to_string(maxVertices) + " x " +
                       std::to_string(maxTargets) + " overflows the byte count of B (12 V T)");
}

}  // namespace fplay::core
