// representation.cpp — lookups in the representation table (representation.h).
#include "core/representation.h"

#include "core/blendshape_operator.h"
#include "core/error.h"
#include "core/text.h"

namespace fplay::core {

namespace {
constexpr bool tableInEnumOrder() {
  for (std::size_t i = 0; i < kRepresentationCount; ++i)
    if (static_cast<std::size_t>(kRepresentations[i].id) != i) return false;
  return true;
}
static_assert(tableInEnumOrder(), "kRepresentations must list the enum values in order");
}  // namespace

const RepresentationTraits& traits(Representation r) {
  const auto i = static_cast<std::size_t>(r);
  FPLAY_ASSERT(i < kRepresentationCount, "Representation value outside the table");
  return kRepresentations[i];
}

std::vector<Representation> allRepresentations() {
  std::vector<Representation> out;
  for (const auto& t : kRepresentations) out.push_back(t.id);
  return out;
}

std::vector<std::string> representationNames() {
  std::vector<std::string> out;
  for (const auto& t : kRepresentations) out.emplace_back(t.name);
  return out;
}

std::string cudaRepresentationNames() {
  std::vector<std::string> names;
  for (const auto& t : kRepresentations)
    if (t.cudaRuns) names.emplace_back(t.name);
  return listNames(names);
}

std::optional<Representation> findRepresentation(const std::string& name) {
  for (const auto& t : kRepresentations)
    if (name == t.name) return t.id;
  return std::nullopt;
}

Representation parseRepresentation(const std::string& name) {
  if (const auto r = findRepresentation(name)) return *r;
  throw InvalidInput("makeOperator: unknown operator " + quoted(name) + ": expected one of " +
                     listNames(representationNames()));
}

std::optional<Representation> representationOf(const BlendshapeOperator& op) { return findRepresentation(op.name()); }

}  // namespace fplay::core
