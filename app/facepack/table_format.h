// table_format.h — how `facepack table` shows core::representationTable's rows: the --json object, the text
// table, and the formatted cells both share with `facepack report`'s HTML table (cmd_report.cpp).
#pragma once
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "core/report.h"
#include "core/rig.h"

namespace fplay::app {

/// One row's cells as the text table prints them. lengthScale converts the max vertex error from mesh units.
struct TableCells {
  std::string name, storageMb, percentOfDense, relativeError, maxVertexError, matvecMs;
};
TableCells tableCells(const core::TableRow& row, double lengthScale = 1.0);

/// `facepack table --json`: rig, B's size, dense bytes, PCA τ and one object per representation.
nlohmann::json tableJson(const core::Rig& rig, const std::vector<core::TableRow>& rows,
                         const core::TableOptions& options);

/// The text `facepack table` prints (header line, column titles, one line per row).
std::string tableText(const core::Rig& rig, const std::vector<core::TableRow>& rows,
                      const core::TableOptions& options);

}  // namespace fplay::app
