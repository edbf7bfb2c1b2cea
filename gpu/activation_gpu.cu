// activation_gpu.cu — the f(x) / T(x) kernel (formulas in core/activation_table.h, interface in gpu/activation_gpu.h).
#include "gpu/activation_gpu.h"

#include "core/error.h"
#include "gpu/cuda_check.h"

namespace fplay::gpu {

namespace {

__global__ void activationKernel(core::ActivationView t, core::JawTable jaw, const float* __restrict__ x,
                                 float* __restrict__ w, core::JawAffineF* jawOut) {
  const int j = blockIdx.x * blockDim.x + threadIdx.x;
  if (j < t.nTargets) w[j] = core::targetWeight(t, x, j);
  if (j == 0 && jawOut) *jawOut = core::jawAffine(jaw, x);
}

template <class T>
DeviceBuffer<T> upload(const std::vector<T>& v) {
  return uploadBuffer(v.data(), v.size());
}

}  // namespace

ActivationGpu::ActivationGpu(const core::ActivationTable& table, const ActivationGpuOptions& options)
    : options_(options), nControls_(table.nControls), jaw_(table.jaw) {
  if (options.blockSize < 32 || options.blockSize > 1024 || options.blockSize % 32 != 0)
    throw InvalidInput("ActivationGpuOptions.blockSize: expected a multiple of 32 in [32, 1024], got " +
                       std::to_string(options.blockSize));
  d_kind_ = upload(table.kind);
  d_control_ = upload(table.control);
  d_driverBegin_ = upload(table.driverBegin);
  d_drivers_ = upload(table.drivers);
  d_a_ = upload(table.a);
  d_w0_ = upload(table.w0);
  d_b_ = upload(table.b);
  view_.nControls = table.nControls;
  view_.nTargets = table.nTargets;
  view_.kind = d_kind_.data();
  view_.control = d_control_.data();
  view_.driverBegin = d_driverBegin_.data();
  view_.drivers = d_drivers_.data();
  view_.a = d_a_.data();
  view_.w0 = d_w0_.data();
  view_.b = d_b_.data();
}

std::size_t ActivationGpu::deviceBytes() const {
  return d_kind_.bytes() + d_control_.bytes() + d_driverBegin_.bytes() + d_drivers_.bytes() + d_a_.bytes() +
         d_w0_.bytes() + d_b_.bytes();
}

void ActivationGpu::evaluate(const float* d_x, float* d_w, core::JawAffineF* d_jaw, cudaStream_t stream) const {
  const int n = std::max(view_.nTargets, 1);  // one block at least: thread 0 writes T
  const int blocks = (n + options_.blockSize - 1) / options_.blockSize;
  activationKernel<<<blocks, options_.blockSize, 0, stream>>>(view_, jaw_, d_x, d_w, d_jaw);
  FPLAY_CUDA_CHECK_LAUNCH();
}

}  // namespace fplay::gpu
