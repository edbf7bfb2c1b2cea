// table_format.cpp — JSON, text and cells of the representation table (table_format.h).
#include "app/facepack/table_format.h"

#include <cstdio>

namespace fplay::app {
namespace {
std::string format(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}
}  // namespace

TableCells tableCells(const core::TableRow& r, double lengthScale) {
  return {r.name,
          format("%.3f", static_cast<double>(r.storageBytes) / 1e6),
          format("%.2f%%", 100.0 * r.fractionOfDense),
          format("%.3e", r.error.relativeError),
          format("%.3e", r.error.maxVertexError * lengthScale),
          format("%.3f", r.matvecMs)};
}

nlohmann::json tableJson(const core::Rig& rig, const std::vector<core::TableRow>& rows,
                         const core::TableOptions& to) {
  const double dense = static_cast<double>(rig.B.size()) * 4.0;
  nlohmann::json j;
  j["rig"] = rig.name;
  j["synthetic"] = rig.synthetic;
  j["rows"] = rig.B.rows();
  j["cols"] = rig.B.cols();
  j["dense_bytes"] = dense;
  j["pca_tau"] = to.pcaTau;
  nlohmann::json arr = nlohmann::json::array();
  for (const auto& r : rows)
    arr.push_back({{"name", r.name},
                   {"storage_bytes", r.storageBytes},
                   {"storage_mb", static_cast<double>(r.storageBytes) / 1e6},
                   {"percent_of_dense", 100.0 * r.fractionOfDense},
                   {"relative_error", r.error.relativeError},
                   {"max_vertex_error", r.error.maxVertexError},
                   {"p99_vertex_error", r.error.p99VertexError},
                   {"all_on_max_vertex_error", r.error.allOnMaxVertexError},
                   {"matvec_ms", r.matvecMs},
                   {"build_seconds", r.buildSeconds}});
  j["representations"] = arr;
  return j;
}

std::string tableText(const core::Rig& rig, const std::vector<core::TableRow>& rows,
                      const core::TableOptions& to) {
  const double dense = static_cast<double>(rig.B.size()) * 4.0;
  char line[512];
  std::snprintf(line, sizeof line, "rig %s%s: B %lld x %lld, dense %.2f MB; PCA tau = 1e-2, CPU matvec = median of %d runs\n",
                rig.name.c_str(), rig.synthetic ? " (SYNTHETIC)" : "", static_cast<long long>(rig.B.rows()),
                static_cast<long long>(rig.B.cols()), dense / 1e6, to.runs);
  std::string out = line;
  std::snprintf(line, sizeof line, "%-13s %11s %9s %11s %13s %11s\n", "representation", "storage MB", "% dense",
                "rel. error", "max vtx err", "matvec ms");
  out += line;
  for (const auto& r : rows) {
    const TableCells c = tableCells(r);
    std::snprintf(line, sizeof line, "%-13s %11s %9s %11s %13s %11s\n", c.name.c_str(), c.storageMb.c_str(),
                  c.percentOfDense.c_str(), c.relativeError.c_str(), c.maxVertexError.c_str(), c.matvecMs.c_str());
    out += line;
  }
  return out;
}

}  // namespace fplay::app
