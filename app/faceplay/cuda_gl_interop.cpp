// cuda_gl_interop.cpp — register / map / unmap a sink's GL buffers for CUDA (cuda_gl_interop.h).
#include "app/faceplay/cuda_gl_interop.h"

#include <epoxy/gl.h>  // before <cuda_gl_interop.h>, which includes <GL/gl.h> (epoxy's guard makes that a no-op)

#include <cuda_gl_interop.h>

#include <utility>

#include "core/error.h"
#include "gpu/cuda_check.h"

namespace fplay::app {

CudaGlInterop::~CudaGlInterop() { unregister(); }

void CudaGlInterop::unregister() {
  for (cudaGraphicsResource_t& r : resources_)
    if (r) {
      cudaGraphicsUnregisterResource(r);  // destructor path: an error here has nowhere to go
      r = nullptr;
    }
  registered_ = {};
}

bool CudaGlInterop::attach(const render::GlBufferNames& names) {
  if (!error_.empty() || !names.positions || !names.normals) return false;
  if (resources_[0] && names.positions == registered_.positions && names.normals == registered_.normals &&
      names.scalars == registered_.scalars)
    return true;
  unregister();
  const unsigned bufs[3] = {names.positions, names.normals, names.scalars};
  for (int i = 0; i < 3; ++i) {
    if (!bufs[i]) continue;  // only the scalars are optional
    const cudaError_t e = cudaGraphicsGLRegisterBuffer(&resources_[i], bufs[i], cudaGraphicsRegisterFlagsWriteDiscard);
    if (e != cudaSuccess) {
      cudaGetLastError();  // not sticky: clear it so later calls do not report it
      resources_[i] = nullptr;
      unregister();
      error_ = std::string("cudaGraphicsGLRegisterBuffer: ") + cudaGetErrorName(e) + ": " + cudaGetErrorString(e);
      return false;
    }
  }
  registered_ = names;
  return true;
}

CudaGlInterop::Mapping CudaGlInterop::map(int nVertices, bool withScalars, cudaStream_t stream) {
  if (!resources_[0]) throw InvalidInput("CudaGlInterop::map: no buffers attached");
  if (withScalars && !resources_[2])
    throw InvalidInput("CudaGlInterop::map: scalars: expected a heatmap scalars buffer, the sink has none");
  const int count = withScalars ? 3 : 2;
  FPLAY_CUDA_CHECK(cudaGraphicsMapResources(count, resources_, stream));
  Mapping m(resources_, count, stream);  // unmaps if a check below throws
  auto pointer = [&](int i, std::size_t need, const char* what) {
    void* p = nullptr;
    std::size_t bytes = 0;
    FPLAY_CUDA_CHECK(cudaGraphicsResourceGetMappedPointer(&p, &bytes, resources_[i]));
    if (bytes < need)
      throw InvalidInput(std::string("CudaGlInterop::map: sink ") + what + " buffer: expected >= " +
                         std::to_string(need) + " bytes, got " + std::to_string(bytes));
    return static_cast<float*>(p);
  };
  const std::size_t v3 = sizeof(float) * 3 * static_cast<std::size_t>(nVertices);
  m.positions = pointer(0, v3, "positions");
  m.normals = pointer(1, v3, "normals");
  if (withScalars) m.scalars = pointer(2, sizeof(float) * static_cast<std::size_t>(nVertices), "scalars");
  return m;
}

CudaGlInterop::Mapping::Mapping(Mapping&& o) noexcept
    : positions(o.positions),
      normals(o.normals),
      scalars(o.scalars),
      resources_(o.resources_),
      count_(std::exchange(o.count_, 0)),
      stream_(o.stream_) {}

CudaGlInterop::Mapping::~Mapping() {
  if (count_) cudaGraphicsUnmapResources(count_, resources_, stream_);  // leave the VBOs usable by GL
}

void CudaGlInterop::Mapping::unmap() {
  if (!count_) return;
  const int n = std::exchange(count_, 0);
  FPLAY_CUDA_CHECK(cudaGraphicsUnmapResources(n, resources_, stream_));
}

}  // namespace fplay::app
