// reorder.cpp — benchmark of core::reorder() (paper 3.1) on a synthetic V x T block-norm matrix with face-like
// locality: vertices scattered in the unit square, each target a random disc of influence covering ~density of
// the vertices (values fall off linearly to the rim); vertex and target order is random (no input locality).
// Prints the time and the crossing weight before/after for each method. Run with OMP_NUM_THREADS=1 for one core.
#include <CLI/CLI.hpp>

#include <chrono>
#include <cmath>
#include <algorithm>
#include <cstdio>
#include <random>

#include "bench/bench_inputs.h"
#include "core/reorder.h"

int main(int argc, char** argv) {
  CLI::App app{"fplay_bench_reorder: time core::reorder() on a synthetic block-norm matrix"};
  fplay::bench::MatrixInputs mi;
  int levels = 9, passes = 8;
  std::vector<std::string> methods = {"kl", "metis"};
  fplay::bench::addMatrixOptions(app, mi);
  app.add_option("--levels", levels, "bisection depth (-1 = hssLevels)");
  app.add_option("--passes", passes, "KL passes per bisection");
  app.add_option("--method", methods, "methods to time (none, kl, metis)");
  CLI11_PARSE(app, argc, argv);
  const int V = mi.vertices, T = mi.targets;
  const double density = mi.density;
  const unsigned seed = mi.seed;

  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> U(0.0f, 1.0f);
  std::vector<float> px(static_cast<std::size_t>(V)), py(static_cast<std::size_t>(V));
  for (int i = 0; i < V; ++i) px[static_cast<std::size_t>(i)] = U(rng), py[static_cast<std::size_t>(i)] = U(rng);
  const float radius = static_cast<float>(std::sqrt(density / 3.14159265358979));
  Eigen::MatrixXf A = Eigen::MatrixXf::Zero(V, T);
  for (int j = 0; j < T; ++j) {
    const float cx = U(rng), cy = U(rng), amp = 0.5f + U(rng);
    for (int i = 0; i < V; ++i) {
      float dx = std::fabs(px[static_cast<std::size_t>(i)] - cx), dy = std::fabs(py[static_cast<std::size_t>(i)] - cy);
      dx = std::min(dx, 1.0f - dx), dy = std::min(dy, 1.0f - dy);  // torus distance: exact coverage π r²
      const float d = std::hypot(dx, dy);
      if (d < radius) A(i, j) = amp * (1.0f - d / radius);
    }
  }
  const double nnz = static_cast<double>((A.array() > 0.0f).count());
  std::printf("matrix: V=%d T=%d density=%.3f (nnz %.0f), levels=%d, passes=%d, seed=%u\n", V, T, nnz / (double(V) * T),
              nnz, levels, passes, seed);
  for (const std::string& m : methods) {
    fplay::core::ReorderOptions o;
    o.method = fplay::core::parseReorderMethod(m);
    o.levels = levels;
    o.maxPasses = passes;
    o.seed = seed;
    const auto t0 = std::chrono::steady_clock::now();
    const fplay::core::Reordering r = fplay::core::reorder(A, o);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("%-6s %8.2f s   crossing before %.4g  after %.4g  (%.1f%% of before)\n", m.c_str(), s, r.crossingBefore,
                r.crossingAfter, 100.0 * r.crossingAfter / std::max(1e-300, r.crossingBefore));
  }
  return 0;
}
