// mesh_unit.h — how long one mesh unit of a rig is, so readouts (the player's error heatmap, reports) can give
// errors in millimetres. Rig files record no unit (docs/rig-format.md), so: an explicit option when given (mm, cm,
// m, or "none" to stay in mesh units); else the rigs FacePlay knows are centimetres — ICT-FaceKit (its OBJ folder,
// rig name "ICT-FaceKit", and rigs derived from it, "ICT-FaceKit-..."), the procedural demo rigs ("demo",
// "demo-small") and `facepack synth` rigs made from either ("synth-<base>-..."); any other rig stays in mesh units.
// Used by facepack report / review-summary and by the player's heatmap readout.
#pragma once
#include <string>

namespace fplay::core {

struct ReportUnit {
  std::string name = "mesh units";  ///< "mm" or "mesh units"
  double perMeshUnit = 1.0;         ///< readout value = mesh-unit value · perMeshUnit
  std::string source;               ///< "--mesh-unit cm", "ICT-FaceKit is in cm", "unit unknown ..."
  bool known() const { return name == "mm"; }
};

/// `option`: "" (automatic, from the rig's name) or one of mm, cm, m, none (InvalidInput listing them otherwise).
ReportUnit reportUnit(const std::string& rigName, const std::string& option = "");

}  // namespace fplay::core
