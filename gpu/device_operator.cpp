// device_operator.cpp — DeviceOperator's host path and the factory (device_operator.h).
#include "gpu/device_operator.h"

#include <algorithm>

#include "gpu/cuda_check.h"
#include "gpu/dense_gpu.h"
#include "gpu/device_buffer.h"
#include "gpu/hss_flat_gpu.h"
#include "gpu/hss_gpu.h"

namespace fplay::gpu {

void DeviceOperator::applyHost(const float* w, float* out, const float* base) {
  const std::size_t T = static_cast<std::size_t>(nCols()), R = static_cast<std::size_t>(nRows());
  DeviceBuffer<float> d_w(std::max<std::size_t>(T, 1)), d_out(std::max<std::size_t>(R, 1));
  DeviceBuffer<float> d_base(base ? std::max<std::size_t>(R, 1) : 0);
  const cudaStream_t s = stream();
  FPLAY_CUDA_CHECK(cudaMemcpyAsync(d_w.data(), w, T * sizeof(float), cudaMemcpyHostToDevice, s));
  if (base) FPLAY_CUDA_CHECK(cudaMemcpyAsync(d_base.data(), base, R * sizeof(float), cudaMemcpyHostToDevice, s));
  enqueue(d_w.data(), d_out.data(), base ? d_base.data() : nullptr);
  FPLAY_CUDA_CHECK(cudaMemcpyAsync(out, d_out.data(), R * sizeof(float), cudaMemcpyDeviceToHost, s));
  FPLAY_CUDA_CHECK(cudaStreamSynchronize(s));
}

void DeviceOperator::synchronize() const { FPLAY_CUDA_CHECK(cudaStreamSynchronize(stream())); }

std::unique_ptr<DeviceOperator> makeDeviceOperator(const Eigen::MatrixXf& B, const core::HssMatrix* H,
                                                   const HssGpuOptions& options) {
  if (H) return std::make_unique<HssGpu>(*H, options);
  return std::make_unique<DenseGpu>(B.data(), static_cast<int>(B.rows()), static_cast<int>(B.cols()));
}

std::unique_ptr<DeviceOperator> makeDeviceOperator(const core::HssFlat& Hf) {
  return makeDeviceOperator(Hf, HssFlatGpuOptions());
}

std::unique_ptr<DeviceOperator> makeDeviceOperator(const core::HssFlat& Hf, const HssFlatGpuOptions& options) {
  return std::make_unique<HssFlatGpu>(Hf, options);
}

}  // namespace fplay::gpu
