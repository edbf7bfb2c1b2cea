// cuda_frame_evaluator.cpp — the whole frame from x on the device (gpu::FramePipeline: f(x), the DeviceOperator,
// LBS, normals in one CUDA graph), the heatmap against a device copy of the dense reference, results written into
// the GL VBOs through CUDA–GL interop (cuda_gl_interop.h) or one device → host copy; see cuda_frame_evaluator.h.
#include "app/faceplay/cuda_frame_evaluator.h"

#include <cuda_runtime.h>

#include <algorithm>
#include <cmath>
#include <functional>

#include "app/faceplay/cuda_gl_interop.h"
#include "core/dense_operator.h"
#include "core/error.h"
#include "core/representation.h"
#include "core/rig_rules.h"
#include "core/stopwatch.h"
#include "gpu/cuda_check.h"
#include "gpu/dense_gpu.h"
#include "gpu/device_buffer.h"
#include "gpu/device_info.h"
#include "gpu/device_operator.h"
#include "gpu/frame_gpu.h"
#include "gpu/frame_pipeline.h"

namespace fplay::app {

bool cudaRunsRepresentation(const std::string& name) {
  return core::findRepresentation(name) && core::traits(*core::findRepresentation(name)).cudaRuns;
}

namespace {

/// Every this many frames (and on the first) the frame runs stage by stage with events between the stages, to
/// refresh the per-stage timings; the other frames replay the pipeline's graph.
constexpr int kStageSampleEvery = 30;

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
    throw std::runtime_error("CudaFrameEvaluator: self-check: the device " + what +
                             " product differs from the CPU's by " + std::to_string(err) +
                             " (relative; expected <= 1e-4)");
}

}  // namespace

struct CudaFrameEvaluator::Impl {
  const core::Rig& rig;
  const core::BlendshapeOperator& M;
  const core::DenseOperator* reference;  ///< heatmap reference (CPU), or null: no heatmap
  std::string deviceName;
  std::unique_ptr<gpu::FramePipeline> pipe;        ///< x → w, T → p = n + M w → o → N: one graph per frame
  bool opIsRigB = false;                           ///< the pipeline's operator is DenseGpu over rig.B (dense)
  std::unique_ptr<gpu::DenseGpu> referenceUpload;  ///< the reference's B when it is not op's (first heatmap frame)
  gpu::DeviceOperator* referenceGpu = nullptr;     ///< the pipeline's operator or referenceUpload once in use
  gpu::PinnedBuffer<float> hMaxE;
  gpu::DeviceBuffer<float> dO, dN;           // the host-copy path only (allocated on first use)
  gpu::DeviceBuffer<float> dRef, dE, dMaxE;  // heatmap: o_ref, e (host-copy path), max e (allocated on first use)
  gpu::FramePipeline::StageEvents stages{};
  cudaEvent_t frameStart = nullptr, frameEnd = nullptr, heatmapEnd = nullptr, done = nullptr;
  cudaEvent_t referenceDone = nullptr;
  FrameTimings sampled;  ///< the stage timings of the last stage-by-stage frame
  long frameCount = 0;
  Eigen::VectorXf w;     ///< f(x) on the host too, for weights() (the panels); the device computes its own
  CudaGlInterop interop;
  bool heatmap = false;
  float maxError = 0.0f;
  std::string transfer;

  Impl(const core::Rig& r, const core::BlendshapeOperator& m, const core::DenseOperator* ref)
      : rig(r), M(m), reference(ref) {}
  ~Impl() {
    for (cudaEvent_t e : {stages.start, stages.uploaded, stages.weights, stages.matvec, stages.lbs, stages.normals,
                          frameStart, frameEnd, heatmapEnd, done, referenceDone})
      if (e) cudaEventDestroy(e);
  }

  cudaStream_t stream() const { return pipe->stream(); }

  /// The device copy of the heatmap reference: the pipeline's operator when the representation is dense over the
  /// same B, else the reference's matrix uploaded (and self-checked) once, on the first heatmap frame.
  gpu::DeviceOperator& ensureReference() {
    if (referenceGpu) return *referenceGpu;
    const Eigen::MatrixXf& B = reference->matrix();
    if (opIsRigB && B.data() == rig.B.data()) {
      referenceGpu = &pipe->op();
    } else {
      referenceUpload =
          std::make_unique<gpu::DenseGpu>(B.data(), static_cast<int>(B.rows()), static_cast<int>(B.cols()));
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

  /// Enqueues one frame on the pipeline's stream s: the pipeline (graph, or stage by stage on sampled frames) into
  /// o, N; with the heatmap also o_ref = LBS_jaw(n + B w) from the device's w and T (on the reference's stream,
  /// after the frame), e_v = ‖o_v − o_ref,v‖₂ into e and max_v e_v into hMaxE. e may be null when the heatmap is off.
  void enqueueFrame(const Eigen::VectorXf& x, float* o, float* N, float* e, bool staged) {
    const cudaStream_t s = stream();
    FPLAY_CUDA_CHECK(cudaEventRecord(frameStart, s));
    pipe->evaluate(x, o, N, staged ? &stages : nullptr);
    FPLAY_CUDA_CHECK(cudaEventRecord(frameEnd, s));
    if (heatmap) {
      gpu::DeviceOperator& ref = *referenceGpu;
      const cudaStream_t rs = ref.stream();
      FPLAY_CUDA_CHECK(cudaStreamWaitEvent(rs, frameEnd, 0));
      ref.apply(pipe->d_weights(), dRef.data(), pipe->frame().neutral());
      pipe->frame().jawLbs(dRef.data(), pipe->d_jaw(), dRef.data(), rs);
      FPLAY_CUDA_CHECK(cudaEventRecord(referenceDone, rs));
      FPLAY_CUDA_CHECK(cudaStreamWaitEvent(s, referenceDone, 0));
      pipe->frame().vertexDistances(o, dRef.data(), e, dMaxE.data(), s);
      FPLAY_CUDA_CHECK(cudaMemcpyAsync(hMaxE.data(), dMaxE.data(), sizeof(float), cudaMemcpyDeviceToHost, s));
    }
    FPLAY_CUDA_CHECK(cudaEventRecord(heatmapEnd, s));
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
  m.opIsRigB = name == "dense";
  std::unique_ptr<gpu::DeviceOperator> op = gpu::makeDeviceOperator(rig.B, m.opIsRigB ? nullptr : H);
  if (op->nRows() != 3 * V || op->nCols() != T)
    throw InvalidInput("CudaFrameEvaluator: " + name + " matrix: expected " + std::to_string(3 * V) + " x " +
                       std::to_string(T) + ", got " + std::to_string(op->nRows()) + " x " +
                       std::to_string(op->nCols()));
  selfCheck(name, M, [&](const float* w, float* out) { op->applyHost(w, out); });
  m.pipe = std::make_unique<gpu::FramePipeline>(rig, std::move(op));
  for (cudaEvent_t* e : {&m.stages.start, &m.stages.uploaded, &m.stages.weights, &m.stages.matvec, &m.stages.lbs,
                         &m.stages.normals, &m.frameStart, &m.frameEnd, &m.heatmapEnd, &m.done})
    FPLAY_CUDA_CHECK(cudaEventCreate(e));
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
  const int V = m.rig.nVertices();
  if (sink.nVertices() != V)
    throw InvalidInput("CudaFrameEvaluator: sink: expected " + std::to_string(V) + " vertices, got " +
                       std::to_string(sink.nVertices()));
  if (x.size() != m.rig.nControls())
    throw InvalidInput("CudaFrameEvaluator: x: expected " + std::to_string(m.rig.nControls()) +
                       " control values, got " + std::to_string(x.size()));
  if (m.heatmap) m.ensureReference();

  core::Stopwatch sw;
  core::activate(m.rig.rules, x, m.w);  // host copy of w for weights(); also checks x (names a bad control)
  const double hostWeightsMs = sw.ms();
  const bool staged = m.frameCount++ % kStageSampleEvery == 0;

  const cudaStream_t s = m.stream();
  const render::GlBufferNames names = sink.glBuffers();
  const bool interop = m.interop.attach(names) && (!m.heatmap || m.interop.hasScalars());
  double hostMs = 0.0;  // host calls of the transfer: map + unmap, or unmapHost
  if (interop) {
    sw.restart();
    CudaGlInterop::Mapping mapped = m.interop.map(V, m.heatmap, s);  // unmaps on an exception
    hostMs += sw.ms();
    m.enqueueFrame(x, mapped.positions, mapped.normals, mapped.scalars, staged);
    sw.restart();
    mapped.unmap();  // orders the writes before GL's next use
    hostMs += sw.ms();
    FPLAY_CUDA_CHECK(cudaEventRecord(m.done, s));
    FPLAY_CUDA_CHECK(cudaEventSynchronize(m.done));
    m.transfer = "GL interop";
  } else {
    const std::size_t v3 = 3 * static_cast<std::size_t>(V);
    if (!m.dO.data()) {
      m.dO = gpu::DeviceBuffer<float>(v3);
      m.dN = gpu::DeviceBuffer<float>(v3);
    }
    if (m.heatmap && !m.dE.data()) m.dE = gpu::DeviceBuffer<float>(static_cast<std::size_t>(V));
    m.enqueueFrame(x, m.dO.data(), m.dN.data(), m.heatmap ? m.dE.data() : nullptr, staged);
    render::HostVertexView v = sink.mapHost(m.heatmap);  // overlaps the kernels; a wait shows in heatmapEnd → done
    try {
      FPLAY_CUDA_CHECK(cudaMemcpyAsync(v.positions, m.dO.data(), sizeof(float) * v3, cudaMemcpyDeviceToHost, s));
      FPLAY_CUDA_CHECK(cudaMemcpyAsync(v.normals, m.dN.data(), sizeof(float) * v3, cudaMemcpyDeviceToHost, s));
      if (m.heatmap && v.scalars)
        FPLAY_CUDA_CHECK(cudaMemcpyAsync(v.scalars, m.dE.data(), sizeof(float) * static_cast<std::size_t>(V),
                                         cudaMemcpyDeviceToHost, s));
      FPLAY_CUDA_CHECK(cudaEventRecord(m.done, s));
      FPLAY_CUDA_CHECK(cudaEventSynchronize(m.done));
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

  auto ms = [](cudaEvent_t a, cudaEvent_t b) {
    float e = 0.0f;
    FPLAY_CUDA_CHECK(cudaEventElapsedTime(&e, a, b));
    return static_cast<double>(e);
  };
  const gpu::FramePipeline::StageEvents& st = m.stages;
  if (staged) {  // the device's own stages, measured on this frame
    m.sampled.weights = ms(st.uploaded, st.weights);
    m.sampled.matvec = ms(st.weights, st.matvec);
    m.sampled.lbs = ms(st.matvec, st.lbs);
    m.sampled.normals = ms(st.lbs, st.normals);
  }
  // Graph frames: the pipeline's device time (x's copy + f(x) + matvec + LBS + normals) split in the last sampled
  // proportions, so the stats add up to what this frame took.
  const double pipeMs = ms(m.frameStart, m.frameEnd);
  const double xCopyMs = staged ? ms(st.start, st.uploaded) : 0.0;
  const double sampledSum = m.sampled.weights + m.sampled.matvec + m.sampled.lbs + m.sampled.normals;
  const double scale = staged || sampledSum <= 0.0 ? 1.0 : pipeMs / sampledSum;
  t.weights = hostWeightsMs + m.sampled.weights * scale;
  t.matvec = m.sampled.matvec * scale;
  t.lbs = m.sampled.lbs * scale;
  t.normals = m.sampled.normals * scale;
  t.heatmap = m.heatmap ? ms(m.frameEnd, m.heatmapEnd) : 0.0;
  t.upload = xCopyMs + hostMs + (interop ? 0.0 : ms(m.heatmapEnd, m.done));  // + the device → host copy
}

}  // namespace fplay::app
