// cmd_table.cpp — `facepack table rig.glb [--hss rig.hss ...] [--build-hss] [--json]`: this rig's version of the
// paper's Tables 1 and 3 — storage MB and % of dense, relative error, max vertex error and CPU matvec time
// (median) for every representation (core/representation.h, core/report.h); shown by table_format.h.
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "app/facepack/command_registry.h"
#include "app/facepack/progress_bar.h"
#include "app/facepack/table_format.h"
#include "core/hss_blob.h"
#include "core/hss_build.h"
#include "core/report.h"
#include "core/representation.h"
#include "core/rig_io.h"

namespace fplay::app {
namespace {

struct TableCliOptions {
  std::string rig;
  std::vector<std::string> hss, only;
  bool buildHss = false, json = false, quiet = false;
  float tau = 1e-3f;
  int runs = 31;
};

void runTable(const TableCliOptions& o) {
  ProgressBar bar(o.quiet || o.json);
  const core::Rig rig = core::loadRig(o.rig, bar.callback());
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
  std::vector<const core::HssMatrix*> hss;
  for (const auto& b : blobs) hss.push_back(&b.H);
  for (const auto& h : built) hss.push_back(&h);
  core::TableOptions to;
  to.runs = o.runs;
  for (const auto& name : o.only) to.only.push_back(core::parseRepresentation(name));
  const std::vector<core::TableRow> rows = core::representationTable(rig, hss, to, bar.callback());
  bar.finish();
  if (o.json)
    std::printf("%s\n", tableJson(rig, rows, to).dump(2).c_str());
  else
    std::fputs(tableText(rig, rows, to).c_str(), stdout);
}

const RegisterCommand kTable{
    "table", "This rig's Tables 1 and 3: storage, error and CPU matvec time of every representation",
    [](CLI::App& sub) {
      auto o = std::make_shared<TableCliOptions>();
      sub.add_option("rig", o->rig, "rig (.glb/.gltf or OBJ folder)")->required();
      sub.add_option("--hss", o->hss, ".hss blob(s) for the hss / hss-banded rows (repeatable)");
      sub.add_flag("--build-hss", o->buildHss, "build hss and hss-banded in-process (KL, -t) instead of --hss blobs");
      sub.add_option("-t,--tau", o->tau, "tolerance for --build-hss")->check(CLI::Range(0.0, 1.0));
      sub.add_option("--only", o->only, "only these representations (dense, csr, vblock, ...)");
      sub.add_option("--runs", o->runs, "matvec timing runs (median)")->check(CLI::Range(1, 100000));
      sub.add_flag("--json", o->json, "machine-readable output");
      sub.add_flag("-q,--quiet", o->quiet, "no progress bar");
      sub.callback([o] { runTable(*o); });
    }};

}  // namespace
}  // namespace fplay::app
