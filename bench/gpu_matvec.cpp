// gpu_matvec.cpp — the paper's GPU comparison (section 5, Table 4) on this machine's CUDA device: o = n + B·w by
// cuBLAS SGEMV and by FacePlay's dense kernel against o = n + P·H·Q·w by the HSS sweeps (dense and banded bases) and by
// the flat HSS form (two launches; fp32, fp16, bf16 storage), on ICT-FaceKit and on the paper-scale SYNTHETIC rig (core/synth_rig.h, generated in-process from ICT).
// Every variant is checked against the CPU reference (relative error) before it is timed.
//   fplay_bench_gpu_matvec [--ict DIR] [--synth paper.glb] [--iters 200] [--tau 1e-3] [--json F]
// Timing: CUDA events around each product, median of `iters` (after 20 warm-up runs). "hot": back-to-back
// products (generators may stay in the 50 MB L2); "cold": a 256 MB device memset between products evicts L2
// first, as other frame work would.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include <cuda_runtime.h>

#include "bench/bench_inputs.h"
#include "bench/gpu_bench.h"
#include "bench/cublas_operator.h"
#include "core/file_io.h"
#include "core/hss_build.h"
#include "core/hss_flat.h"
#include "core/hss_operator.h"
#include "core/rig_io.h"
#include "core/synth_rig.h"
#include "gpu/cuda_check.h"
#include "gpu/dense_gpu.h"
#include "gpu/device_info.h"
#include "gpu/hss_flat_gpu.h"
#include "gpu/hss_gpu.h"

using namespace fplay;
using bench::median;

namespace {

struct DeviceVec {
  float* p = nullptr;
  explicit DeviceVec(std::size_t n) { FPLAY_CUDA_CHECK(cudaMalloc(&p, std::max<std::size_t>(n, 1) * sizeof(float))); }
  ~DeviceVec() { cudaFree(p); }
  DeviceVec(const DeviceVec&) = delete;
  DeviceVec& operator=(const DeviceVec&) = delete;
};

/// ‖a − b‖ / ‖b‖ in double.
double relErr(const std::vector<float>& a, const std::vector<float>& b) {
  const Eigen::Index n = static_cast<Eigen::Index>(a.size());
  const Eigen::VectorXd da = Eigen::Map<const Eigen::VectorXf>(a.data(), n).cast<double>();
  const Eigen::VectorXd db = Eigen::Map<const Eigen::VectorXf>(b.data(), n).cast<double>();
  return (da - db).norm() / std::max(db.norm(), 1e-300);
}


/// Times op.apply(dW, dOut, dBase) with events on op.stream(): {hot median ms, cold median ms}.
template <class Op>
std::pair<double, double> timeOp(Op& op, const float* dW, float* dOut, const float* dBase, int iters, void* flush,
                                 std::size_t flushBytes) {
  cudaEvent_t a, b;
  FPLAY_CUDA_CHECK(cudaEventCreate(&a));
  FPLAY_CUDA_CHECK(cudaEventCreate(&b));
  for (int i = 0; i < 20; ++i) op.apply(dW, dOut, dBase);
  op.synchronize();
  std::vector<double> hot, cold;
  for (int pass = 0; pass < 2; ++pass)
    for (int i = 0; i < iters; ++i) {
      if (pass == 1) FPLAY_CUDA_CHECK(cudaMemsetAsync(flush, i & 0xff, flushBytes, op.stream()));
      FPLAY_CUDA_CHECK(cudaEventRecord(a, op.stream()));
      op.apply(dW, dOut, dBase);
      FPLAY_CUDA_CHECK(cudaEventRecord(b, op.stream()));
      FPLAY_CUDA_CHECK(cudaEventSynchronize(b));
      float ms = 0;
      FPLAY_CUDA_CHECK(cudaEventElapsedTime(&ms, a, b));
      (pass ? cold : hot).push_back(ms);
    }
  cudaEventDestroy(a);
  cudaEventDestroy(b);
  return {median(hot), median(cold)};
}

nlohmann::json benchRig(const std::string& label, const core::Rig& rig, float tau, int iters, void* flush,
                        std::size_t flushBytes) {
  const int R = static_cast<int>(rig.B.rows()), T = static_cast<int>(rig.B.cols());
  std::printf("\n== (%s) %s%s: B %d x %d, dense %.1f MB\n", label.c_str(), rig.name.c_str(),
              rig.synthetic ? " [SYNTHETIC]" : "", R, T, 4.0 * R * static_cast<double>(T) / 1e6);
  std::fflush(stdout);
  // w: a frame's weights (all targets active, as in the paper's timing); base: the neutral n
  std::vector<float> w(static_cast<std::size_t>(T)), base(static_cast<std::size_t>(R));
  for (int j = 0; j < T; ++j) w[static_cast<std::size_t>(j)] = 0.5f + 0.45f * std::sin(1.7f * j);
  for (int v = 0; v < R / 3; ++v)
    for (int c = 0; c < 3; ++c) base[static_cast<std::size_t>(3 * v + c)] = rig.n(v, c);
  std::vector<float> ref(static_cast<std::size_t>(R));
  {
    const Eigen::VectorXf d = rig.B * Eigen::Map<const Eigen::VectorXf>(w.data(), T);
    for (int i = 0; i < R; ++i) ref[static_cast<std::size_t>(i)] = base[static_cast<std::size_t>(i)] + d[i];
  }
  DeviceVec dW(static_cast<std::size_t>(T)), dOut(static_cast<std::size_t>(R)), dBase(static_cast<std::size_t>(R));
  FPLAY_CUDA_CHECK(cudaMemcpy(dW.p, w.data(), w.size() * sizeof(float), cudaMemcpyHostToDevice));
  FPLAY_CUDA_CHECK(cudaMemcpy(dBase.p, base.data(), base.size() * sizeof(float), cudaMemcpyHostToDevice));
  nlohmann::json out = nlohmann::json::array();
  std::printf("%-26s %10s %8s %12s %10s %10s\n", "variant", "MB", "levels", "rel. error", "hot ms", "cold ms");
  auto row = [&](const std::string& name, auto& op, double mb, int levels, double refErr) {
    std::vector<float> got(static_cast<std::size_t>(R), std::numeric_limits<float>::quiet_NaN());
    op.applyHost(w.data(), got.data(), base.data());
    const double err = relErr(got, ref);
    const auto [hot, cold] = timeOp(op, dW.p, dOut.p, dBase.p, iters, flush, flushBytes);
    std::printf("%-26s %10.2f %8d %12.3e %10.4f %10.4f\n", name.c_str(), mb, levels, err, hot, cold);
    std::fflush(stdout);
    out.push_back({{"variant", name}, {"mb", mb}, {"levels", levels}, {"rel_error_vs_dense_cpu", err},
                   {"hss_rel_error", refErr}, {"hot_ms", hot}, {"cold_ms", cold}});
  };
  const double denseMb = 4.0 * R * static_cast<double>(T) / 1e6;
#ifdef FPLAY_HAVE_CUBLAS
  {
    bench::CublasOperator cublas(rig.B.data(), R, T);
    row("dense cuBLAS sgemv", cublas, denseMb, 0, 0.0);
  }
#endif
  {
    gpu::DenseGpu own(rig.B.data(), R, T);
    row("dense fplay kernel", own, denseMb, 0, 0.0);
  }
  for (core::BandedMode m : {core::BandedMode::None, core::BandedMode::All}) {
    core::HssOptions o;
    o.tau = tau;
    o.banded = m;
    const auto t0 = std::chrono::steady_clock::now();
    const core::HssMatrix H = core::buildHss(rig.B, o);
    const double buildS = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    // the HSS approximation error itself (CPU), so the GPU column can be read against it
    std::vector<float> cpu(static_cast<std::size_t>(R));
    core::makeHssOperator(H)->apply(w.data(), cpu.data());
    for (int i = 0; i < R; ++i) cpu[static_cast<std::size_t>(i)] += base[static_cast<std::size_t>(i)];
    const double hssErr = relErr(cpu, ref);
    gpu::HssGpu dev(H);
    std::printf("  %s\n", dev.describe().c_str());
    std::vector<float> got(static_cast<std::size_t>(R));
    dev.applyHost(w.data(), got.data(), base.data());
    std::printf("  (HSS %s built in %.1f s on the CPU; frame error vs dense %.3e; GPU vs CPU sweeps %.2e)\n",
                core::toString(m).c_str(), buildS, hssErr, relErr(got, cpu));
    row(std::string("hss ") + (m == core::BandedMode::None ? "(dense bases)" : "(banded)"), dev,
        static_cast<double>(H.storageBytes()) / 1e6, H.nLevels() - 1, hssErr);
    {  // the flat form of the same H (docs/hss.md "Flat form"): two launches, in every storage precision
      const core::HssFlat flat = core::flattenHss(H);
      for (auto p : {gpu::HssFlatGpuOptions::Precision::Fp32, gpu::HssFlatGpuOptions::Precision::Fp16,
                     gpu::HssFlatGpuOptions::Precision::Bf16}) {
        gpu::HssFlatGpuOptions fo;
        fo.precision = p;
        gpu::HssFlatGpu dev(flat, fo);
        row(std::string("hss flat ") + gpu::HssFlatGpuOptions::precisionName(p) +
                (m == core::BandedMode::None ? " (of dense)" : " (of banded)"),
            dev, static_cast<double>(dev.deviceBytes()) / 1e6, 1, hssErr);
      }
    }
    if (m == core::BandedMode::All) {
      gpu::HssGpuOptions expand;
      expand.expandBanded = true;
      gpu::HssGpu expanded(H, expand);
      row("hss (banded, expanded)", expanded, static_cast<double>(expanded.deviceBytes()) / 1e6, H.nLevels() - 1, hssErr);
    }
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"gpu_matvec: dense (cuBLAS, own kernel) vs HSS sweeps on the CUDA device"};
  bench::RigInputs in;
  std::string jsonOut;
  int iters = 200;
  bench::addRigOptions(cli, in, bench::kIctOption | bench::kSynthOption | bench::kTauOption);
  const std::string &ict = in.ict, &synth = in.synth;
  const float& tau = in.tau;
  cli.add_option("--iters", iters, "timed products per variant and mode (median)")->check(CLI::Range(1, 100000));
  cli.add_option("--json", jsonOut, "also write the figures as JSON");
  CLI11_PARSE(cli, argc, argv);
  try {
    const auto device = bench::announceDevice("gpu_matvec", tau, iters, "products");
    if (!device) return 2;
    const gpu::DeviceInfo& d = *device;
    const std::size_t flushBytes = 256u << 20;
    void* flush = nullptr;
    FPLAY_CUDA_CHECK(cudaMalloc(&flush, flushBytes));
    nlohmann::json all;
    all["device"] = d.name;
    core::Rig ictRig = core::loadRig(ict);
    all["ict"] = benchRig("a", ictRig, tau, iters, flush, flushBytes);
    core::Rig synthRig = bench::loadOrMakeSynthRig(synth, ictRig);
    ictRig = core::Rig();
    all["synthetic"] = benchRig("c", synthRig, tau, iters, flush, flushBytes);
    cudaFree(flush);
    if (!jsonOut.empty()) core::writeFileAtomic(jsonOut, all.dump(2));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gpu_matvec: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
