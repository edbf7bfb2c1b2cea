// mesh_unit.cpp — the readout unit of a rig (mesh_unit.h).
#include "core/mesh_unit.h"

#include "core/error.h"
#include "core/text.h"

namespace fplay::core {
namespace {

bool startsWith(const std::string& s, const char* prefix) { return s.rfind(prefix, 0) == 0; }

bool knownCentimetres(const std::string& name) {
  if (name == "ICT-FaceKit" || name == "demo" || name == "demo-small") return true;
  for (const char* base : {"ICT-FaceKit-", "synth-ICT-FaceKit-", "synth-demo-", "synth-demo-small-"})
    if (startsWith(name, base)) return true;
  return false;
}

}  // namespace

ReportUnit reportUnit(const std::string& rigName, const std::string& option) {
  if (option.empty()) {
    if (knownCentimetres(rigName)) return {"mm", 10.0, rigName + " is in cm"};
    return {"mesh units", 1.0, "unit unknown (rig files record none; pass --mesh-unit)"};
  }
  if (option == "mm") return {"mm", 1.0, "--mesh-unit mm"};
  if (option == "cm") return {"mm", 10.0, "--mesh-unit cm"};
  if (option == "m") return {"mm", 1000.0, "--mesh-unit m"};
  if (option == "none") return {"mesh units", 1.0, "--mesh-unit none"};
  throw InvalidInput("--mesh-unit: expected one of mm, cm, m, none, got " + quoted(option));
}

}  // namespace fplay::core
