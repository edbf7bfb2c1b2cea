// cuda_frame_evaluator.cpp — w on the CPU, HssGpu / DenseGpu + FrameGpu on the device (and the heatmap against a
// device copy of the dense reference), results written into the GL VBOs through CUDA–GL interop
// (cuda_gl_interop.h) or one device → host copy; see cuda_frame_evaluator.h.
#include "app/faceplay/cuda_frame_evaluator.h"

#include <cuda_runtime.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <functional>

#include "app/faceplay/cuda_gl_interop.h"
#include "core/dense_operator.h"
#include "core/error.h"
#include "core/representation.h"
#include "core/rig_rules.h"
#include "core/stopwatch.h"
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

/// Stage boundaries of one frame on the stream: w copied | matvec | LBS | normals | heatmap | results in the sink.
enum Stage { kStart, kUploaded, kMatvec, kLbs, kNormals, kHeatmap, kDone, kStages };

/// Before first use of an uploaded matrix: its device product must match the CPU operator (the reference its
/// kernels are tested against) on a fixed, fully populated w. A mismatch is an error, so --device auto falls back to
/// the CPU.
void selfCheck(const std::string& what, const core::BlendshapeOperator& cpuOperator,
               const std::function<void(const float* w, float* out)>& deviceApplyHost) {
  const Eigen::Index T = cpuOperator.nCols(), R = cpuOperator.nRows();
  Eigen::VectorXf w(T);
  for (Eigen::Index j = 0; j < T; ++j) w[j] = 0.3f + 0.6f * std::abs(std::sin(1.3f * static_cast<float>(j) + 0.2f));
  Eigen::VectorXf cpu(R), dev(R);
  cpuOperator.apply(w.data(), cpu.data());
  deviceApplyHost(w.data(), dev.data());
  const double ref = cpu.cast<double>().norm();
  const double err = (dev.cast<double>() - cpu.cast<double>()).norm() / std::max(ref, 1e-30);
  if (!(err <= 1e-4))
    throw std::runtime_error("CudaFrameEvaluator: self-check: the device " + what + " product differs from the CPU's by " +
                             std::to_string(err) + " (relative; expected <= 1e-4)");
}

}  // namespace

struct CudaFrameEvaluator::Impl {
  const core::Rig& rig;
  const core::BlendshapeOperator& M;
  const core::DenseOperator* reference;  ///< heatmap reference (CPU), or null: no heatmap
  std::string deviceName;
  std::unique_ptr<gpu::HssGpu> hss;
  std::unique_ptr<gpu::DenseGpu> dense;
  std::unique_ptr<gpu::DenseGpu> referenceUpload;  ///< the reference's B when it is not `dense`'s (first heatmap frame)
  gpu::DenseGpu* referenceGpu = nullptr;           ///< dense or referenceUpload once the heatmap has run
  std::unique_ptr<gpu::FrameGpu> frame;
  gpu::PinnedBuffer<float> hW, hMaxE;
  gpu::DeviceBuffer<float> dW, dP, dO, dN;     // dO, dN: the host-copy path only (allocated on first use)
  gpu::DeviceBuffer<float> dRef, dE, dMaxE;   // heatmap: o_ref, e (host-copy path), max e (allocated on first use)
  cudaEvent_t events[kStages] = {};
  cudaEvent_t referenceDone = nullptr;
  Eigen::VectorXf w;
  CudaGlInterop interop;
  bool heatmap = false;
  float maxError = 0.0f;
  std::string transfer;

  Impl(const core::Rig& r, const core::BlendshapeOperator& m, const core::DenseOperator* ref)
      : rig(r), M(m), reference(ref) {}
  ~Impl() {
    for (cudaEvent_t& e : events)
      if (e) cudaEventDestroy(e);
    if (referenceDone) cudaEventDestroy(referenceDone);
  }

  cudaStream_t stream() const { return hss ? hss->stream() : dense->stream(); }
  void matvec() {
    if (hss)
      hss->apply(dW.data(), dP.data(), frame->neutral());
    else
      dense->apply(dW.data(), dP.data(), frame->neutral());
  }

  /// The device copy of the heatmap reference: `dense` when the representation is dense over the same B, else the
  /// reference's matrix uploaded (and self-checked) once, on the first heatmap frame.
  gpu::DenseGpu& ensureReference() {
    if (referenceGpu) return *referenceGpu;
    const Eigen::MatrixXf& B = reference->matrix();
    if (dense && B.data() == rig.B.data()) {
      referenceGpu = dense.get();
    } else {
      referenceUpload = std::make_unique<gpu::DenseGpu>(B.data(), static_cast<int>(B.rows()), static_cast<int>(B.cols()));
      selfCheck("dense (heatmap reference)", *reference,
                [&](const float* w, float* out) { referenceUpload->applyHost(w, out); });
      referenceGpu = referenceUpload.get();
    }
    const std::size_t V = static_cast<std::size_t>(rig.nVertices());
    dRef = gpu::DeviceBuffer<float>(3 * V);
    dMaxE = gpu::DeviceBuffer<float>(1);
    hMaxE = gpu::PinnedBuffer<float>(1);
    FPLAY_CUDA_CHECK(cudaEventCreateWithFlags(&referenceDone, cudaEventDisableTiming));
    return *referenceGpu;
  }

  /// Enqueues one frame on stream s: w's copy, p = n + M w, o = LBS_jaw(p), N; with the heatmap also
  /// o_ref = LBS_jaw(n + B w) (on the reference's stream, after N), e_v = ‖o_v − o_ref,v‖₂ into e and max_v e_v
  /// into hMaxE. e may be null when the heatmap is off.
  void enqueueFrame(cudaStream_t s, const gpu::JawAffine& T, float* o, float* N, float* e) {
    FPLAY_CUDA_CHECK(cudaEventRecord(events[kStart], s));
    FPLAY_CUDA_CHECK(cudaMemcpyAsync(dW.data(), hW.data(), sizeof(float) * static_cast<std::size_t>(rig.nTargets()),
                                     cudaMemcpyHostToDevice, s));
    FPLAY_CUDA_CHECK(cudaEventRecord(events[kUploaded], s));
    matvec();
    FPLAY_CUDA_CHECK(cudaEventRecord(events[kMatvec], s));
    frame->jawLbs(dP.data(), T, o, s);
    FPLAY_CUDA_CHECK(cudaEventRecord(events[kLbs], s));
    frame->normals(o, N, s);
    FPLAY_CUDA_CHECK(cudaEventRecord(events[kNormals], s));
    if (heatmap) {
      gpu::DenseGpu& ref = *referenceGpu;
      const cudaStream_t rs = ref.stream();
      FPLAY_CUDA_CHECK(cudaStreamWaitEvent(rs, events[kNormals], 0));
      ref.apply(dW.data(), dRef.data(), frame->neutral());
      frame->jawLbs(dRef.data(), T, dRef.data(), rs);
      FPLAY_CUDA_CHECK(cudaEventRecord(referenceDone, rs));
      FPLAY_CUDA_CHECK(cudaStreamWaitEvent(s, referenceDone, 0));
      frame->vertexDistances(o, dRef.data(), e, dMaxE.data(), s);
      FPLAY_CUDA_CHECK(cudaMemcpyAsync(hMaxE.data(), dMaxE.data(), sizeof(float), cudaMemcpyDeviceToHost, s));
    }
    FPLAY_CUDA_CHECK(cudaEventRecord(events[kHeatmap], s));
  }
};

CudaFrameEvaluator::CudaFrameEvaluator(const core::Rig& rig, const core::BlendshapeOperator& M,
                                       const core::HssMatrix* H, const core::BlendshapeOperator* reference) {
  const std::string name = M.name();
  if (!cudaRunsRepresentation(name))
    throw InvalidInput("CudaFrameEvaluator: representation: expected dense, hss or hss-banded, got \"" + name + "\"");
  if (name != "dense" && !H)
    throw InvalidInput("CudaFrameEvaluator: representation \"" + name + "\": expected its HssMatrix, got none");
  const int V = rig.nVertices(), T = rig.nTargets();
  if (M.nRows() != 3 * V || M.nCols() != T)
    throw InvalidInput("CudaFrameEvaluator: operator \"" + name + "\": expected " + std::to_string(3 * V) + " x " +
                       std::to_string(T) + ", got " + std::to_string(M.nRows()) + " x " + std::to_string(M.nCols()));
  const auto* denseReference = dynamic_cast<const core::DenseOperator*>(reference);
  if (reference && !denseReference)
    throw InvalidInput("CudaFrameEvaluator: reference: expected the dense operator (its B is uploaded), got \"" +
                       reference->name() + "\"");
  if (reference && (reference->nRows() != 3 * V || reference->nCols() != T))
    throw InvalidInput("CudaFrameEvaluator: reference: expected " + std::to_string(3 * V) + " x " + std::to_string(T) +
                       ", got " + std::to_string(reference->nRows()) + " x " + std::to_string(reference->nCols()));
  const gpu::DeviceInfo info = gpu::deviceInfo();
  if (!info.available) throw std::runtime_error("CudaFrameEvaluator: no CUDA device: " + info.reason);
  impl_ = std::make_unique<Impl>(rig, M, denseReference);
  Impl& m = *impl_;
  m.deviceName = info.name;
  if (name == "dense") {
    m.dense = std::make_unique<gpu::DenseGpu>(rig.B.data(), static_cast<int>(rig.B.rows()), T);
  } else {
    m.hss = std::make_unique<gpu::HssGpu>(*H);
    if (m.hss->nRows() != 3 * V || m.hss->nCols() != T)
      throw InvalidInput("CudaFrameEvaluator: " + name + " matrix: expected " + std::to_string(3 * V) + " x " +
                         std::to_string(T) + ", got " + std::to_string(m.hss->nRows()) + " x " +
                         std::to_string(m.hss->nCols()));
  }
  selfCheck(name, M, [&](const float* w, float* out) {
    if (m.dense)
      m.dense->applyHost(w, out);
    else
      m.hss->applyHost(w, out);
  });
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
  if (!m.interop.error().empty()) d += "; host copy (" + m.interop.error() + ")";
  return d;
}

const Eigen::VectorXf& CudaFrameEvaluator::weights() const { return impl_->w; }
void CudaFrameEvaluator::setHeatmap(bool on) { impl_->heatmap = on && impl_->reference != nullptr; }
float CudaFrameEvaluator::maxError() const { return impl_->maxError; }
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
  if (m.heatmap) m.ensureReference();

  core::Stopwatch sw;
  core::activate(m.rig.rules, x, m.w);
  t.weights = sw.ms();
  const gpu::JawAffine jaw = gpu::jawAffine(m.rig.jaw, x);  // T(x), on the host, for both LBS launches
  std::memcpy(m.hW.data(), m.w.data(), sizeof(float) * T);

  const cudaStream_t s = m.stream();
  const render::GlBufferNames names = sink.glBuffers();
  const bool interop = m.interop.attach(names) && (!m.heatmap || m.interop.hasScalars());
  double hostMs = 0.0;  // host calls of the transfer: map + unmap, or unmapHost
  if (interop) {
    sw.restart();
    CudaGlInterop::Mapping mapped = m.interop.map(V, m.heatmap, s);  // unmaps on an exception
    hostMs += sw.ms();
    m.enqueueFrame(s, jaw, mapped.positions, mapped.normals, mapped.scalars);
    sw.restart();
    mapped.unmap();  // orders the writes before GL's next use
    hostMs += sw.ms();
    FPLAY_CUDA_CHECK(cudaEventRecord(m.events[kDone], s));
    FPLAY_CUDA_CHECK(cudaEventSynchronize(m.events[kDone]));
    m.transfer = "GL interop";
  } else {
    const std::size_t v3 = 3 * static_cast<std::size_t>(V);
    if (!m.dO.data()) {
      m.dO = gpu::DeviceBuffer<float>(v3);
      m.dN = gpu::DeviceBuffer<float>(v3);
    }
    if (m.heatmap && !m.dE.data()) m.dE = gpu::DeviceBuffer<float>(static_cast<std::size_t>(V));
    m.enqueueFrame(s, jaw, m.dO.data(), m.dN.data(), m.heatmap ? m.dE.data() : nullptr);
    render::HostVertexView v = sink.mapHost(m.heatmap);  // overlaps the kernels; a wait shows in kHeatmap → kDone
    try {
      FPLAY_CUDA_CHECK(cudaMemcpyAsync(v.positions, m.dO.data(), sizeof(float) * v3, cudaMemcpyDeviceToHost, s));
      FPLAY_CUDA_CHECK(cudaMemcpyAsync(v.normals, m.dN.data(), sizeof(float) * v3, cudaMemcpyDeviceToHost, s));
      if (m.heatmap && v.scalars)
        FPLAY_CUDA_CHECK(cudaMemcpyAsync(v.scalars, m.dE.data(), sizeof(float) * static_cast<std::size_t>(V),
                                         cudaMemcpyDeviceToHost, s));
      FPLAY_CUDA_CHECK(cudaEventRecord(m.events[kDone], s));
      FPLAY_CUDA_CHECK(cudaEventSynchronize(m.events[kDone]));
    } catch (...) {
      sink.unmapHost();
      throw;
    }
    sw.restart();
    sink.unmapHost();
    hostMs += sw.ms();
    const std::string& why = m.interop.error();
    m.transfer = names.positions && !why.empty() ? "host copy (" + why + ")" : "host copy";
  }
  if (m.heatmap) m.maxError = m.hMaxE.data()[0];

  auto ms = [&](Stage a, Stage b) {
    float e = 0.0f;
    FPLAY_CUDA_CHECK(cudaEventElapsedTime(&e, m.events[a], m.events[b]));
    return static_cast<double>(e);
  };
  t.matvec = ms(kUploaded, kMatvec);
  t.lbs = ms(kMatvec, kLbs);
  t.normals = ms(kLbs, kNormals);
  t.heatmap = m.heatmap ? ms(kNormals, kHeatmap) : 0.0;
  t.upload = ms(kStart, kUploaded) + hostMs + (interop ? 0.0 : ms(kHeatmap, kDone));  // + the device → host copy
}

}  // namespace fplay::app
