// skin_gpu.cu — linear blend skinning of a core::Skin on the device (formula and conventions in gpu/skin_gpu.h;
// CPU reference core::applySkinLbs).
#include "gpu/skin_gpu.h"

#include <string>

#include "core/error.h"
#include "gpu/cuda_check.h"
#include "gpu/device_buffer.h"

namespace fplay::gpu {

namespace {

// core::applySkinLbs, term for term: o[r] += w * (((m[4r] x + m[4r+1] y) + m[4r+2] z) + m[4r+3])
__global__ void skinLbsKernel(const float* p, const int* __restrict__ joints, const float* __restrict__ weights,
                              const float* __restrict__ K, float* o, int V) {
  const int v = blockIdx.x * blockDim.x + threadIdx.x;
  if (v >= V) return;
  const float x = p[3 * v], y = p[3 * v + 1], z = p[3 * v + 2];
  float acc[3] = {0.0f, 0.0f, 0.0f};
  float wsum = 0.0f;
  for (int k = 0; k < 4; ++k) {
    const float w = weights[4 * v + k];
    if (w == 0.0f) continue;
    const float* m = K + 12 * joints[4 * v + k];
    for (int r = 0; r < 3; ++r) {
      const float row = __fadd_rn(__fadd_rn(__fadd_rn(__fmul_rn(m[4 * r], x), __fmul_rn(m[4 * r + 1], y)),
                                            __fmul_rn(m[4 * r + 2], z)),
                                  m[4 * r + 3]);
      acc[r] = __fadd_rn(acc[r], __fmul_rn(w, row));
    }
    wsum = __fadd_rn(wsum, w);
  }
  if (wsum == 0.0f) {  // unweighted: the CPU leaves it
    if (o != p) {
      o[3 * v] = x;
      o[3 * v + 1] = y;
      o[3 * v + 2] = z;
    }
    return;
  }
  o[3 * v] = acc[0];
  o[3 * v + 1] = acc[1];
  o[3 * v + 2] = acc[2];
}

constexpr int kBlockSize = 256;

}  // namespace

struct SkinGpu::Impl {
  int V = 0, J = 0;
  DeviceBuffer<int> joints;
  DeviceBuffer<float> weights, K;
};

SkinGpu::SkinGpu(const core::Skin& skin) : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  if (!skin.present()) throw InvalidInput("SkinGpu: skin \"" + skin.name + "\": expected joints, got none");
  if (skin.vertexJoints.rows() != skin.vertexWeights.rows() || skin.vertexJoints.rows() == 0)
    throw InvalidInput("SkinGpu: skin \"" + skin.name + "\": expected V x 4 joints and weights (V > 0), got " +
                       std::to_string(skin.vertexJoints.rows()) + " and " + std::to_string(skin.vertexWeights.rows()));
  m.V = static_cast<int>(skin.vertexJoints.rows());
  m.J = skin.nJoints();
  m.joints = uploadBuffer(skin.vertexJoints.data(), 4 * static_cast<std::size_t>(m.V));  // row-major V x 4
  m.weights = uploadBuffer(skin.vertexWeights.data(), 4 * static_cast<std::size_t>(m.V));
  m.K = DeviceBuffer<float>(12 * static_cast<std::size_t>(m.J));
}

SkinGpu::~SkinGpu() = default;

int SkinGpu::nVertices() const { return impl_->V; }
int SkinGpu::nJoints() const { return impl_->J; }
const float* SkinGpu::jointMatrices() const { return impl_->K.data(); }

void SkinGpu::uploadJointMatrices(const core::JointMatrices& K, cudaStream_t stream) {
  Impl& m = *impl_;
  if (K.rows() != m.J)
    throw InvalidInput("SkinGpu: joint matrices: expected " + std::to_string(m.J) + " x 12, got " +
                       std::to_string(K.rows()) + " x 12");
  FPLAY_CUDA_CHECK(cudaMemcpyAsync(m.K.data(), K.data(), m.K.bytes(), cudaMemcpyHostToDevice, stream));
}

void SkinGpu::apply(const float* dP, const float* d_K, float* dO, cudaStream_t stream) const {
  const Impl& m = *impl_;
  if (!d_K) throw InvalidInput("SkinGpu::apply: d_K: expected a device pointer, got null");
  skinLbsKernel<<<(m.V + kBlockSize - 1) / kBlockSize, kBlockSize, 0, stream>>>(dP, m.joints.data(), m.weights.data(),
                                                                               d_K, dO, m.V);
  FPLAY_CUDA_CHECK_LAUNCH();
}

}  // namespace fplay::gpu
