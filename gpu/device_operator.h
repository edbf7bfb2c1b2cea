// device_operator.h — o = base + M w on a CUDA device: the device twin of core::BlendshapeOperator (core/
// blendshape_operator.h), implemented by HssGpu (M = P·H·Q from the nested HssMatrix, gpu/hss_gpu.h), HssFlatGpu
// (the same product from the flat form core::HssFlat, gpu/hss_flat_gpu.h) and DenseGpu (M = B, gpu/dense_gpu.h).
// The player's CUDA evaluator holds one DeviceOperator and never asks which (makeDeviceOperator picks it).
//
// Conventions: M is nRows() x nCols() (3V x T); w, out and base are device arrays of float (T, 3V, 3V), base may be
// null (= 0); out must not alias w or base. Work is enqueued on stream() and apply() returns before it completes.
// Not thread-safe: one stream and its caches per operator.
//
// Batches (crowds: k weight vectors at once) are meant to come as a virtual
//   applyBatch(const float* d_W, int k, float* d_Out, const float* d_base)
// with W nCols x k and Out nRows x k column-major (BlendshapeOperator::applyBatch's layout, base added to every
// column), defaulting to k apply() calls on column offsets; HssGpu would override it with k-wide g / f buffers.
// HssFlatGpu::applyBatch already has that signature and convention (its extra, outside the interface for now).
#pragma once
#include <cuda_runtime.h>

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <string>

#include "gpu/hss_gpu_plan.h"

namespace fplay::core {
class HssMatrix;
struct HssFlat;
}  // namespace fplay::core

namespace fplay::gpu {

class DeviceOperator {
 public:
  virtual ~DeviceOperator() = default;

  virtual int nRows() const = 0;                 ///< 3V
  virtual int nCols() const = 0;                 ///< T
  virtual std::size_t deviceBytes() const = 0;   ///< device memory held
  virtual std::string describe() const = 0;      ///< what runs, e.g. "hss (tileWarps 8, ...)"
  virtual cudaStream_t stream() const = 0;

  /// d_out = d_base + M d_w (device pointers; d_base may be null), enqueued on stream().
  virtual void apply(const float* d_w, float* d_out, const float* d_base = nullptr) = 0;
  /// The same from host arrays (w: nCols, out and base: nRows floats; base may be null): copies in, runs, copies
  /// out, synchronizes. For tests, tools and the player's self-check.
  void applyHost(const float* w, float* out, const float* base = nullptr);
  /// Waits for the work enqueued on stream().
  void synchronize() const;
  /// The launches of one product, enqueued directly on stream() — never through a graph of the operator's own, so
  /// a caller's stream capture can record them (gpu/frame_pipeline.h) and pointers seen once (applyHost's staging
  /// buffers) cost no graph. By default apply() (operators that launch directly anyway); HssGpu overrides it.
  virtual void enqueue(const float* d_w, float* d_out, const float* d_base) { apply(d_w, d_out, d_base); }
};

/// The device operator of a representation: HssGpu(*H, options) when H is given (hss, hss-banded), else
/// DenseGpu(B) (dense). B: 3V x T column-major on the host, read only for DenseGpu; H must validate. Throws what the
/// constructors throw (InvalidInput, std::runtime_error on CUDA failures).
std::unique_ptr<DeviceOperator> makeDeviceOperator(const Eigen::MatrixXf& B, const core::HssMatrix* H,
                                                   const HssGpuOptions& options = HssGpuOptions());

struct HssFlatGpuOptions;
/// The flat form's device operator: HssFlatGpu(Hf, options) (default options: fp32 storage, automatic column
/// chunks). Hf is read only here (uploaded once). Throws what HssFlatGpu's constructor throws.
std::unique_ptr<DeviceOperator> makeDeviceOperator(const core::HssFlat& Hf);
std::unique_ptr<DeviceOperator> makeDeviceOperator(const core::HssFlat& Hf, const HssFlatGpuOptions& options);

}  // namespace fplay::gpu
