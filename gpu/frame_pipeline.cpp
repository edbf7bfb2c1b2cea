// frame_pipeline.cpp — FramePipeline (frame_pipeline.h): the parts (ActivationGpu, a DeviceOperator, FrameGpu),
// the per-frame buffers, and the graph cache keyed by the output pointers.
#include "gpu/frame_pipeline.h"

#include <algorithm>
#include <vector>

#include "core/activation_table.h"
#include "core/error.h"
#include "core/control_values.h"
#include "gpu/activation_gpu.h"
#include "gpu/cuda_check.h"
#include "gpu/device_buffer.h"
#include "gpu/device_operator.h"
#include "gpu/frame_gpu.h"

namespace fplay::gpu {

std::string FramePipelineOptions::describe() const {
  return useGraph ? "graph (cache " + std::to_string(graphCache) + ")" : "launches";
}

struct FramePipeline::Impl {
  using StageEvents = FramePipeline::StageEvents;
  FramePipelineOptions options;
  core::RigRules rules;  ///< control names for the finiteness check (a copy: the rig need not outlive this)
  std::unique_ptr<DeviceOperator> M;
  std::unique_ptr<ActivationGpu> activation;
  std::unique_ptr<FrameGpu> frame;
  PinnedBuffer<float> x;           ///< the host side of the one upload
  DeviceBuffer<float> d_x, d_w, d_p;
  DeviceBuffer<core::JawAffineF> d_T;
  cudaEvent_t done = nullptr;      ///< recorded after each frame: x may be overwritten once it has passed
  bool inFlight = false;
  struct Graph {
    float* o;
    float* N;
    cudaGraphExec_t exec;
  };
  std::vector<Graph> graphs;  ///< most recently used last

  void enqueue(float* d_o, float* d_N, const StageEvents* ev = nullptr) {
    const cudaStream_t s = M->stream();
    auto mark = [&](cudaEvent_t StageEvents::*e) {
      if (ev) FPLAY_CUDA_CHECK(cudaEventRecord(ev->*e, s));
    };
    mark(&StageEvents::start);
    FPLAY_CUDA_CHECK(cudaMemcpyAsync(d_x.data(), x.data(), x.bytes(), cudaMemcpyHostToDevice, s));
    mark(&StageEvents::uploaded);
    activation->evaluate(d_x.data(), d_w.data(), d_T.data(), s);
    mark(&StageEvents::weights);
    M->enqueue(d_w.data(), d_p.data(), frame->neutral());
    mark(&StageEvents::matvec);
    frame->jawLbs(d_p.data(), d_T.data(), d_o, s);
    mark(&StageEvents::lbs);
    frame->normals(d_o, d_N, s);
    mark(&StageEvents::normals);
  }

  cudaGraphExec_t graphFor(float* d_o, float* d_N) {
    for (std::size_t i = 0; i < graphs.size(); ++i)
      if (graphs[i].o == d_o && graphs[i].N == d_N) {
        std::rotate(graphs.begin() + static_cast<std::ptrdiff_t>(i), graphs.begin() + static_cast<std::ptrdiff_t>(i) + 1,
                    graphs.end());
        return graphs.back().exec;
      }
    const cudaStream_t s = M->stream();
    cudaGraph_t g = nullptr;
    FPLAY_CUDA_CHECK(cudaStreamBeginCapture(s, cudaStreamCaptureModeThreadLocal));
    try {
      enqueue(d_o, d_N);
    } catch (...) {
      cudaStreamEndCapture(s, &g);
      if (g) cudaGraphDestroy(g);
      throw;
    }
    FPLAY_CUDA_CHECK(cudaStreamEndCapture(s, &g));
    cudaGraphExec_t exec = nullptr;
    const cudaError_t rc = cudaGraphInstantiate(&exec, g, 0);
    cudaGraphDestroy(g);
    FPLAY_CUDA_CHECK(rc);
    if (static_cast<int>(graphs.size()) >= options.graphCache) {
      cudaGraphExecDestroy(graphs.front().exec);
      graphs.erase(graphs.begin());
    }
    graphs.push_back({d_o, d_N, exec});
    return exec;
  }

  ~Impl() {
    for (const Graph& g : graphs) cudaGraphExecDestroy(g.exec);
    if (done) cudaEventDestroy(done);
  }
};

FramePipeline::FramePipeline(const core::Rig& rig, std::unique_ptr<DeviceOperator> M,
                             const FramePipelineOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  if (!M) throw InvalidInput("FramePipeline: M: expected a device operator, got none");
  if (options.graphCache < 1)
    throw InvalidInput("FramePipeline: options.graphCache: expected >= 1, got " + std::to_string(options.graphCache));
  if (M->nRows() != 3 * rig.nVertices() || M->nCols() != rig.nTargets())
    throw InvalidInput("FramePipeline: operator '" + M->describe() + "': expected " + std::to_string(3 * rig.nVertices()) +
                       " x " + std::to_string(rig.nTargets()) + " (the rig's 3V x T), got " + std::to_string(M->nRows()) +
                       " x " + std::to_string(M->nCols()));
  m.options = options;
  m.rules = rig.rules;
  m.M = std::move(M);
  m.activation = std::make_unique<ActivationGpu>(core::compileActivation(rig.rules, rig.jaw));
  m.frame = std::make_unique<FrameGpu>(rig);
  const auto C = static_cast<std::size_t>(std::max(rig.nControls(), 1));
  m.x = PinnedBuffer<float>(C);
  std::fill(m.x.data(), m.x.data() + C, 0.0f);
  m.d_x = DeviceBuffer<float>(C);
  m.d_w = DeviceBuffer<float>(static_cast<std::size_t>(std::max(rig.nTargets(), 1)));
  m.d_p = DeviceBuffer<float>(3 * static_cast<std::size_t>(rig.nVertices()));
  m.d_T = DeviceBuffer<core::JawAffineF>(1);
  FPLAY_CUDA_CHECK(cudaEventCreateWithFlags(&m.done, cudaEventDisableTiming));
}

FramePipeline::~FramePipeline() = default;

int FramePipeline::nControls() const { return impl_->rules.nControls(); }
int FramePipeline::nTargets() const { return impl_->M->nCols(); }
int FramePipeline::nVertices() const { return impl_->frame->nVertices(); }
cudaStream_t FramePipeline::stream() const { return impl_->M->stream(); }
DeviceOperator& FramePipeline::op() { return *impl_->M; }
const float* FramePipeline::d_weights() const { return impl_->d_w.data(); }
const float* FramePipeline::d_p() const { return impl_->d_p.data(); }
const core::JawAffineF* FramePipeline::d_jaw() const { return impl_->d_T.data(); }
FrameGpu& FramePipeline::frame() { return *impl_->frame; }

std::size_t FramePipeline::deviceBytes() const {
  const Impl& m = *impl_;
  return m.M->deviceBytes() + m.activation->deviceBytes() + m.frame->deviceBytes() + m.d_x.bytes() + m.d_w.bytes() +
         m.d_p.bytes() + m.d_T.bytes();
}

std::string FramePipeline::describe() const {
  return impl_->M->describe() + "; " + impl_->options.describe();
}

void FramePipeline::evaluate(const Eigen::VectorXf& x, float* d_o, float* d_N, const StageEvents* stages) {
  Impl& m = *impl_;
  core::requireControlValues(m.rules, x, "FramePipeline");
  if (!d_o || !d_N) throw InvalidInput("FramePipeline: evaluate: expected device pointers for o and N, got null");
  if (m.inFlight) FPLAY_CUDA_CHECK(cudaEventSynchronize(m.done));  // the previous frame has read x
  std::copy(x.data(), x.data() + x.size(), m.x.data());
  if (m.options.useGraph && !stages)
    FPLAY_CUDA_CHECK(cudaGraphLaunch(m.graphFor(d_o, d_N), m.M->stream()));
  else
    m.enqueue(d_o, d_N, stages);
  FPLAY_CUDA_CHECK(cudaEventRecord(m.done, m.M->stream()));
  m.inFlight = true;
}

void FramePipeline::synchronize() const { impl_->M->synchronize(); }

}  // namespace fplay::gpu
