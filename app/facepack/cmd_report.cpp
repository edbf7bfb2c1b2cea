// cmd_report.cpp — `facepack report rig.glb rig.hss -o report/ [--tau-sweep] ...`: a fidelity report of a blob as
// one self-contained HTML page (index.html, inline CSS, no scripts) with its images beside it:
//   the table of `facepack table` (table_format.h) for every representation and the blob's row;
//   a histogram of per-vertex errors e_v = ‖o_hss − o_dense‖ (core/frame_difference.h) over the sampled poses —
//     clip frames, seeded random poses (the review's "random:1" poses) and every control at 1 — in mm when the
//     rig's unit is known (mesh_unit.h), else in mesh units;
//   with --tau-sweep: the blob's build options rebuilt at each τ, max / p99 vertex error and relative error
//     (core::compareToDense) against τ;
//   heatmap renders of the poses with the largest max error (distinct: clip frames closer than a twentieth of
//     their clip are one pose) by `faceplay --headless --heatmap` — the player's own renderer, run as a subprocess
//     so facepack links no GL and builds without the app — each beside its legend (0 .. the max the render used).
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "app/facepack/chart.h"
#include "app/facepack/command_registry.h"
#include "core/mesh_unit.h"
#include "app/facepack/progress_bar.h"
#include "app/facepack/subprocess.h"
#include "app/facepack/table_format.h"
#include "app/facepack/finite_number.h"
#include "core/dense_operator.h"
#include "core/error.h"
#include "core/file_io.h"
#include "core/frame_difference.h"
#include "core/hss_blob.h"
#include "core/hss_operator.h"
#include "core/clip_binding.h"
#include "core/report.h"
#include "core/review_plan.h"
#include "core/rig_io.h"
#include "core/text.h"
#include "core/version.h"

namespace fplay::app {
namespace {
namespace fs = std::filesystem;

struct ReportOptions {
  std::string rig, blob, out, meshUnit, faceplay;
  bool tauSweep = false, noRenders = false, quiet = false;
  std::vector<float> taus = {1e-1f, 3e-2f, 1e-2f, 3e-3f, 1e-3f, 3e-4f, 1e-4f};
  int poses = 5, size = 512, runs = 31, clipFrames = 120, randomPoses = 32;
  std::vector<std::string> only;
};

/// One sampled pose and its error.
struct Candidate {
  std::string id, label;
  Eigen::VectorXf x;
  int clip = -1;           ///< clip index for clip frames, else -1
  double t = 0;
  double maxError = 0;     ///< mesh units
};

std::string html(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '&') o += "&amp;";
    else if (c == '<') o += "&lt;";
    else if (c == '>') o += "&gt;";
    else if (c == '"') o += "&quot;";
    else o += c;
  }
  return o;
}

std::string fmt(const char* f, double v) {
  char b[64];
  std::snprintf(b, sizeof b, f, v);
  return b;
}

std::string utcDate() {
  std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char b[32];
  std::strftime(b, sizeof b, "%Y-%m-%d %H:%M UTC", &tm);
  return b;
}

// [SECTION] poses

std::vector<Candidate> samplePoses(const core::Rig& rig, const ReportOptions& o) {
  std::vector<Candidate> c;
  for (int ci = 0; ci < static_cast<int>(rig.clips.size()); ++ci) {
    const core::Clip& clip = rig.clips[ci];
    const core::ClipBinding b = core::bindClip(clip, rig.rules);
    for (int f = 0; f < o.clipFrames; ++f) {
      const double t = clip.startTime() + (o.clipFrames == 1 ? 0.0 : clip.duration() * f / (o.clipFrames - 1));
      c.push_back({clip.name + "@" + fmt("%.3f", t), "clip " + clip.name + " at " + fmt("%.3f", t) + " s",
                   core::sampleControls(clip, b, rig.nControls(), t), ci, t, 0});
    }
  }
  for (int k = 0; k < o.randomPoses; ++k)
    c.push_back({"random:1:" + std::to_string(k), "random pose " + std::to_string(k) + " (pose set 1)",
                 core::seededRandomPose(rig.nControls(), 1, k), -1, 0, 0});
  c.push_back({"all-on", "every control at 1", Eigen::VectorXf::Ones(rig.nControls()), -1, 0, 0});
  return c;
}

/// The n largest-error candidates, skipping clip frames within a twentieth of their clip of one already taken.
std::vector<const Candidate*> worstPoses(const std::vector<Candidate>& c, const core::Rig& rig, int n) {
  std::vector<const Candidate*> order;
  for (const auto& x : c) order.push_back(&x);
  std::stable_sort(order.begin(), order.end(), [](const Candidate* a, const Candidate* b) { return a->maxError > b->maxError; });
  std::vector<const Candidate*> out;
  for (const Candidate* x : order) {
    if (static_cast<int>(out.size()) >= n) break;
    bool near = false;
    for (const Candidate* y : out)
      if (x->clip >= 0 && x->clip == y->clip &&
          std::abs(x->t - y->t) < std::max(1e-9, rig.clips[x->clip].duration() / 20.0))
        near = true;
    if (!near) out.push_back(x);
  }
  return out;
}

std::string poseFileJson(const core::Rig& rig, const Eigen::VectorXf& x) {  // app/faceplay/pose_io.h's format
  nlohmann::ordered_json j;
  j["version"] = 1;
  j["rig"] = rig.name;
  nlohmann::ordered_json c = nlohmann::ordered_json::object();
  for (int i = 0; i < rig.nControls(); ++i) c[rig.rules.controls[i]] = x[i];
  j["controls"] = c;
  return j.dump(2) + "\n";
}

// [SECTION] renders

std::string findFaceplay(const std::string& option) {
  if (!option.empty()) {
    if (firstExecutable({option}).empty()) throw FileError(option + ": --faceplay: expected an executable file");
    return option;
  }
  const std::string self = selfDirectory();
  std::vector<std::string> c;
  if (!self.empty()) c = {self + "/faceplay", self + "/faceplay/faceplay"};  // installed; build tree (app/faceplay/)
  const char* path = std::getenv("PATH");
  std::stringstream ps(path ? path : "");
  for (std::string d; std::getline(ps, d, ':');) c.push_back(d + "/faceplay");
  const std::string f = firstExecutable(c);
  if (f.empty())
    throw FileError("faceplay: not found beside facepack or on PATH (the report renders its heatmaps with "
                    "`faceplay --headless`): pass --faceplay PATH, or --no-renders");
  return f;
}

/// Renders one pose's heatmap with faceplay and returns the maximum the render's colour scale used (mesh units).
double renderHeatmap(const std::string& faceplay, const ReportOptions& o, const std::string& repr,
                     const std::string& pose, const std::string& png) {
  const std::string size = std::to_string(o.size) + "x" + std::to_string(o.size);
  // auto range: the colour scale's top is the pose's max error (the report draws its own legend beside the image)
  const ProcessResult r = runProcess({faceplay, o.rig, o.blob, "--headless", "--heatmap", "--heatmap-range", "auto",
                                      "--no-legend", "--repr", repr, "--device", "cpu", "--pose", pose, "--size", size,
                                      "-o", png});
  if (r.exitCode != 0)
    throw FileError(png + ": faceplay --headless failed (exit " + std::to_string(r.exitCode) + "): " + r.output);
  const std::string key = "heatmap: max |o - o_dense| = ";
  const auto at = r.output.find(key);
  if (at == std::string::npos) throw FileError(png + ": faceplay printed no heatmap maximum: " + r.output);
  return std::stod(r.output.substr(at + key.size()));
}

// [SECTION] the report

void runReport(const ReportOptions& o) {
  ProgressBar bar(o.quiet);
  const core::Rig rig = core::loadRig(o.rig, bar.callback());
  const core::HssBlob blob = core::loadHssBlobFor(o.blob, rig);
  const std::unique_ptr<core::BlendshapeOperator> hss = core::makeHssOperator(blob.H);
  const std::unique_ptr<core::BlendshapeOperator> dense = core::makeDenseOperator(rig.B);
  const std::string repr = hss->name();
  const core::ReportUnit unit = core::reportUnit(rig.name, o.meshUnit);
  const std::string faceplay = o.noRenders ? "" : findFaceplay(o.faceplay);  // fail before the long work
  fs::create_directories(o.out);
  const std::string dir = fs::path(o.out).string();

  // table
  core::TableOptions to;
  to.runs = o.runs;
  for (const auto& name : o.only) to.only.push_back(core::parseRepresentation(name));
  to.error.clipFrames = o.clipFrames;
  to.error.randomPoses = o.randomPoses;
  const std::vector<core::TableRow> rows = core::representationTable(rig, {&blob.H}, to, bar.callback());
  nlohmann::json table = tableJson(rig, rows, to);
  core::writeFileAtomic(dir + "/table.json", table.dump(2) + "\n");

  // per-pose errors and the histogram
  std::vector<Candidate> poses = samplePoses(rig, o);
  std::vector<float> samples;
  samples.reserve(poses.size() * static_cast<std::size_t>(rig.nVertices()));
  for (std::size_t i = 0; i < poses.size(); ++i) {
    bar.update("report: pose errors", static_cast<double>(i) / poses.size());
    const Eigen::VectorXf e = core::frameDifference(rig, *hss, *dense, poses[i].x);
    poses[i].maxError = e.size() ? e.maxCoeff() : 0.0;
    for (Eigen::Index v = 0; v < e.size(); ++v) samples.push_back(static_cast<float>(e[v] * unit.perMeshUnit));
  }
  bar.update("report: pose errors", 1.0);
  const double maxAll = samples.empty() ? 0.0 : *std::max_element(samples.begin(), samples.end());
  auto quantile = [&](double q) {
    if (samples.empty()) return 0.0;
    std::vector<float> s = samples;
    const std::size_t k = std::min(s.size() - 1, static_cast<std::size_t>(std::ceil(q * s.size())) - (q > 0 ? 1 : 0));
    std::nth_element(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(k), s.end());
    return static_cast<double>(s[k]);
  };
  const double median = quantile(0.5), p99 = quantile(0.99);
  HistogramSpec hs;
  hs.title = "Vertex error of " + repr + " against dense over " + std::to_string(poses.size()) + " poses";
  hs.xLabel = "vertex error (" + unit.name + ", log scale)";
  hs.yLabel = "vertex samples (" + std::to_string(samples.size()) + " = vertices x poses; grey: below the axis)";
  const double hi = maxAll > 0 ? maxAll : 1.0, lo = hi * 1e-4;
  const int bins = 32;
  for (int i = 0; i <= bins; ++i) hs.edges.push_back(lo * std::pow(hi / lo, static_cast<double>(i) / bins));
  hs.counts.assign(bins, 0.0);
  for (float v : samples) {
    if (v < lo) {
      hs.underflow += 1;
      continue;
    }
    const int b = std::min(bins - 1, static_cast<int>(std::floor(std::log(v / lo) / std::log(hi / lo) * bins)));
    hs.counts[static_cast<std::size_t>(b)] += 1;
  }
  hs.underflowLabel = "< " + fmt("%.2g", lo);
  histogramChart(hs).savePng(dir + "/histogram.png");

  // τ sweep
  struct SweepPoint {
    float tau;
    double rel, maxErr, p99, percent;
  };
  std::vector<SweepPoint> sweep;
  if (o.tauSweep) {
    for (float tau : o.taus) {
      core::HssOptions opt = blob.options;
      opt.tau = tau;
      const core::HssMatrix H = core::buildHss(rig.B, opt, bar.callback());
      const auto op = core::makeHssOperator(H);
      bar.update("report: tau " + core::describe(tau), 0.5);
      const core::ErrorReport e = core::compareToDense(rig, *op, to.error);
      sweep.push_back({tau, e.relativeError, e.maxVertexError * unit.perMeshUnit, e.p99VertexError * unit.perMeshUnit,
                       100.0 * static_cast<double>(H.storageBytes()) / (static_cast<double>(rig.B.size()) * 4.0)});
    }
    LineChartSpec ls;
    ls.title = "Error against tau (" + repr + ", " + core::toString(blob.options.reorder.method) + " reordering)";
    ls.xLabel = "tau (log scale)";
    ls.yLabel = "vertex error, worst single target at weight 1 (" + unit.name + ", log scale)";
    Series mx{"max vertex error", {}, {}, Rgba{200, 60, 40, 255}}, pp{"p99 vertex error", {}, {}, Rgba{70, 110, 180, 255}};
    for (const auto& p : sweep) {
      mx.x.push_back(p.tau), mx.y.push_back(p.maxErr);
      pp.x.push_back(p.tau), pp.y.push_back(p.p99);
    }
    ls.series = {mx, pp};
    ls.markX = blob.options.tau;
    ls.markLabel = "this blob";
    lineChart(ls).savePng(dir + "/tau_sweep.png");
  }

  // renders of the worst poses
  const std::vector<const Candidate*> worst = worstPoses(poses, rig, o.poses);
  struct Render {
    const Candidate* pose;
    std::string png;
    double scaleMax;
  };
  std::vector<Render> renders;
  if (!o.noRenders) {
    fs::create_directories(dir + "/poses");
    for (std::size_t i = 0; i < worst.size(); ++i) {
      bar.update("report: renders", static_cast<double>(i) / worst.size());
      const std::string n = std::to_string(i + 1);
      const std::string pose = dir + "/poses/pose_" + n + ".json", raw = dir + "/poses/pose_" + n + "_raw.png";
      core::writeFileAtomic(pose, poseFileJson(rig, worst[i]->x));
      const double scaleMax = renderHeatmap(faceplay, o, repr, pose, raw);
      if (std::abs(scaleMax - worst[i]->maxError) > 1e-3 * std::max(scaleMax, 1e-12))
        std::fprintf(stderr, "facepack: warning: %s: faceplay's heatmap maximum %.6g differs from the report's %.6g\n",
                     worst[i]->id.c_str(), scaleMax, worst[i]->maxError);
      const Canvas img = Canvas::loadPng(raw);
      const Canvas legend = heatmapLegend(img.height(), scaleMax * unit.perMeshUnit, unit.name);
      Canvas both(img.width() + legend.width(), img.height());
      both.blit(img, 0, 0);
      both.blit(legend, img.width(), 0);
      both.savePng(dir + "/pose_" + n + ".png");
      fs::remove(raw);
      renders.push_back({worst[i], "pose_" + n + ".png", scaleMax});
    }
    bar.update("report: renders", 1.0);
  }
  bar.finish();

  // the page
  std::ostringstream h;
  const double denseMb = static_cast<double>(rig.B.size()) * 4.0 / 1e6;
  h << "<!doctype html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">\n<title>FacePlay fidelity report: "
    << html(rig.name) << "</title>\n<style>\nbody{font:15px/1.45 system-ui,sans-serif;max-width:1100px;margin:2em auto;"
    << "padding:0 1em;color:#222}\ntable{border-collapse:collapse;margin:1em 0}td,th{padding:4px 10px;border-bottom:1px "
    << "solid #ddd;text-align:right}td:first-child,th:first-child{text-align:left}tr.this{background:#fff4d6}\n"
    << "figure{display:inline-block;margin:0 1em 1.5em 0;vertical-align:top}figcaption{font-size:13px;max-width:"
    << o.size + 150 << "px}\nimg{max-width:100%}.note{color:#666;font-size:13px}\n</style></head><body>\n";
  h << "<h1>Fidelity report: " << html(rig.name) << (rig.synthetic ? " (synthetic)" : "") << "</h1>\n";
  h << "<p>Blob <code>" << html(o.blob) << "</code>: " << html(repr) << ", &tau; = " << core::describe(blob.options.tau)
    << ", reordering " << html(core::toString(blob.options.reorder.method)) << ", banded "
    << html(core::toString(blob.options.banded)) << ", " << fmt("%.2f", blob.H.storageBytes() / 1e6) << " MB ("
    << fmt("%.2f", 100.0 * blob.H.storageBytes() / (denseMb * 1e6)) << "% of dense " << fmt("%.2f", denseMb)
    << " MB). Rig <code>" << html(o.rig) << "</code>: " << rig.nVertices() << " vertices, " << rig.nTargets()
    << " targets, " << rig.nControls() << " controls, " << rig.clips.size() << " clip(s). Lengths in "
    << html(unit.name) << " (" << html(unit.source) << ").</p>\n";

  h << "<h2>Representations</h2>\n<p class=\"note\">As <code>facepack table</code>: storage, relative error "
    << "&#8214;B &minus; M&#8214;<sub>F</sub>/&#8214;B&#8214;<sub>F</sub>, max vertex error (worst single target at "
    << "weight 1, " << html(unit.name) << ") and CPU matvec time (median of " << o.runs
    << " runs, this machine). The highlighted row is the blob; rows \"@" << html(repr)
    << "\" are lossy baselines tuned to its relative error (within 2%). Raw figures: <a href=\"table.json\">table.json</a>."
    << "</p>\n<table><tr><th>representation</th><th>storage MB</th><th>% dense</th><th>rel. error</th><th>max vtx err ("
    << html(unit.name) << ")</th><th>matvec ms</th></tr>\n";
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const TableCells c = tableCells(rows[i], unit.perMeshUnit);
    const bool isBlob = rows[i].tunedTo.empty() && rows[i].name == repr;  // tuned baselines follow it
    h << "<tr" << (isBlob ? " class=\"this\"" : "") << "><td>" << html(c.name) << "</td><td>"
      << c.storageMb << "</td><td>" << c.percentOfDense << "</td><td>" << c.relativeError << "</td><td>"
      << c.maxVertexError << "</td><td>" << c.matvecMs << "</td></tr>\n";
  }
  h << "</table>\n";

  h << "<h2>Vertex error over the sampled poses</h2>\n<p class=\"note\">e<sub>v</sub> = &#8214;o<sub>" << html(repr)
    << "</sub> &minus; o<sub>dense</sub>&#8214; per vertex, through the player's whole frame (f(x), M w, jaw LBS), over "
    << poses.size() << " poses: "
    << (rig.clips.empty() ? std::string("the rig has no clips")
                          : std::to_string(o.clipFrames) + " frames of each of its " + std::to_string(rig.clips.size()) +
                                " clip(s)")
    << ", " << o.randomPoses
    << " random poses (the review's pose set random:1) and every control at 1. Median "
    << fmt("%.3g", median) << ", p99 " << fmt("%.3g", p99) << ", max " << fmt("%.3g", maxAll) << " "
    << html(unit.name) << ".</p>\n<img src=\"histogram.png\" alt=\"vertex error histogram\">\n";

  if (o.tauSweep) {
    h << "<h2>Error against &tau;</h2>\n<p class=\"note\">The blob's build options rebuilt at each &tau; "
      << "(core::buildHss), measured like the table.</p>\n<img src=\"tau_sweep.png\" alt=\"error against tau\">\n"
      << "<table><tr><th>&tau;</th><th>storage % dense</th><th>rel. error</th><th>max vtx err (" << html(unit.name)
      << ")</th><th>p99 vtx err</th></tr>\n";
    for (const auto& p : sweep)
      h << "<tr" << (p.tau == blob.options.tau ? " class=\"this\"" : "") << "><td>" << core::describe(p.tau)
        << "</td><td>" << fmt("%.2f%%", p.percent) << "</td><td>" << fmt("%.3e", p.rel) << "</td><td>"
        << fmt("%.3e", p.maxErr) << "</td><td>" << fmt("%.3e", p.p99) << "</td></tr>\n";
    h << "</table>\n";
  }

  h << "<h2>The " << worst.size() << " poses with the largest error</h2>\n";
  if (o.noRenders) {
    h << "<p class=\"note\">Renders skipped (--no-renders).</p>\n<ol>\n";
    for (const Candidate* c : worst)
      h << "<li>" << html(c->label) << ": max " << fmt("%.3g", c->maxError * unit.perMeshUnit) << " "
        << html(unit.name) << "</li>\n";
    h << "</ol>\n";
  } else {
    h << "<p class=\"note\">Heatmaps by <code>faceplay --headless --heatmap</code> (the player's renderer): colour = "
      << "e<sub>v</sub> from 0 to the legend's maximum, this pose's largest error. Pose files in "
      << "<a href=\"poses/\">poses/</a>.</p>\n";
    for (std::size_t i = 0; i < renders.size(); ++i)
      h << "<figure><img src=\"" << renders[i].png << "\" alt=\"" << html(renders[i].pose->label)
        << "\"><figcaption>" << i + 1 << ". " << html(renders[i].pose->label) << " (<code>"
        << html(renders[i].pose->id) << "</code>): max " << fmt("%.3g", renders[i].pose->maxError * unit.perMeshUnit)
        << " " << html(unit.name) << "</figcaption></figure>\n";
  }
  h << "<p class=\"note\">" << html(core::programVersion()) << ", " << utcDate() << ".</p>\n</body></html>\n";
  core::writeFileAtomic(dir + "/index.html", h.str());
  if (!o.quiet) std::printf("report: %s/index.html\n", dir.c_str());
}

const RegisterCommand kReport{
    "report", "Fidelity report of a .hss blob: HTML page with the table, error histogram, tau sweep, heatmaps",
    [](CLI::App& sub) {
      auto o = std::make_shared<ReportOptions>();
      sub.add_option("rig", o->rig, "rig (.glb/.gltf or OBJ folder)")->required();
      sub.add_option("blob", o->blob, ".hss blob made by facepack compress")->required();
      sub.add_option("-o,--output", o->out, "output folder (index.html and its images)")->required();
      sub.add_flag("--tau-sweep", o->tauSweep, "rebuild the blob's options at several tau and plot the error");
      sub.add_option("--taus", o->taus, "tau values of the sweep (default 1e-1 3e-2 ... 1e-4)")
          ->check(finiteNumber() & CLI::Range(0.0, 1.0));
      sub.add_option("--poses", o->poses, "heatmap renders of the worst poses (default 5)")->check(CLI::Range(0, 100));
      sub.add_option("--size", o->size, "render size in pixels (default 512)")->check(CLI::Range(64, 4096));
      sub.add_option("--mesh-unit", o->meshUnit,
                     "the rig's unit: mm, cm, m, none (default: known rigs, else mesh units)");
      sub.add_option("--faceplay", o->faceplay, "the faceplay executable (default: beside facepack, then PATH)");
      sub.add_flag("--no-renders", o->noRenders, "no heatmap renders (no faceplay needed)");
      sub.add_option("--runs", o->runs, "matvec timing runs of the table (median)")->check(CLI::Range(1, 100000));
      sub.add_option("--only", o->only, "table: only these representations (the blob's row is always there)");
      sub.add_option("--clip-frames", o->clipFrames, "frames sampled per clip (default 120)")
          ->check(CLI::Range(1, 100000));
      sub.add_option("--random-poses", o->randomPoses, "random poses sampled (default 32)")
          ->check(CLI::Range(0, 100000));
      sub.add_flag("-q,--quiet", o->quiet, "no progress bar");
      sub.callback([o] { runReport(*o); });
    }};

}  // namespace
}  // namespace fplay::app
