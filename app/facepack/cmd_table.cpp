// cmd_table.cpp — `facepack table rig.glb [--hss rig.hss ...] [--build-hss] [--at-error e] [--no-tune]
// [--mesh-unit U] [--json]`: this rig's version of the paper's Tables 1 and 3 — storage MB and % of dense, relative
// error, max / p99 / clip vertex error (mm when the unit is known) and CPU matvec time (median) for every
// representation (core/representation.h, core/report.h), plus every lossy baseline tuned to each HSS row's error and
// to --at-error (core/baseline_tuning.h); shown by table_format.h.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "app/facepack/command_registry.h"
#include "app/facepack/progress_bar.h"
#include "app/facepack/table_format.h"
#include "app/facepack/finite_number.h"
#include "core/hss_blob.h"
#include "core/hss_build.h"
#include "core/hss_precision.h"
#include "core/report.h"
#include "core/representation.h"
#include "core/rig_io.h"
#include "core/mesh_unit.h"

namespace fplay::app {
namespace {

struct TableCliOptions {
  std::string rig;
  std::vector<std::string> hss, only;
  std::string meshUnit;
  bool buildHss = false, json = false, quiet = false, noTune = false;
  float tau = 1e-3f;
  double atError = 0;
  int runs = 31;
};

void runTable(const TableCliOptions& o) {
  ProgressBar bar(o.quiet || o.json);
  const core::Rig rig = core::loadRig(o.rig, bar.callback());
  const core::ReportUnit unit = core::reportUnit(rig.name, o.meshUnit);
  std::vector<core::HssBlob> blobs;
  for (const auto& p : o.hss) blobs.push_back(core::loadHssBlobFor(p, rig));
  std::vector<core::HssMatrix> built;
  if (o.buildHss)
    for (core::BandedMode m : {core::BandedMode::None, core::BandedMode::All}) {
      core::HssOptions opt;
      opt.tau = o.tau;
      opt.banded = m;
      built.push_back(core::buildHss(rig.B, opt, bar.callback()));
    }
  if (o.buildHss)  // and both in fp16 (core/hss_precision.h): the same matrices, half the bytes
    for (std::size_t i = 0, n = built.size(); i < n; ++i) built.push_back(core::withPrecision(built[i], core::Precision::F16));
  std::vector<const core::HssMatrix*> hss;
  for (const auto& b : blobs) hss.push_back(&b.H);
  for (const auto& h : built) hss.push_back(&h);
  core::TableOptions to;
  to.runs = o.runs;
  to.tuneToHss = !o.noTune;
  to.atError = o.atError;
  for (const auto& name : o.only) to.only.push_back(core::parseRepresentation(name));
  const std::vector<core::TableRow> rows = core::representationTable(rig, hss, to, bar.callback());
  bar.finish();
  if (o.json)
    std::printf("%s\n", tableJson(rig, rows, to, unit.name == "mm" ? unit.perMeshUnit : 0.0).dump(2).c_str());
  else
    std::fputs(tableText(rig, rows, to, unit.perMeshUnit, unit.name + " (" + unit.source + ")").c_str(), stdout);
}

const RegisterCommand kTable{
    "table", "This rig's Tables 1 and 3: storage, error and CPU matvec time of every representation",
    [](CLI::App& sub) {
      auto o = std::make_shared<TableCliOptions>();
      sub.add_option("rig", o->rig, "rig (.glb/.gltf or OBJ folder)")->required();
      sub.add_option("--hss", o->hss, ".hss blob(s) for the hss / hss-banded rows (repeatable)");
      sub.add_flag("--build-hss", o->buildHss, "build hss and hss-banded in-process (KL, -t), each in fp32 and fp16, instead of --hss blobs");
      sub.add_option("-t,--tau", o->tau, "tolerance for --build-hss")->check(finiteNumber() & CLI::Range(0.0, 1.0));
      sub.add_option("--only", o->only, "only these representations (dense, csr, vblock, ...)");
      sub.add_option("--at-error", o->atError, "also tune every lossy baseline to this relative error")
          ->check(CLI::Range(1e-9, 0.999));
      sub.add_flag("--no-tune", o->noTune, "no baselines tuned to the HSS rows' errors (the untuned table only)");
      sub.add_option("--mesh-unit", o->meshUnit, "the rig's unit for vertex errors: mm, cm, m, none (default: known "
                                                 "rigs are cm, others stay in mesh units)");
      sub.add_option("--runs", o->runs, "matvec timing runs (median)")->check(CLI::Range(1, 100000));
      sub.add_flag("--json", o->json, "machine-readable output");
      sub.add_flag("-q,--quiet", o->quiet, "no progress bar");
      sub.callback([o] { runTable(*o); });
    }};

}  // namespace
}  // namespace fplay::app
