// report.cpp — error metrics against dense B and apply timing (report.h).
#include "core/report.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <vector>

#include "core/baseline_tuning.h"
#include "core/error.h"
#include "core/hss_operator.h"
#include "core/hss_precision.h"
#include "core/operator_registry.h"
#include "core/representation.h"
#include "core/rig_rules.h"
#include "core/stopwatch.h"
#include "core/text.h"

namespace fplay::core {
namespace {

/// max_v ‖(B w − M w)_v‖ for one weight vector.
double frameMaxError(const Rig& rig, const BlendshapeOperator& M, const Eigen::VectorXf& w, Eigen::VectorXf& ref,
                     Eigen::VectorXf& got) {
  ref.noalias() = rig.B * w;
  M.apply(w.data(), got.data());
  double worst = 0;
  for (Eigen::Index v = 0; v < rig.B.rows() / 3; ++v)
    worst = std::max(worst, static_cast<double>((ref.segment<3>(3 * v) - got.segment<3>(3 * v)).norm()));
  return worst;
}

/// Σ_(v,j) ‖(B − M)(v, j)‖², Σ ‖B(v, j)‖² and, when `vertexMax` is given (V zeros), e_v = max_j ‖(B − M)(v, j)‖: M's
/// entries read through applyBatch on unit vectors for HSS operators, through vertexRows in chunks for the others
/// (the header's rule). The one entry-wise comparison with B (compareToDense, relativeErrorToDense).
struct EntryErrors {
  double err2 = 0, ref2 = 0;
};
EntryErrors entryErrors(const Eigen::MatrixXf& B, const BlendshapeOperator& M, std::vector<double>* vertexMax) {
  const Eigen::Index m = B.rows(), T = B.cols(), nv = m / 3;
  double err2 = 0, ref2 = 0;
  const auto add = [&](Eigen::Index v, const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
    const double e = (a - b).squaredNorm();
    err2 += e;
    ref2 += a.squaredNorm();
    if (vertexMax) {
      double& ev = (*vertexMax)[static_cast<std::size_t>(v)];
      ev = std::max(ev, std::sqrt(e));
    }
  };
  const std::optional<Representation> kind = representationOf(M);
  if (kind && traits(*kind).isHss) {
    constexpr int chunk = 16;
    Eigen::MatrixXf E = Eigen::MatrixXf::Zero(T, chunk), D(m, chunk);
    for (Eigen::Index j0 = 0; j0 < T; j0 += chunk) {
      const int k = static_cast<int>(std::min<Eigen::Index>(chunk, T - j0));
      E.setZero();
      for (int i = 0; i < k; ++i) E(j0 + i, i) = 1.0f;
      M.applyBatch(E.data(), k, D.data());
      for (int i = 0; i < k; ++i)
        for (Eigen::Index v = 0; v < nv; ++v) add(v, B.block<3, 1>(3 * v, j0 + i), D.block<3, 1>(3 * v, i));
    }
  } else {
    constexpr int chunk = 1024;
    std::vector<int> vs;
    for (Eigen::Index v0 = 0; v0 < nv; v0 += chunk) {
      vs.clear();
      for (Eigen::Index v = v0; v < std::min<Eigen::Index>(nv, v0 + chunk); ++v) vs.push_back(static_cast<int>(v));
      const Eigen::MatrixXf R = M.vertexRows(vs);
      for (std::size_t i = 0; i < vs.size(); ++i)
        for (Eigen::Index j = 0; j < T; ++j) add(vs[i], B.block<3, 1>(3 * vs[i], j), R.block<3, 1>(3 * i, j));
    }
  }
  return {err2, ref2};
}

}  // namespace

ErrorReport compareToDense(const Rig& rig, const BlendshapeOperator& M, const ErrorOptions& options) {
  const Eigen::Index m = rig.B.rows(), T = rig.B.cols(), nv = m / 3;
  if (M.nRows() != m || M.nCols() != T)
    throw InvalidInput("compareToDense: operator " + M.name() + ": expected " + std::to_string(m) + " x " +
                       std::to_string(T) + " (the rig's B), got " + std::to_string(M.nRows()) + " x " +
                       std::to_string(M.nCols()));
  if (options.clipFrames < 1 || options.randomPoses < 0)
    throw InvalidInput("compareToDense: options: expected clipFrames >= 1 and randomPoses >= 0, got " +
                       std::to_string(options.clipFrames) + " and " + std::to_string(options.randomPoses));
  ErrorReport r;
  std::vector<double> ev(static_cast<std::size_t>(nv), 0.0);
  const EntryErrors ee = entryErrors(rig.B, M, &ev);
  const double err2 = ee.err2, ref2 = ee.ref2;
  r.relativeError = ref2 > 0 ? std::sqrt(err2 / ref2) : std::sqrt(err2);
  if (nv > 0) {
    r.maxVertexError = *std::max_element(ev.begin(), ev.end());
    std::vector<double> s = ev;
    const std::size_t rank = static_cast<std::size_t>(std::ceil(0.99 * static_cast<double>(nv)));
    std::nth_element(s.begin(), s.begin() + static_cast<std::ptrdiff_t>(rank - 1), s.end());
    r.p99VertexError = s[rank - 1];
  }

  // Frames: clips, random poses, all-on.
  Eigen::VectorXf ref(m), got(m), w;
  const int nc = rig.nControls();
  if (!rig.clips.empty()) {
    r.clipMaxVertexError = 0;
    for (const Clip& clip : rig.clips) {
      std::vector<int> control(static_cast<std::size_t>(clip.nChannels()));
      for (int c = 0; c < clip.nChannels(); ++c) control[c] = rig.controlIndex(clip.channels[c]);
      for (int f = 0; f < options.clipFrames; ++f) {
        const double t = clip.startTime() +
                         (options.clipFrames == 1 ? 0.0 : clip.duration() * f / (options.clipFrames - 1));
        const Eigen::VectorXf vals = clip.sample(t);
        Eigen::VectorXf x = Eigen::VectorXf::Zero(nc);
        for (int c = 0; c < clip.nChannels(); ++c)
          if (control[c] >= 0) x[control[c]] = vals[c];
        activate(rig.rules, x, w);
        r.clipMaxVertexError = std::max(r.clipMaxVertexError, frameMaxError(rig, M, w, ref, got));
        ++r.clipFramesSampled;
      }
    }
  }
  std::mt19937 rng(options.seed);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  for (int p = 0; p < options.randomPoses; ++p) {
    Eigen::VectorXf x = Eigen::VectorXf::Zero(nc);
    for (int c = 0; c < nc; ++c)
      if (u01(rng) < 0.3f) x[c] = 1.0f - u01(rng);
    activate(rig.rules, x, w);
    r.poseMaxVertexError = std::max(r.poseMaxVertexError, frameMaxError(rig, M, w, ref, got));
  }
  activate(rig.rules, Eigen::VectorXf::Ones(nc), w);
  r.allOnMaxVertexError = frameMaxError(rig, M, w, ref, got);
  return r;
}

double relativeErrorToDense(const Eigen::MatrixXf& B, const BlendshapeOperator& M) {
  if (M.nRows() != B.rows() || M.nCols() != B.cols())
    throw InvalidInput("relativeErrorToDense: operator " + M.name() + ": expected " + std::to_string(B.rows()) + " x " +
                       std::to_string(B.cols()) + ", got " + std::to_string(M.nRows()) + " x " +
                       std::to_string(M.nCols()));
  const EntryErrors e = entryErrors(B, M, nullptr);
  return e.ref2 > 0 ? std::sqrt(e.err2 / e.ref2) : std::sqrt(e.err2);
}

double medianApplyMs(const BlendshapeOperator& M, int runs, double activeFraction, unsigned seed) {
  if (runs < 1) throw InvalidInput("medianApplyMs: runs: expected >= 1, got " + std::to_string(runs));
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u01(0.0f, 1.0f);
  Eigen::VectorXf w = Eigen::VectorXf::Zero(M.nCols());
  for (Eigen::Index j = 0; j < w.size(); ++j)
    if (u01(rng) < activeFraction) w[j] = 1.0f - u01(rng);
  Eigen::VectorXf d(M.nRows());
  for (int i = 0; i < 2; ++i) M.apply(w.data(), d.data());
  std::vector<double> ms;
  for (int i = 0; i < runs; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    M.apply(w.data(), d.data());
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::nth_element(ms.begin(), ms.begin() + static_cast<std::ptrdiff_t>(ms.size() / 2), ms.end());
  return ms[ms.size() / 2];
}

std::vector<TableRow> representationTable(const Rig& rig, const std::vector<const HssMatrix*>& hss,
                                           const TableOptions& options, const Progress& progress) {
  if (options.runs < 1) throw InvalidInput("representationTable: runs: expected >= 1, got " + std::to_string(options.runs));
  if (!(options.atError >= 0.0 && options.atError < 1.0))
    throw InvalidInput("representationTable: atError: expected 0 (off) or a relative error in (0, 1), got " +
                       describe(options.atError));
  const std::vector<Representation> wanted = options.only.empty() ? allRepresentations() : options.only;
  OperatorOptions oo;
  oo.pcaTau = options.pcaTau;
  const double dense = static_cast<double>(rig.B.size()) * sizeof(float);
  std::vector<TableRow> rows;
  auto measure = [&](const BlendshapeOperator& op, double buildSeconds) -> TableRow& {
    report(progress, "table: " + op.name(), 0.3);
    TableRow r;
    r.name = op.name();
    r.storageBytes = op.storageBytes();
    r.fractionOfDense = dense > 0 ? static_cast<double>(r.storageBytes) / dense : 0.0;
    r.buildSeconds = buildSeconds;
    r.error = compareToDense(rig, op, options.error);
    report(progress, "table: " + op.name(), 0.7);
    r.matvecMs = medianApplyMs(op, options.runs);
    report(progress, "table: " + op.name(), 1.0);
    rows.push_back(r);
    return rows.back();
  };
  auto tuned = [&](double target, const std::string& tunedTo) {
    if (!(target > 0.0 && target < 1.0)) return;  // an exact HSS (or a broken one) has nothing to match
    for (const Representation r : wanted) {
      if (!isTunable(r)) continue;
      report(progress, std::string("table: tuning ") + representationName(r) + " to " + tunedTo, 0.0);
      const Stopwatch sw;
      const TunedBaseline b = tuneToRelativeError(r, rig, target, options.tuneTolerance);
      TableRow& row = measure(*b.op, sw.seconds());
      row.tunedTo = tunedTo;
      row.targetError = target;
      row.parameter = b.parameter;
      row.targetMet = b.met;
    }
  };
  for (const Representation r : wanted) {
    if (traits(r).isHss) continue;  // HSS rows come from `hss`
    report(progress, std::string("table: ") + representationName(r), 0.0);
    const Stopwatch sw;
    auto op = makeOperator(r, rig, nullptr, oo);
    measure(*op, sw.seconds());
  }
  for (const HssMatrix* H : hss) {
    if (!H) continue;
    auto op = makeHssOperator(*H);
    report(progress, "table: " + op->name(), 0.0);
    TableRow& row = measure(*op, 0.0);
    if (const Precision p = storedPrecision(*H); p != Precision::F32) row.name += " " + toString(p);  // "hss-banded fp16"
    const double e = row.error.relativeError;
    const std::string name = row.name;
    if (options.tuneToHss) tuned(e, name);
  }
  if (options.atError > 0) tuned(options.atError, "--at-error");
  return rows;
}

}  // namespace fplay::core
