// banded.cpp — benchmark of the banded Householder basis (core/banded_householder.h) against a dense basis:
// y = G x and x = Gᵀ y versus y = U x and x = Uᵀ y (Eigen GEMV) for leaf-like and transfer-like shapes.
// Prints ns per apply and the floats stored. Single thread.
#include <CLI/CLI.hpp>
#include <Eigen/QR>

#include <chrono>
#include <cstdio>
#include <random>

#include "core/banded_householder.h"

namespace {
template <class F>
double nsPer(int reps, F&& f) {
  const auto t0 = std::chrono::steady_clock::now();
  for (int r = 0; r < reps; ++r) f();
  return std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / reps;
}
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"fplay_bench_banded: banded Householder apply vs dense basis"};
  int reps = 20000;
  app.add_option("--reps", reps, "applies per measurement")->check(CLI::PositiveNumber);
  CLI11_PARSE(app, argc, argv);
  const std::pair<int, int> shapes[] = {{264, 20}, {264, 60}, {132, 40}, {40, 20}, {80, 40}, {120, 100}};
  std::printf("%6s %5s | %10s %10s | %10s %10s | %9s %9s\n", "m", "n", "G x ns", "U x ns", "G^T y ns", "U^T y ns",
              "G floats", "U floats");
  std::mt19937 rng(1);
  std::normal_distribution<float> N(0.0f, 1.0f);
  for (auto [m, n] : shapes) {
    Eigen::MatrixXf A(m, n);
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < m; ++i) A(i, j) = N(rng);
    Eigen::HouseholderQR<Eigen::MatrixXf> qr(A);
    const Eigen::MatrixXf U = qr.householderQ() * Eigen::MatrixXf::Identity(m, n);
    const fplay::core::BandedFactor f = fplay::core::bandedHouseholder(U);
    const Eigen::MatrixXf G = fplay::core::bandedDense(f);  // dense basis of the same size
    Eigen::VectorXf x = Eigen::VectorXf::Random(n), y(m), ym = Eigen::VectorXf::Random(m), xo(n), work(m);
    volatile float sink = 0.0f;
    const double gx = nsPer(reps, [&] {
      fplay::core::bandedApply(m, n, f.v.data(), f.tau.data(), x.data(), y.data());
      sink = sink + y[0];
    });
    const double ux = nsPer(reps, [&] {
      y.noalias() = G * x;
      sink = sink + y[0];
    });
    const double gty = nsPer(reps, [&] {
      fplay::core::bandedApplyT(m, n, f.v.data(), f.tau.data(), ym.data(), xo.data(), work.data());
      sink = sink + xo[0];
    });
    const double uty = nsPer(reps, [&] {
      xo.noalias() = G.transpose() * ym;
      sink = sink + xo[0];
    });
    std::printf("%6d %5d | %10.0f %10.0f | %10.0f %10.0f | %9d %9d\n", m, n, gx, ux, gty, uty, n * (m - n) + n, m * n);
  }
  return 0;
}
