// table_format.cpp — JSON, text and cells of the representation table (table_format.h).
#include "app/facepack/table_format.h"

#include <cstdio>

#include "core/format_number.h"

namespace fplay::app {
namespace {
std::string format(const char* fmt, double v) { return core::formatNumber(fmt, v); }
}  // namespace

TableCells tableCells(const core::TableRow& r, double lengthScale) {
  return {r.tunedTo.empty() ? r.name : r.name + " @" + r.tunedTo,
          format("%.3f", static_cast<double>(r.storageBytes) / 1e6),
          format("%.2f%%", 100.0 * r.fractionOfDense),
          format("%.3e", r.error.relativeError),
          format("%.3e", r.error.maxVertexError * lengthScale),
          format("%.3f", r.matvecMs),
          format("%.3e", r.error.p99VertexError * lengthScale),
          r.error.clipMaxVertexError >= 0 ? format("%.3e", r.error.clipMaxVertexError * lengthScale) : "-",
          r.tunedTo.empty() ? "-" : format("%.3e", r.targetError) + (r.targetMet ? "" : "*")};
}

nlohmann::json tableJson(const core::Rig& rig, const std::vector<core::TableRow>& rows,
                         const core::TableOptions& to, double lengthScale) {
  const double dense = static_cast<double>(rig.B.size()) * 4.0;
  nlohmann::json j;
  j["rig"] = rig.name;
  j["synthetic"] = rig.synthetic;
  j["rows"] = rig.B.rows();
  j["cols"] = rig.B.cols();
  j["dense_bytes"] = dense;
  j["pca_tau"] = to.pcaTau;
  j["mm_per_mesh_unit"] = lengthScale > 0 ? nlohmann::json(lengthScale) : nlohmann::json(nullptr);
  j["tune_tolerance"] = to.tuneTolerance;
  nlohmann::json arr = nlohmann::json::array();
  for (const auto& r : rows) {
    nlohmann::json o = {{"name", r.name},
                   {"storage_bytes", r.storageBytes},
                   {"storage_mb", static_cast<double>(r.storageBytes) / 1e6},
                   {"percent_of_dense", 100.0 * r.fractionOfDense},
                   {"relative_error", r.error.relativeError},
                   {"max_vertex_error", r.error.maxVertexError},
                   {"p99_vertex_error", r.error.p99VertexError},
                   {"all_on_max_vertex_error", r.error.allOnMaxVertexError},
                   {"clip_max_vertex_error", r.error.clipMaxVertexError >= 0 ? nlohmann::json(r.error.clipMaxVertexError)
                                                                              : nlohmann::json(nullptr)},
                   {"matvec_ms", r.matvecMs},
                   {"build_seconds", r.buildSeconds}};
    if (lengthScale > 0) {
      o["max_vertex_error_mm"] = r.error.maxVertexError * lengthScale;
      o["p99_vertex_error_mm"] = r.error.p99VertexError * lengthScale;
      o["clip_max_vertex_error_mm"] = r.error.clipMaxVertexError >= 0
                                          ? nlohmann::json(r.error.clipMaxVertexError * lengthScale)
                                          : nlohmann::json(nullptr);
    }
    if (!r.tunedTo.empty()) {
      o["tuned_to"] = r.tunedTo;
      o["target_error"] = r.targetError;
      o["parameter"] = r.parameter;
      o["target_met"] = r.targetMet;
    }
    arr.push_back(o);
  }
  j["representations"] = arr;
  return j;
}

std::string tableText(const core::Rig& rig, const std::vector<core::TableRow>& rows,
                      const core::TableOptions& to, double lengthScale, const std::string& unitName) {
  const double dense = static_cast<double>(rig.B.size()) * 4.0;
  char line[512];
  std::snprintf(line, sizeof line,
                "rig %s%s: B %lld x %lld, dense %.2f MB; PCA tau = %.0e, CPU matvec = median of %d runs (noisy on a "
                "shared machine); vertex errors in %s\n",
                rig.name.c_str(), rig.synthetic ? " (SYNTHETIC)" : "", static_cast<long long>(rig.B.rows()),
                static_cast<long long>(rig.B.cols()), dense / 1e6, static_cast<double>(to.pcaTau), to.runs,
                unitName.c_str());
  std::string out = line;
  std::snprintf(line, sizeof line, "%-26s %11s %9s %11s %11s %11s %11s %11s %11s\n", "representation", "storage MB",
                "% dense", "rel. error", "target", "max vtx", "p99 vtx", "clip max", "matvec ms");
  out += line;
  bool unmet = false;
  for (const auto& r : rows) {
    const TableCells c = tableCells(r, lengthScale);
    unmet = unmet || (!r.tunedTo.empty() && !r.targetMet);
    std::snprintf(line, sizeof line, "%-26s %11s %9s %11s %11s %11s %11s %11s %11s\n", c.name.c_str(),
                  c.storageMb.c_str(), c.percentOfDense.c_str(), c.relativeError.c_str(), c.target.c_str(),
                  c.maxVertexError.c_str(), c.p99VertexError.c_str(), c.clipMaxVertexError.c_str(),
                  c.matvecMs.c_str());
    out += line;
  }
  std::snprintf(line, sizeof line,
                "rows \"@x\" are tuned to x's relative error within %.0f%%%s\n", 100.0 * to.tuneTolerance,
                unmet ? "; * = not reachable within it (PCA ranks step coarsely; fp16 rounding sets a floor)" : "");
  out += line;
  return out;
}

}  // namespace fplay::app
