// frame_gpu_kernels.h — host launchers of the frame kernels (gpu/frame_gpu.cu), plain pointers and PODs only so
// that host code compiled without nvcc (gpu/frame_gpu.cpp) can call them. Formulas: gpu/frame_gpu.h.
#pragma once
#include <cuda_runtime.h>

#include "core/activation_table.h"  // core::JawAffineF, [L | t] of T(x)

namespace fplay::gpu {

namespace kernels {
/// o_v = p_v + s_v (L p_v + t − p_v) for v < V (o may equal p); o = p when T is the identity. One thread per
/// vertex. T is read from device memory at d_T when d_T is non-null (written by the activation kernel earlier in
/// the same stream), else taken by value from T.
void jawLbs(const float* p, const float* s, const core::JawAffineF* d_T, const core::JawAffineF& T, float* o, int V,
            int blockSize, cudaStream_t stream);
/// m_f = (o_b − o_a) × (o_c − o_a) for f < F; tris: F x 3 vertex indices. One thread per triangle.
void faceNormals(const float* o, const int* tris, int F, float* m, int blockSize, cudaStream_t stream);
/// N_v = normalize(Σ_{i in [offsets[v], offsets[v+1])} m_{faces[i]}), (0,0,1) when zero or not finite.
void vertexNormals(const float* m, const int* offsets, const int* faces, int V, float* N, int blockSize,
                   cudaStream_t stream);
/// e_v = ‖o_v − r_v‖₂ = sqrt((dx² + dy²) + dz²) for v < V. One thread per vertex.
void vertexDistances(const float* o, const float* r, int V, float* e, int blockSize, cudaStream_t stream);
/// *out = max(0, max_{i < n} a_i) (NaN entries ignored); one block of 1024 threads, a fixed reduction tree.
void maxValue(const float* a, int n, float* out, cudaStream_t stream);
}  // namespace kernels

}  // namespace fplay::gpu
