// hss_bench.cpp — dev benchmark of the HSS pipeline (core/hss_build.h, core/hss_operator.h) on a synthetic
// blendshape-like matrix: build time split (reorder / HSS / banded), storage % of dense, relative Frobenius error,
// matvec ms vs Eigen's dense GEMV (single-thread, and the row-blocked OpenMP DenseOperator) in the same run.
// --precision fp16 / bf16 stores the generators in half precision (core/hss_precision.h); --batch K also times
// applyBatch with K vectors (ms per batch); --vblock-fp16 EPS also times the fp16 vertex-block baseline at that
// drop tolerance (apply, and applyBatch with --batch).
//
// Synthetic matrix (marked synthetic in every report): V vertices on a w x w grid (w = ceil(sqrt V)), numbered in a
// mesh-like order (--vertex-order: "rows" scanline, "hilbert" space-filling curve, "random"); T targets, each a
// smooth compactly supported bump of radius sqrt(density/π) (so ~`density` of the vertices move per target) with a
// slowly varying 3D direction, columns in random order. Usage:
//   fplay_bench_hss --vertices 45000 --targets 720 --tau 1e-3 --reorder kl --banded all --reps 50
#include <CLI/CLI.hpp>
#include <omp.h>
#include <Eigen/Core>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "bench/bench_inputs.h"
#include "core/dense_operator.h"
#include "core/hss_build.h"
#include "core/hss_operator.h"
#include "core/hss_precision.h"
#include "core/sparse_operators.h"

using namespace fplay;

namespace {
using Clock = std::chrono::steady_clock;

// Hilbert index of (x, y) on an n x n grid (n a power of two).
long hilbertIndex(long n, long x, long y) {
  long d = 0;
  for (long s = n / 2; s > 0; s /= 2) {
    const long rx = (x & s) > 0, ry = (y & s) > 0;
    d += s * s * ((3 * rx) ^ ry);
    if (ry == 0) {
      if (rx == 1) {
        x = s - 1 - x;
        y = s - 1 - y;
      }
      std::swap(x, y);
    }
  }
  return d;
}

Eigen::MatrixXf synthMatrix(int V, int T, double density, const std::string& order, unsigned seed) {
  std::mt19937 rng(seed);
  const int w = static_cast<int>(std::ceil(std::sqrt(static_cast<double>(V))));
  // grid cell of each vertex index, in the requested numbering
  std::vector<int> cell(static_cast<std::size_t>(V));
  std::iota(cell.begin(), cell.end(), 0);
  if (order == "hilbert") {
    long n = 1;
    while (n < w) n *= 2;
    std::sort(cell.begin(), cell.end(), [&](int a, int b) {
      return hilbertIndex(n, a % w, a / w) < hilbertIndex(n, b % w, b / w);
    });
  } else if (order == "random") {
    std::shuffle(cell.begin(), cell.end(), rng);
  }
  std::vector<float> px(static_cast<std::size_t>(V)), py(static_cast<std::size_t>(V));
  for (int v = 0; v < V; ++v) {
    px[static_cast<std::size_t>(v)] = (static_cast<float>(cell[static_cast<std::size_t>(v)] % w) + 0.5f) / static_cast<float>(w);
    py[static_cast<std::size_t>(v)] = (static_cast<float>(cell[static_cast<std::size_t>(v)] / w) + 0.5f) / static_cast<float>(w);
  }
  const float r0 = static_cast<float>(std::sqrt(density / M_PI));
  Eigen::MatrixXf B = Eigen::MatrixXf::Zero(3 * static_cast<Eigen::Index>(V), T);
#pragma omp parallel for schedule(dynamic, 4)
  for (int j = 0; j < T; ++j) {
    std::mt19937 g(seed * 7919u + static_cast<unsigned>(j));
    std::uniform_real_distribution<float> a01(0.0f, 1.0f), a11(-1.0f, 1.0f);
    const float r = r0 * (0.8f + 0.4f * a01(g)) * 1.15f;  // a bit larger than r0: bumps near the border get cut
    const float cx = a01(g), cy = a01(g);
    const float d[3] = {a11(g), a11(g), a11(g)};
    const float fx = 4.0f * a11(g), fy = 4.0f * a11(g), amp = 0.2f + a01(g);
    for (int v = 0; v < V; ++v) {
      const float x = px[static_cast<std::size_t>(v)], y = py[static_cast<std::size_t>(v)];
      const float s = std::hypot(x - cx, y - cy) / r;
      if (s >= 1.0f) continue;
      const float bump = amp * (1.0f - s * s) * (1.0f - s * s);
      for (int c = 0; c < 3; ++c)
        B(3 * static_cast<Eigen::Index>(v) + c, j) = bump * (d[c] + 0.4f * std::sin(fx * x + fy * y + 1.7f * static_cast<float>(c)));
    }
  }
  return B;
}

double blockDensity(const Eigen::MatrixXf& B) {
  long nz = 0;
  for (Eigen::Index j = 0; j < B.cols(); ++j)
    for (Eigen::Index v = 0; v < B.rows() / 3; ++v) nz += B.block<3, 1>(3 * v, j).squaredNorm() > 1e-12f;
  return static_cast<double>(nz) / (static_cast<double>(B.rows() / 3) * static_cast<double>(B.cols()));
}

template <class F>
double medianMs(int reps, F&& f) {
  std::vector<double> t;
  f();  // warm-up
  for (int i = 0; i < reps; ++i) {
    const auto t0 = Clock::now();
    f();
    t.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  std::sort(t.begin(), t.end());
  return t[t.size() / 2];
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"fplay_bench_hss: HSS build / storage / error / matvec on a synthetic blendshape matrix"};
  bench::MatrixInputs mi;
  int reps = 30;
  float tau = 1e-3f;
  std::vector<int> levelsList = {-1};
  std::string reorder = "kl", order = "hilbert";
  std::vector<std::string> bandedList = {"none", "all"};
  std::vector<int> threadsList;
  std::string precision = "fp32";
  int batch = 0;
  float vblockEps = -1.0f;
  const int maxThreads = omp_get_max_threads();
  cli.add_option("--threads", threadsList, "also time the HSS matvec with these OpenMP thread counts");
  bench::addMatrixOptions(cli, mi);
  cli.add_option("--tau", tau, "HSS truncation tolerance");
  cli.add_option("--levels", levelsList, "tree depths to try (-1 = hssLevels)");
  cli.add_option("--reorder", reorder, "none | kl | metis");
  cli.add_option("--banded", bandedList, "banded modes to try: none all transfer");
  cli.add_option("--vertex-order", order, "rows | hilbert | random");
  cli.add_option("--reps", reps, "matvec repetitions (median reported)");
  cli.add_option("--precision", precision, "generator storage: fp32 | fp16 | bf16");
  cli.add_option("--batch", batch, "also time applyBatch with this many vectors (ms per batch)");
  cli.add_option("--vblock-fp16", vblockEps, "also time vblock-fp16 at this drop tolerance");
  CLI11_PARSE(cli, argc, argv);
  const int V = mi.vertices, T = mi.targets;
  const double density = mi.density;
  const unsigned seed = mi.seed;

  const auto tg = Clock::now();
  const Eigen::MatrixXf B = synthMatrix(V, T, density, order, seed);
  std::printf("synthetic matrix: %d x %d (V=%d), block density %.3f, vertex order %s, generated in %.1f s\n",
              static_cast<int>(B.rows()), T, V, blockDensity(B), order.c_str(),
              std::chrono::duration<double>(Clock::now() - tg).count());
  const double denseBytes = static_cast<double>(B.size()) * sizeof(float);
  const double normB = B.cast<double>().norm();

  // dense references
  Eigen::VectorXf w = Eigen::VectorXf::Random(T), d(B.rows()), dh(B.rows());
  Eigen::setNbThreads(1);
  const double gemv1 = medianMs(reps, [&] { d.noalias() = B * w; });
  const auto denseOp = core::makeDenseOperator(std::make_shared<const Eigen::MatrixXf>(B));
  const double gemvOmp = medianMs(reps, [&] { denseOp->apply(w.data(), d.data()); });
  std::printf("dense: %.1f MB, Eigen GEMV 1 thread %.2f ms, DenseOperator (OpenMP rows) %.2f ms\n", denseBytes / 1e6, gemv1, gemvOmp);
  const Eigen::MatrixXf W = Eigen::MatrixXf::Random(T, std::max(batch, 1));
  Eigen::MatrixXf DW(B.rows(), std::max(batch, 1));
  /// " batch K: X ms;" for op, or "" without --batch
  auto batchMs = [&](const core::BlendshapeOperator& op) {
    if (batch <= 0) return std::string();
    const double ms = medianMs(reps, [&] { op.applyBatch(W.data(), batch, DW.data()); });
    return " batch " + std::to_string(batch) + ": " + std::to_string(ms) + " ms;";
  };
  if (vblockEps >= 0.0f) {
    const auto vb = core::makeVertexBlockFp16Operator(B, vblockEps);
    const double ms = medianMs(reps, [&] { vb->apply(w.data(), dh.data()); });
    std::printf("vblock-fp16 eps %.1e: storage %.2f%% of dense | apply %.3f ms;%s\n", static_cast<double>(vblockEps),
                100.0 * static_cast<double>(vb->storageBytes()) / denseBytes, ms, batchMs(*vb).c_str());
  }

  for (int levels : levelsList) {
    for (const std::string& bm : bandedList) {
      core::HssOptions o;
      o.tau = tau;
      o.levels = levels;
      o.banded = core::parseBandedMode(bm);
      o.reorder.method = core::parseReorderMethod(reorder);
      o.precision = core::parsePrecision(precision);
      core::HssBuildTimings tm;
      const auto t0 = Clock::now();
      const core::HssMatrix H = core::buildHss(B, o, {}, &tm);
      const double total = std::chrono::duration<double>(Clock::now() - t0).count();
      const auto op = core::makeHssOperator(H);
      // error via the batched product with the identity (P·H·Q column by column), in chunks
      double errSq = 0;
      const int chunk = 64;
      Eigen::MatrixXf D(B.rows(), chunk);
      for (int j0 = 0; j0 < T; j0 += chunk) {
        const int k = std::min(chunk, T - j0);
        Eigen::MatrixXf E = Eigen::MatrixXf::Zero(T, k);
        for (int c = 0; c < k; ++c) E(j0 + c, c) = 1.0f;
        op->applyBatch(E.data(), k, D.data());
        errSq += (D.leftCols(k).cast<double>() - B.middleCols(j0, k).cast<double>()).squaredNorm();
      }
      const double hssMs = medianMs(reps, [&] { op->apply(w.data(), dh.data()); });
      std::string perThreads;
      for (int nt : threadsList) {
        omp_set_num_threads(nt);
        const double ms = medianMs(reps, [&] { op->apply(w.data(), dh.data()); });
        perThreads += " " + std::to_string(nt) + "T " + std::to_string(ms) + " ms;" + batchMs(*op);
      }
      omp_set_num_threads(maxThreads);
      if (threadsList.empty()) perThreads = batchMs(*op);
      d.noalias() = B * w;
      const double mvErr = (dh - d).norm() / d.norm();
      std::size_t leafD = 0, leafU = 0, leafV = 0, inner = 0;
      int maxKu = 0;
      for (const core::HssNode& n : H.nodes) {
        const std::size_t u = n.uBanded ? n.Ub.v.size() + n.Ub.tau.size() : n.U.size();
        const std::size_t v = n.vBanded ? n.Vb.v.size() + n.Vb.tau.size() : n.V.size();
        maxKu = std::max(maxKu, n.ku());
        if (n.isLeaf()) leafD += n.D.size(), leafU += u, leafV += v;
        else inner += u + v + n.B01.size() + n.B10.size();
      }
      const double sb = static_cast<double>(H.storageBytes());
      std::printf(
          "levels %d (L=%d) banded %-8s %s tau %.0e | build %.1f s (reorder %.1f, hss %.1f, banded %.1f) | storage %.2f MB "
          "= %.2f%% of dense [leaf D %.2f%% U %.2f%% V %.2f%%, inner %.2f%%] | rel.err %.4f%% (bound %.4f%%) | "
          "matvec %.3f ms (%.1fx vs GEMV 1 thread, %.1fx vs DenseOperator), rel.err %.2e | max ku %d |%s\n",
          levels, H.nLevels() - 1, bm.c_str(), precision.c_str(), static_cast<double>(tau), total, tm.reorderSeconds, tm.hssSeconds,
          tm.bandedSeconds, sb / 1e6, 100 * sb / denseBytes, 400.0 * static_cast<double>(leafD) / denseBytes,
          400.0 * static_cast<double>(leafU) / denseBytes, 400.0 * static_cast<double>(leafV) / denseBytes,
          400.0 * static_cast<double>(inner) / denseBytes, 100 * std::sqrt(errSq) / normB,
          100 * tm.discardedFrobenius / tm.normFrobenius, hssMs, gemv1 / hssMs, gemvOmp / hssMs, mvErr, maxKu, perThreads.c_str());
      std::fflush(stdout);
    }
  }
  return 0;
}
