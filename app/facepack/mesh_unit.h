// mesh_unit.h — how long one mesh unit of a rig is, so reports can give errors in millimetres. Rig files record
// no unit (docs/rig-format.md), so: the --mesh-unit option when given (mm, cm, m, or "none" to stay in mesh units);
// else the rigs FacePlay knows are centimetres — ICT-FaceKit (its OBJ folder, rig name "ICT-FaceKit"), the
// procedural demo rigs ("demo", "demo-small") and `facepack synth` rigs made from either ("synth-<base>-...");
// any other rig stays in mesh units.
#pragma once
#include <string>

#include "core/rig.h"

namespace fplay::app {

struct ReportUnit {
  std::string name;          ///< "mm" or "mesh units"
  double perMeshUnit = 1.0;  ///< report value = mesh-unit value · perMeshUnit
  std::string source;        ///< "--mesh-unit cm", "ICT-FaceKit is in cm", "unit unknown"
};

/// `option`: "" (automatic) or one of mm, cm, m, none (InvalidInput listing them otherwise).
ReportUnit reportUnit(const std::string& rigName, const std::string& option);

}  // namespace fplay::app
