// cuda_gl_interop.h — CUDA–GL interop for a render::VertexSink's GL buffers (CUDA builds only; docs/player.md,
// "Evaluation interface"). The sink's positions, normals and heatmap-scalar VBOs are registered once per set of
// buffer names with cudaGraphicsGLRegisterBuffer(..., cudaGraphicsRegisterFlagsWriteDiscard); each frame maps them
// on a stream (cudaGraphicsMapResources → cudaGraphicsResourceGetMappedPointer), kernels write them in place, and
// unmapping orders those writes before GL's next use of the buffers: no host round trip.
// Registration fails when the GL context is not on the CUDA device (Mesa llvmpipe on a GPU server): attach() then
// returns false, error() says why, and the interop stays off for this object's life (the caller copies through the
// host instead). No GL call is made here; the buffers' GL context must be current for every call.
#pragma once
#include <cuda_runtime.h>

#include <string>

#include "render/vertex_sink.h"

namespace fplay::app {

class CudaGlInterop {
 public:
  CudaGlInterop() = default;
  ~CudaGlInterop();  ///< unregisters the buffers
  CudaGlInterop(const CudaGlInterop&) = delete;
  CudaGlInterop& operator=(const CudaGlInterop&) = delete;

  /// Registers names.positions and names.normals (required: false without them) and names.scalars (when non-zero),
  /// unless these are the buffers registered already. False when CUDA cannot register them (error() says why; every
  /// later call returns false too).
  bool attach(const render::GlBufferNames& names);
  /// Why registration failed ("cudaGraphicsGLRegisterBuffer: <error name>: <text>"), "" while it has not.
  const std::string& error() const { return error_; }
  /// Whether the attached buffers include the scalars (the heatmap).
  bool hasScalars() const { return resources_[2] != nullptr; }

  /// The attached buffers mapped on a stream: device pointers, valid until unmap() or the Mapping's end (which
  /// unmaps too, ignoring errors: for the exception path). Move-only.
  class Mapping {
   public:
    Mapping(Mapping&& o) noexcept;
    Mapping& operator=(Mapping&&) = delete;
    Mapping(const Mapping&) = delete;
    ~Mapping();
    /// Unmaps on the stream, which orders the device writes before GL's next use. Throws std::runtime_error on a
    /// CUDA failure.
    void unmap();
    float* positions = nullptr;  ///< 3V floats
    float* normals = nullptr;    ///< 3V floats
    float* scalars = nullptr;    ///< V floats, or null when not mapped

   private:
    friend class CudaGlInterop;
    Mapping(cudaGraphicsResource_t* resources, int count, cudaStream_t stream)
        : resources_(resources), count_(count), stream_(stream) {}
    cudaGraphicsResource_t* resources_ = nullptr;
    int count_ = 0;  ///< 0 once unmapped
    cudaStream_t stream_ = nullptr;
  };

  /// Maps positions and normals (and scalars when withScalars) on stream. Needs attach() to have succeeded (and
  /// hasScalars() for withScalars). Throws InvalidInput when a buffer is smaller than nVertices needs or the scalars
  /// are not attached, std::runtime_error on a CUDA failure (nothing is left mapped then).
  Mapping map(int nVertices, bool withScalars, cudaStream_t stream);

 private:
  void unregister();
  render::GlBufferNames registered_;
  cudaGraphicsResource_t resources_[3] = {nullptr, nullptr, nullptr};  ///< positions, normals, scalars
  std::string error_;
};

}  // namespace fplay::app
