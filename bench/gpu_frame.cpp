// gpu_frame.cpp — the whole frame from x on this machine's CUDA device (gpu/frame_pipeline.h: x → f(x) → p = n + M w
// → jaw LBS → normals, one CUDA graph per frame) with every device operator in the same pipeline: cuBLAS SGEMV on
// the dense B (the strongest dense baseline), FacePlay's dense kernel, the nested HSS sweeps (dense and banded
// bases) and the flat HSS form in fp32 / fp16 / bf16 storage; then crowds (k characters' weight vectors at once):
// the flat form's batched product against cuBLAS SGEMM. ICT-FaceKit and the paper-scale SYNTHETIC rig.
//   fplay_bench_gpu_frame [--ict DIR] [--synth paper.glb] [--no-synth] [--frames 500] [--tau 1e-3] [--json F]
// Every variant's frame is checked first: o against core::evaluateFrame with the variant's own CPU operator (the
// GPU's error) and with the dense B (the representation's error, also as the max vertex error in mesh units).
// Timing: "frame µs" = CUDA events around one evaluate() (upload of x + graph launch), median over `frames`
// frames, each waited for; "matvec µs" = the operator alone (its apply(), median); "loop µs" = wall time per
// frame of `frames` back-to-back evaluate() calls with one wait at the end (what a player loop sees, host work
// overlapped). Crowd: median ms of one batched product, and µs per character.
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

#include <cuda_runtime.h>

#include "bench/bench_inputs.h"
#include "bench/gpu_bench.h"
#include "bench/cublas_operator.h"
#include "core/blendshape_operator.h"
#include "core/dense_operator.h"
#include "core/file_io.h"
#include "core/hss_build.h"
#include "core/hss_flat.h"
#include "core/hss_operator.h"
#include "core/rig_eval.h"
#include "core/rig_io.h"
#include "gpu/cuda_check.h"
#include "gpu/dense_gpu.h"
#include "gpu/device_buffer.h"
#include "gpu/device_info.h"
#include "gpu/device_operator.h"
#include "gpu/frame_pipeline.h"
#include "gpu/hss_flat_gpu.h"
#include "gpu/hss_gpu.h"

using namespace fplay;
using bench::median;

namespace {

std::vector<float> download(const float* d, std::size_t n) {
  std::vector<float> h(n);
  FPLAY_CUDA_CHECK(cudaMemcpy(h.data(), d, n * sizeof(float), cudaMemcpyDeviceToHost));
  return h;
}

struct Errors {
  double rel = 0, maxVertex = 0;
};
/// ‖o − r‖_F / ‖r‖_F and max_v ‖o_v − r_v‖ (mesh units), in double.
Errors errors(const std::vector<float>& o, const core::Positions& r) {
  Errors e;
  double num = 0, den = 0;
  for (Eigen::Index v = 0; v < r.rows(); ++v) {
    double d2 = 0;
    for (int c = 0; c < 3; ++c) {
      const double d = double(o[std::size_t(3 * v + c)]) - double(r(v, c));
      d2 += d * d;
      den += double(r(v, c)) * double(r(v, c));
    }
    num += d2;
    e.maxVertex = std::max(e.maxVertex, std::sqrt(d2));
  }
  e.rel = std::sqrt(num / std::max(den, 1e-300));
  return e;
}

/// A frame's controls: all active (as in the paper's timing), varying per frame.
Eigen::VectorXf controls(int C, int frame) {
  Eigen::VectorXf x(C);
  for (int c = 0; c < C; ++c) x[c] = 0.5f + 0.45f * std::sin(1.7f * c + 0.1f * frame);
  return x;
}

struct Variant {
  std::string name;
  const core::BlendshapeOperator* cpu;  ///< its own CPU operator (the GPU's error is measured against it)
  double storageMb;
  std::function<std::unique_ptr<gpu::DeviceOperator>()> make;
};

nlohmann::json benchFrames(const core::Rig& rig, const std::vector<Variant>& variants, int frames) {
  const int V = rig.nVertices(), C = rig.nControls();
  const auto dense = core::makeDenseOperator(rig.B);
  const Eigen::VectorXf x0 = controls(C, 0);
  const core::Frame exact = core::evaluateFrame(rig, *dense, x0);
  gpu::DeviceBuffer<float> d_o(3 * std::size_t(V)), d_N(3 * std::size_t(V));
  gpu::DeviceBuffer<float> d_w(std::size_t(rig.nTargets())), d_p(3 * std::size_t(V));
  FPLAY_CUDA_CHECK(cudaMemcpy(d_w.data(), exact.w.data(), d_w.bytes(), cudaMemcpyHostToDevice));
  nlohmann::json out = nlohmann::json::array();
  std::printf("%-24s %9s %11s %11s %12s %10s %10s %10s\n", "variant", "MB", "gpu error", "rel. error", "max v. err",
              "frame µs", "matvec µs", "loop µs");
  for (const Variant& var : variants) {
    gpu::FramePipeline pipe(rig, var.make());
    // correctness first: against its own CPU operator, and against dense B
    pipe.evaluate(x0, d_o.data(), d_N.data());
    pipe.synchronize();
    const std::vector<float> o = download(d_o.data(), 3 * std::size_t(V));
    const core::Frame own = core::evaluateFrame(rig, *var.cpu, x0);
    const Errors gpuErr = errors(o, own.positions), repErr = errors(o, exact.positions);
    // one frame at a time (each waited for)
    cudaEvent_t a, b;
    FPLAY_CUDA_CHECK(cudaEventCreate(&a));
    FPLAY_CUDA_CHECK(cudaEventCreate(&b));
    for (int i = 0; i < 20; ++i) pipe.evaluate(controls(C, i), d_o.data(), d_N.data());
    pipe.synchronize();
    std::vector<double> frameUs, matvecUs;
    std::vector<Eigen::VectorXf> xs;
    for (int i = 0; i < frames; ++i) xs.push_back(controls(C, i));
    for (int i = 0; i < frames; ++i) {
      FPLAY_CUDA_CHECK(cudaEventRecord(a, pipe.stream()));
      pipe.evaluate(xs[std::size_t(i)], d_o.data(), d_N.data());
      FPLAY_CUDA_CHECK(cudaEventRecord(b, pipe.stream()));
      FPLAY_CUDA_CHECK(cudaEventSynchronize(b));
      float ms = 0;
      FPLAY_CUDA_CHECK(cudaEventElapsedTime(&ms, a, b));
      frameUs.push_back(1e3 * ms);
    }
    for (int i = 0; i < frames; ++i) {
      FPLAY_CUDA_CHECK(cudaEventRecord(a, pipe.stream()));
      pipe.op().apply(d_w.data(), d_p.data(), nullptr);
      FPLAY_CUDA_CHECK(cudaEventRecord(b, pipe.stream()));
      FPLAY_CUDA_CHECK(cudaEventSynchronize(b));
      float ms = 0;
      FPLAY_CUDA_CHECK(cudaEventElapsedTime(&ms, a, b));
      matvecUs.push_back(1e3 * ms);
    }
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < frames; ++i) pipe.evaluate(xs[std::size_t(i)], d_o.data(), d_N.data());
    pipe.synchronize();
    const double loopUs = 1e6 * std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() / frames;
    cudaEventDestroy(a);
    cudaEventDestroy(b);
    const double f = median(frameUs), m = median(matvecUs);
    std::printf("%-24s %9.2f %11.2e %11.3e %12.3e %10.1f %10.1f %10.1f\n", var.name.c_str(), var.storageMb, gpuErr.rel,
                repErr.rel, repErr.maxVertex, f, m, loopUs);
    std::fflush(stdout);
    out.push_back({{"variant", var.name}, {"describe", pipe.describe()}, {"mb", var.storageMb},
                   {"device_mb", double(pipe.deviceBytes()) / 1e6}, {"gpu_rel_error", gpuErr.rel},
                   {"rel_error_vs_dense", repErr.rel}, {"max_vertex_error", repErr.maxVertex}, {"frame_us", f},
                   {"matvec_us", m}, {"loop_us", loopUs}});
  }
  return out;
}

/// Crowds: k weight vectors at once. Checks each batched product against k single products first.
nlohmann::json benchCrowd(const core::Rig& rig, const core::HssFlat& flat, int iters) {
  const int R = int(rig.B.rows()), T = int(rig.B.cols());
  nlohmann::json out = nlohmann::json::array();
  std::printf("\ncrowd: OUT = n 1ᵀ + M W for k characters (median of %d batched products)\n", iters);
  std::printf("%-24s %6s %12s %10s %12s\n", "variant", "k", "rel. error", "batch ms", "µs/character");
  gpu::DeviceBuffer<float> d_base = gpu::uploadBuffer(rig.n.data(), std::size_t(R));
  for (int k : {1, 16, 64, 256}) {
    std::mt19937 rng(7);
    std::uniform_real_distribution<float> u(0.0f, 1.0f);
    std::vector<float> W(std::size_t(T) * k);
    for (float& v : W) v = u(rng);
    gpu::DeviceBuffer<float> d_W = gpu::uploadBuffer(W.data(), W.size());
    gpu::DeviceBuffer<float> d_Out(std::size_t(R) * k);
    // reference: the dense product on the CPU for column 0 and column k-1
    auto check = [&](const std::vector<float>& got) {
      double num = 0, den = 0;
      for (int c : {0, k - 1}) {
        const Eigen::VectorXf ref =
            rig.B * Eigen::Map<const Eigen::VectorXf>(W.data() + std::size_t(c) * T, T) +
            Eigen::Map<const Eigen::VectorXf>(rig.n.data(), R);
        for (int i = 0; i < R; ++i) {
          const double d = double(got[std::size_t(c) * R + i]) - double(ref[i]);
          num += d * d;
          den += double(ref[i]) * double(ref[i]);
        }
      }
      return std::sqrt(num / den);
    };
    auto timeIt = [&](const std::string& name, cudaStream_t s, const std::function<void()>& run) {
      run();
      FPLAY_CUDA_CHECK(cudaStreamSynchronize(s));
      const double err = check(download(d_Out.data(), d_Out.size()));
      cudaEvent_t a, b;
      FPLAY_CUDA_CHECK(cudaEventCreate(&a));
      FPLAY_CUDA_CHECK(cudaEventCreate(&b));
      std::vector<double> ms;
      for (int i = 0; i < iters; ++i) {
        FPLAY_CUDA_CHECK(cudaEventRecord(a, s));
        run();
        FPLAY_CUDA_CHECK(cudaEventRecord(b, s));
        FPLAY_CUDA_CHECK(cudaEventSynchronize(b));
        float t = 0;
        FPLAY_CUDA_CHECK(cudaEventElapsedTime(&t, a, b));
        ms.push_back(t);
      }
      cudaEventDestroy(a);
      cudaEventDestroy(b);
      const double m = median(ms);
      std::printf("%-24s %6d %12.3e %10.4f %12.2f\n", name.c_str(), k, err, m, 1e3 * m / k);
      std::fflush(stdout);
      out.push_back({{"variant", name}, {"k", k}, {"rel_error_vs_dense", err}, {"batch_ms", m},
                     {"us_per_character", 1e3 * m / k}});
    };
#ifdef FPLAY_HAVE_CUBLAS
    {
      bench::CublasOperator cublas(rig.B.data(), R, T);
      timeIt("dense cuBLAS sgemm", cublas.stream(),
             [&] { cublas.applyBatch(d_W.data(), k, d_Out.data(), d_base.data()); });
    }
#endif
    for (auto p : {gpu::HssFlatGpuOptions::Precision::Fp32, gpu::HssFlatGpuOptions::Precision::Fp16}) {
      gpu::HssFlatGpuOptions o;
      o.precision = p;
      gpu::HssFlatGpu dev(flat, o);
      timeIt(std::string("hss flat ") + gpu::HssFlatGpuOptions::precisionName(p), dev.stream(),
             [&] { dev.applyBatch(d_W.data(), k, d_Out.data(), d_base.data()); });
    }
  }
  return out;
}

nlohmann::json benchRig(const std::string& label, const core::Rig& rig, float tau, int frames) {
  const int R = int(rig.B.rows()), T = int(rig.B.cols());
  std::printf("\n== (%s) %s%s: V %d, T %d, C %d, jaw %s; dense B %.1f MB\n", label.c_str(), rig.name.c_str(),
              rig.synthetic ? " [SYNTHETIC]" : "", rig.nVertices(), T, rig.nControls(), rig.jaw.present ? "yes" : "no",
              4.0 * R * double(T) / 1e6);
  std::fflush(stdout);
  core::HssOptions o;
  o.tau = tau;
  const core::HssMatrix H = core::buildHss(rig.B, o);
  o.banded = core::BandedMode::All;
  const core::HssMatrix Hb = core::buildHss(rig.B, o);
  auto flat = std::make_shared<const core::HssFlat>(core::flattenHss(H));
  const auto dense = core::makeDenseOperator(rig.B);
  const auto hssCpu = core::makeHssOperator(H), hssbCpu = core::makeHssOperator(Hb);
  const auto flatCpu = core::makeHssFlatOperator(flat);
  const double denseMb = 4.0 * R * double(T) / 1e6;
  std::vector<Variant> variants;
#ifdef FPLAY_HAVE_CUBLAS
  variants.push_back({"dense cuBLAS sgemv", dense.get(), denseMb,
                      [&] { return std::make_unique<bench::CublasOperator>(rig.B.data(), R, T); }});
#endif
  variants.push_back({"dense fplay kernel", dense.get(), denseMb, [&] { return gpu::makeDeviceOperator(rig.B, nullptr); }});
  variants.push_back({"hss nested (dense bases)", hssCpu.get(), double(H.storageBytes()) / 1e6,
                      [&] { return gpu::makeDeviceOperator(rig.B, &H); }});
  variants.push_back({"hss nested (banded)", hssbCpu.get(), double(Hb.storageBytes()) / 1e6,
                      [&] { return gpu::makeDeviceOperator(rig.B, &Hb); }});
  for (auto p : {gpu::HssFlatGpuOptions::Precision::Fp32, gpu::HssFlatGpuOptions::Precision::Fp16,
                 gpu::HssFlatGpuOptions::Precision::Bf16}) {
    const double bytesPer = p == gpu::HssFlatGpuOptions::Precision::Fp32 ? 4.0 : 2.0;
    variants.push_back({std::string("hss flat ") + gpu::HssFlatGpuOptions::precisionName(p), flatCpu.get(),
                        double(flat->storageBytes()) * bytesPer / 4.0 / 1e6, [&flat, p] {
                          gpu::HssFlatGpuOptions fo;
                          fo.precision = p;
                          return gpu::makeDeviceOperator(*flat, fo);
                        }});
  }
  nlohmann::json j;
  j["frames"] = benchFrames(rig, variants, frames);
  j["crowd"] = benchCrowd(rig, *flat, std::max(10, frames / 10));
  return j;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App cli{"gpu_frame: the whole frame from x on the CUDA device, every operator in the same pipeline"};
  bench::RigInputs in;
  std::string jsonOut;
  int frames = 500;
  bench::addRigOptions(cli, in);
  const std::string &ict = in.ict, &synth = in.synth;
  const float& tau = in.tau;
  const bool& noSynth = in.noSynth;
  cli.add_option("--frames", frames, "timed frames per variant (median)")->check(CLI::Range(1, 100000));
  cli.add_option("--json", jsonOut, "also write the figures as JSON");
  CLI11_PARSE(cli, argc, argv);
  try {
    const auto device = bench::announceDevice("gpu_frame", tau, frames, "frames");
    if (!device) return 2;
    const gpu::DeviceInfo& d = *device;
    nlohmann::json all;
    all["device"] = d.name;
    core::Rig ictRig = core::loadRig(ict);
    all["ict"] = benchRig("a", ictRig, tau, frames);
    if (!noSynth) {
      core::Rig synthRig = bench::loadOrMakeSynthRig(synth, ictRig);
      ictRig = core::Rig();
      all["synthetic"] = benchRig("c", synthRig, tau, frames);
    }
    if (!jsonOut.empty()) core::writeFileAtomic(jsonOut, all.dump(2));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gpu_frame: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
