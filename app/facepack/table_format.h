// table_format.h — how `facepack table` shows core::representationTable's rows: the --json object, the text
// table, and the formatted cells both share with `facepack report`'s HTML table (cmd_report.cpp).
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/report.h"
#include "core/rig.h"

namespace fplay::app {

/// One row's cells as the text table prints them. lengthScale converts vertex errors from mesh units. A tuned
/// baseline's name is "<name> @<tunedTo>" (vblock-fp16 @hss-banded) and its target is "1.234e-03" (else "-").
struct TableCells {
  std::string name, storageMb, percentOfDense, relativeError, maxVertexError, matvecMs;
  std::string p99VertexError, clipMaxVertexError, target;
};
TableCells tableCells(const core::TableRow& row, double lengthScale = 1.0);

/// `facepack table --json`: rig, B's size, dense bytes, PCA τ, the length unit and one object per representation
/// (vertex errors in mesh units and, as *_mm, in mm when the unit is known: lengthScale = mm per mesh unit, 0 =
/// unknown; tuned rows add tuned_to, target_error, parameter, target_met).
nlohmann::json tableJson(const core::Rig& rig, const std::vector<core::TableRow>& rows,
                         const core::TableOptions& options, double lengthScale = 0.0);

/// The text `facepack table` prints (header line, column titles, one line per row); vertex errors in `unitName`
/// (values times lengthScale).
std::string tableText(const core::Rig& rig, const std::vector<core::TableRow>& rows,
                      const core::TableOptions& options, double lengthScale = 1.0,
                      const std::string& unitName = "mesh units");

}  // namespace fplay::app
