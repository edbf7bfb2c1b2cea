// cuda_frame_evaluator.cpp — w on the CPU, HssGpu / DenseGpu + FrameGpu on the device, results written into the GL
// VBOs through CUDA–GL interop (or one device → host copy); see cuda_frame_evaluator.h.
#include "app/faceplay/cuda_frame_evaluator.h"

#include <epoxy/gl.h>  // before cuda_gl_interop.h, which includes <GL/gl.h> (epoxy's guard makes that a no-op)

#include <cuda_gl_interop.h>
#include <cuda_runtime.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>

#include "core/error.h"
#include "core/representation.h"
#include "core/rig_rules.h"
#include "gpu/cuda_check.h"
#include "gpu/device_buffer.h"
#include "gpu/device_info.h"
#include "gpu/frame_gpu.h"
#include "gpu/hss_gpu.h"

namespace fplay::app {

bool cudaRunsRepresentation(const std::string& name) {
  return core::findRepresentation(name) && core::traits(*core::findRepresentation(name)).cudaRuns;
}

namespace {

double msSince(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

/// Stage boundaries of one frame on the stream: w copied | matvec | LBS | normals | results in the sink.
enum Stage { kStart, kUploaded, kMatvec, kLbs, kNormals, kDone, kStages };

}  // namespace

struct CudaFrameEvaluator::Impl {
  const core::Rig& rig;
  const core::BlendshapeOperator& M;
  std::string deviceName;
  std::unique_ptr<gpu::HssGpu> hss;
  std::unique_ptr<gpu::DenseGpu> dense;
  std::unique_ptr<gpu::FrameGpu> frame;
  gpu::PinnedBuffer<float> hW;
  gpu::DeviceBuffer<float> dW, dP, dO, dN;  // dO, dN: the host-copy path only (allocated on first use)
  cudaEvent_t events[kStages] = {};
  Eigen::VectorXf w;

  // CUDA–GL interop: the sink's positions and normals VBOs, registered once per buffer pair
  render::GlBufferNames registered;
  cudaGraphicsResource_t resources[2] = {nullptr, nullptr};
  std::string interopError;  ///< why registration failed (then every frame takes the host copy)

  CpuFrameEvaluator cpu;  ///< heatmap frames
  bool heatmap = false;
  std::string transfer;

  Impl(const core::Rig& r, const core::BlendshapeOperator& m, const core::BlendshapeOperator* reference)
      : rig(r), M(m), cpu(r, m, reference) {}
  ~Impl() {
    unregister();
    for (cudaEvent_t& e : events)
      if (e) cudaEventDestroy(e);
  }

  cudaStream_t stream() const { return hss ? hss->stream() : dense->stream(); }
  void matvec() {
    if (hss)
      hss->apply(dW.data(), dP.data(), frame->neutral());
    else
      dense->apply(dW.data(), dP.data(), frame->neutral());
  }

  void unregister() {
    for (cudaGraphicsResource_t& r : resources)
      if (r) {
        cudaGraphicsUnregisterResource(r);  // destructor path: an error here has nowhere to go
        r = nullptr;
      }
    registered = {};
  }

  /// Registers the sink's VBOs when they differ from the registered pair; false (with interopError) when CUDA
  /// cannot register them, e.g. a GL context that is not on the CUDA device.
  bool registerSink(const render::GlBufferNames& names) {
    if (!interopError.empty()) return false;
    if (names.positions == registered.positions && names.normals == registered.normals && resources[0]) return true;
    unregister();
    const unsigned bufs[2] = {names.positions, names.normals};
    for (int i = 0; i < 2; ++i) {
      const cudaError_t e = cudaGraphicsGLRegisterBuffer(&resources[i], bufs[i], cudaGraphicsRegisterFlagsWriteDiscard);
      if (e != cudaSuccess) {
        cudaGetLastError();  // not sticky: clear it so later calls do not report it
        resources[i] = nullptr;
        unregister();
        interopError = std::string("cudaGraphicsGLRegisterBuffer: ") + cudaGetErrorName(e) + ": " +
                       cudaGetErrorString(e);
        return false;
      }
    }
    registered = names;
    return true;
  }

  float* mappedPointer(cudaGraphicsResource_t r, const char* what) {
    void* p = nullptr;
    std::size_t bytes = 0;
    FPLAY_CUDA_CHECK(cudaGraphicsResourceGetMappedPointer(&p, &bytes, r));
    const std::size_t need = sizeof(float) * 3 * static_cast<std::size_t>(rig.nVertices());
    if (bytes < need)
      throw InvalidInput(std::string("CudaFrameEvaluator: sink ") + what + " buffer: expected >= " +
                         std::to_string(need) + " bytes, got " + std::to_string(bytes));
    return static_cast<float*>(p);
  }
};

CudaFrameEvaluator::CudaFrameEvaluator(const core::Rig& rig, const core::BlendshapeOperator& M,
                                       const core::HssMatrix* H, const core::BlendshapeOperator* reference) {
  const std::string name = M.name();
  if (!cudaRunsRepresentation(name))
    throw InvalidInput("CudaFrameEvaluator: representation: expected dense, hss or hss-banded, got \"" + name + "\"");
  if (name != "dense" && !H)
    throw InvalidInput("CudaFrameEvaluator: representation \"" + name + "\": expected its HssMatrix, got none");
  const gpu::DeviceInfo info = gpu::deviceInfo();
  if (!info.available) throw std::runtime_error("CudaFrameEvaluator: no CUDA device: " + info.reason);
  impl_ = std::make_unique<Impl>(rig, M, reference);  // CpuFrameEvaluator checks M against the rig
  Impl& m = *impl_;
  m.deviceName = info.name;
  const int V = rig.nVertices(), T = rig.nTargets();
  if (name == "dense") {
    m.dense = std::make_unique<gpu::DenseGpu>(rig.B.data(), static_cast<int>(rig.B.rows()), T);
  } else {
    m.hss = std::make_unique<gpu::HssGpu>(*H);
    if (m.hss->nRows() != 3 * V || m.hss->nCols() != T)
      throw InvalidInput("CudaFrameEvaluator: " + name + " matrix: expected " + std::to_string(3 * V) + " x " +
                         std::to_string(T) + ", got " + std::to_string(m.hss->nRows()) + " x " +
                         std::to_string(m.hss->nCols()));
  }
  // Self-check before first use: the device product must match the CPU operator (the reference its kernels are
  // tested against) on a fixed, fully populated w. A mismatch is an error, so --device auto falls back to the CPU.
  {
    Eigen::VectorXf w(T);
    for (int j = 0; j < T; ++j) w[j] = 0.3f + 0.6f * std::abs(std::sin(1.3f * static_cast<float>(j) + 0.2f));
    Eigen::VectorXf cpu(3 * static_cast<Eigen::Index>(V)), dev(3 * static_cast<Eigen::Index>(V));
    M.apply(w.data(), cpu.data());
    if (m.dense)
      m.dense->applyHost(w.data(), dev.data());
    else
      m.hss->applyHost(w.data(), dev.data());
    const double ref = cpu.cast<double>().norm();
    const double err = (dev.cast<double>() - cpu.cast<double>()).norm() / std::max(ref, 1e-30);
    if (!(err <= 1e-4))
      throw std::runtime_error("CudaFrameEvaluator: self-check: the device " + name + " product differs from the CPU's by " +
                               std::to_string(err) + " (relative; expected <= 1e-4)");
  }
  m.frame = std::make_unique<gpu::FrameGpu>(rig);
  m.hW = gpu::PinnedBuffer<float>(static_cast<std::size_t>(std::max(T, 1)));
  m.dW = gpu::DeviceBuffer<float>(static_cast<std::size_t>(std::max(T, 1)));
  m.dP = gpu::DeviceBuffer<float>(3 * static_cast<std::size_t>(V));
  for (cudaEvent_t& e : m.events) FPLAY_CUDA_CHECK(cudaEventCreate(&e));
}

CudaFrameEvaluator::~CudaFrameEvaluator() = default;

std::string CudaFrameEvaluator::representation() const { return impl_->M.name(); }

std::string CudaFrameEvaluator::device() const {
  const Impl& m = *impl_;
  std::string d = "CUDA " + m.deviceName;
  if (m.heatmap) d += "; heatmap frames on " + m.cpu.device();
  if (!m.interopError.empty()) d += "; host copy (" + m.interopError + ")";
  return d;
}

const Eigen::VectorXf& CudaFrameEvaluator::weights() const { return impl_->w; }
void CudaFrameEvaluator::setHeatmap(bool on) {
  impl_->cpu.setHeatmap(on);
  impl_->heatmap = on;
}
float CudaFrameEvaluator::maxError() const { return impl_->cpu.maxError(); }
std::string CudaFrameEvaluator::transfer() const { return impl_->transfer; }

void CudaFrameEvaluator::evaluate(const Eigen::VectorXf& x, render::VertexSink& sink, FrameTimings& t) {
  Impl& m = *impl_;
  const int V = m.rig.nVertices(), T = m.rig.nTargets();
  if (sink.nVertices() != V)
    throw InvalidInput("CudaFrameEvaluator: sink: expected " + std::to_string(V) + " vertices, got " +
                       std::to_string(sink.nVertices()));
  if (x.size() != m.rig.nControls())
    throw InvalidInput("CudaFrameEvaluator: x: expected " + std::to_string(m.rig.nControls()) +
                       " control values, got " + std::to_string(x.size()));
  if (m.heatmap) {  // the reference evaluation and the distances are CPU work: the whole frame runs there
    m.cpu.evaluate(x, sink, t);
    m.w = m.cpu.weights();
    m.transfer = "CPU heatmap";
    return;
  }

  const auto tw = std::chrono::steady_clock::now();
  core::activate(m.rig.rules, x, m.w);
  t.weights = msSince(tw);
  std::memcpy(m.hW.data(), m.w.data(), sizeof(float) * T);

  const cudaStream_t s = m.stream();
  const render::GlBufferNames names = sink.glBuffers();
  const bool interop = names.positions && names.normals && m.registerSink(names);
  auto enqueueFrame = [&](float* o, float* N) {
    FPLAY_CUDA_CHECK(cudaEventRecord(m.events[kStart], s));
    FPLAY_CUDA_CHECK(cudaMemcpyAsync(m.dW.data(), m.hW.data(), sizeof(float) * T, cudaMemcpyHostToDevice, s));
    FPLAY_CUDA_CHECK(cudaEventRecord(m.events[kUploaded], s));
    m.matvec();
    FPLAY_CUDA_CHECK(cudaEventRecord(m.events[kMatvec], s));
    m.frame->jawLbs(m.dP.data(), x, o, s);
    FPLAY_CUDA_CHECK(cudaEventRecord(m.events[kLbs], s));
    m.frame->normals(o, N, s);
    FPLAY_CUDA_CHECK(cudaEventRecord(m.events[kNormals], s));
  };
  double hostMs = 0.0;  // host calls of the transfer: map + unmap, or unmapHost
  if (interop) {
    auto t0 = std::chrono::steady_clock::now();
    FPLAY_CUDA_CHECK(cudaGraphicsMapResources(2, m.resources, s));
    try {
      float* o = m.mappedPointer(m.resources[0], "positions");
      float* N = m.mappedPointer(m.resources[1], "normals");
      hostMs += msSince(t0);
      enqueueFrame(o, N);
    } catch (...) {
      cudaGraphicsUnmapResources(2, m.resources, s);  // leave the VBOs usable by GL
      throw;
    }
    t0 = std::chrono::steady_clock::now();
    FPLAY_CUDA_CHECK(cudaGraphicsUnmapResources(2, m.resources, s));  // orders the writes before GL's next use
    hostMs += msSince(t0);
    FPLAY_CUDA_CHECK(cudaEventRecord(m.events[kDone], s));
    FPLAY_CUDA_CHECK(cudaEventSynchronize(m.events[kDone]));
    m.transfer = "GL interop";
  } else {
    if (!m.dO.data()) {
      m.dO = gpu::DeviceBuffer<float>(3 * static_cast<std::size_t>(V));
      m.dN = gpu::DeviceBuffer<float>(3 * static_cast<std::size_t>(V));
    }
    enqueueFrame(m.dO.data(), m.dN.data());
    const std::size_t bytes = sizeof(float) * 3 * static_cast<std::size_t>(V);
    render::HostVertexView v = sink.mapHost(false);  // overlaps the kernels; a wait shows in kNormals → kDone
    try {
      FPLAY_CUDA_CHECK(cudaMemcpyAsync(v.positions, m.dO.data(), bytes, cudaMemcpyDeviceToHost, s));
      FPLAY_CUDA_CHECK(cudaMemcpyAsync(v.normals, m.dN.data(), bytes, cudaMemcpyDeviceToHost, s));
      FPLAY_CUDA_CHECK(cudaEventRecord(m.events[kDone], s));
      FPLAY_CUDA_CHECK(cudaEventSynchronize(m.events[kDone]));
    } catch (...) {
      sink.unmapHost();
      throw;
    }
    const auto t0 = std::chrono::steady_clock::now();
    sink.unmapHost();
    hostMs += msSince(t0);
    m.transfer = names.positions ? "host copy (" + m.interopError + ")" : "host copy";
  }

  auto ms = [&](Stage a, Stage b) {
    float e = 0.0f;
    FPLAY_CUDA_CHECK(cudaEventElapsedTime(&e, m.events[a], m.events[b]));
    return static_cast<double>(e);
  };
  t.matvec = ms(kUploaded, kMatvec);
  t.lbs = ms(kMatvec, kLbs);
  t.normals = ms(kLbs, kNormals);
  t.upload = ms(kStart, kUploaded) + hostMs + (interop ? 0.0 : ms(kNormals, kDone));  // + the device → host copy
  t.heatmap = 0.0;
}

}  // namespace fplay::app
