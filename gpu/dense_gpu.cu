// dense_gpu.cu — DenseGpu: out = base + B·w, one thread per row (dense_gpu.h). CPU reference: Eigen's B * w.
#include "gpu/dense_gpu.h"

#include <algorithm>
#include <stdexcept>
#include <string>

#include "gpu/cuda_check.h"
#include "gpu/device_buffer.h"
#include "gpu/row_dot.cuh"

namespace fplay::gpu {

namespace {
/// Threads per block of the dense kernel (one row each).
constexpr int kDenseThreads = 256;

__global__ void denseGemvKernel(const float* __restrict__ B, int rows, int cols, const float* __restrict__ w,
                                const float* __restrict__ base, float* __restrict__ out) {
  extern __shared__ float ws[];
  for (int j = threadIdx.x; j < cols; j += blockDim.x) ws[j] = w[j];
  __syncthreads();
  const int r = blockIdx.x * blockDim.x + threadIdx.x;
  if (r >= rows) return;
  const float acc = rowDot(B, rows, r, cols, ws);
  out[r] = base ? base[r] + acc : acc;
}
}  // namespace

struct DenseGpu::Impl {
  int rows = 0, cols = 0;
  DeviceBuffer<float> d_B;
  cudaStream_t stream = nullptr;
  ~Impl() {
    if (stream) cudaStreamDestroy(stream);
  }
};

DenseGpu::DenseGpu(const float* B, int rows, int cols) : impl_(std::make_unique<Impl>()) {
  if (rows < 0 || cols < 0)
    throw std::invalid_argument("DenseGpu: matrix size: expected rows, cols >= 0, got " + std::to_string(rows) + " x " +
                                std::to_string(cols));
  Impl& s = *impl_;
  s.rows = rows;
  s.cols = cols;
  FPLAY_CUDA_CHECK(cudaStreamCreateWithFlags(&s.stream, cudaStreamNonBlocking));
  const std::size_t n = static_cast<std::size_t>(rows) * static_cast<std::size_t>(cols);
  s.d_B = DeviceBuffer<float>(std::max<std::size_t>(n, 1));
  if (n) FPLAY_CUDA_CHECK(cudaMemcpy(s.d_B.data(), B, n * sizeof(float), cudaMemcpyHostToDevice));
}

DenseGpu::~DenseGpu() = default;
int DenseGpu::nRows() const { return impl_->rows; }
int DenseGpu::nCols() const { return impl_->cols; }
std::size_t DenseGpu::deviceBytes() const { return impl_->d_B.bytes(); }
cudaStream_t DenseGpu::stream() const { return impl_->stream; }
std::string DenseGpu::describe() const {
  return "dense " + std::to_string(impl_->rows) + " x " + std::to_string(impl_->cols) + " on the device (one thread per row, " +
         std::to_string(kDenseThreads) + " per block)";
}

void DenseGpu::apply(const float* d_w, float* d_out, const float* d_base) {
  Impl& s = *impl_;
  if (s.rows == 0) return;
  const int blocks = (s.rows + kDenseThreads - 1) / kDenseThreads;
  const std::size_t shared = sizeof(float) * static_cast<std::size_t>(std::max(s.cols, 1));
  denseGemvKernel<<<blocks, kDenseThreads, shared, s.stream>>>(s.d_B.data(), s.rows, s.cols, d_w, d_base, d_out);
  FPLAY_CUDA_CHECK_LAUNCH();
}

}  // namespace fplay::gpu
