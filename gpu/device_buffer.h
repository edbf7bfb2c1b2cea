// device_buffer.h — RAII owners of CUDA memory: DeviceBuffer<T> (cudaMalloc'd, n elements) and PinnedBuffer<T>
// (cudaMallocHost'd, page-locked host memory for asynchronous copies). Move-only; every call is FPLAY_CUDA_CHECKed.
#pragma once
#include <cuda_runtime.h>

#include <cstddef>
#include <utility>

#include "gpu/cuda_check.h"

namespace fplay::gpu {

namespace detail {
struct DeviceAlloc {
  static void* alloc(std::size_t bytes) {
    void* p = nullptr;
    FPLAY_CUDA_CHECK(cudaMalloc(&p, bytes));
    return p;
  }
  static void release(void* p) { cudaFree(p); }  // never throws (destructors); errors surface on the next call
};
struct PinnedAlloc {
  static void* alloc(std::size_t bytes) {
    void* p = nullptr;
    FPLAY_CUDA_CHECK(cudaMallocHost(&p, bytes));
    return p;
  }
  static void release(void* p) { cudaFreeHost(p); }
};

template <class T, class Alloc>
class CudaBuffer {
 public:
  CudaBuffer() = default;
  explicit CudaBuffer(std::size_t n) : n_(n), p_(n ? static_cast<T*>(Alloc::alloc(n * sizeof(T))) : nullptr) {}
  ~CudaBuffer() { reset(); }
  CudaBuffer(CudaBuffer&& o) noexcept : n_(std::exchange(o.n_, 0)), p_(std::exchange(o.p_, nullptr)) {}
  CudaBuffer& operator=(CudaBuffer&& o) noexcept {
    if (this != &o) {
      reset();
      n_ = std::exchange(o.n_, 0);
      p_ = std::exchange(o.p_, nullptr);
    }
    return *this;
  }
  CudaBuffer(const CudaBuffer&) = delete;
  CudaBuffer& operator=(const CudaBuffer&) = delete;

  T* data() { return p_; }
  const T* data() const { return p_; }
  std::size_t size() const { return n_; }
  std::size_t bytes() const { return n_ * sizeof(T); }
  void reset() {
    if (p_) Alloc::release(p_);
    p_ = nullptr;
    n_ = 0;
  }

 private:
  std::size_t n_ = 0;
  T* p_ = nullptr;
};
}  // namespace detail

/// n elements of device memory (uninitialised).
template <class T>
using DeviceBuffer = detail::CudaBuffer<T, detail::DeviceAlloc>;
/// n elements of page-locked host memory (uninitialised): the source of cudaMemcpyAsync uploads.
template <class T>
using PinnedBuffer = detail::CudaBuffer<T, detail::PinnedAlloc>;

/// Copies n host elements into a new device buffer (synchronous).
template <class T>
DeviceBuffer<T> uploadBuffer(const T* host, std::size_t n) {
  DeviceBuffer<T> d(n);
  if (n) FPLAY_CUDA_CHECK(cudaMemcpy(d.data(), host, n * sizeof(T), cudaMemcpyHostToDevice));
  return d;
}

}  // namespace fplay::gpu
