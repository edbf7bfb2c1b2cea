// frame_gpu.cpp — FrameGpu's host side: validation, one upload of the rig constants (with the vertex→triangle CSR of
// core/mesh_topology.h), the jaw transform per frame, and the launches (kernels in gpu/frame_gpu.cu; formulas in
// gpu/frame_gpu.h).
#include "gpu/frame_gpu.h"

#include <Eigen/Geometry>

#include "core/error.h"
#include "core/jaw.h"
#include "core/mesh_topology.h"
#include "gpu/device_buffer.h"

namespace fplay::gpu {

core::JawAffineF jawAffine(const core::JawRig& jaw, const Eigen::VectorXf& x) {
  core::JawAffineF a;
  if (!jaw.present) return a;
  const Eigen::Affine3f T = core::jawTransform(jaw, core::jawParameters(jaw, x));
  const Eigen::Matrix3f L = T.linear();
  const Eigen::Vector3f t = T.translation();
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) a.L[3 * i + k] = L(i, k);
    a.t[i] = t[i];
  }
  a.identity = L.isIdentity(0.0f) && t.isZero(0.0f) ? 1 : 0;  // core::applyJawLbs's early return
  return a;
}

struct FrameGpu::Impl {
  FrameGpuOptions options;
  int V = 0, F = 0;
  core::JawRig jaw;  ///< host copy: T(x) is computed here each frame
  DeviceBuffer<float> n, skin, faceNormals;
  DeviceBuffer<int> tris, offsets, faces;
};

FrameGpu::FrameGpu(const core::Positions& n, const core::Triangles& triangles, const core::JawRig& jaw,
                   const FrameGpuOptions& options)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  if (options.blockSize < 32 || options.blockSize > 1024 || options.blockSize % 32 != 0)
    throw InvalidInput("FrameGpu: options.blockSize: expected a multiple of 32 in [32, 1024], got " +
                       std::to_string(options.blockSize));
  if (n.rows() == 0) throw InvalidInput("FrameGpu: n: expected V > 0 vertices, got 0");
  m.options = options;
  m.V = static_cast<int>(n.rows());
  m.F = static_cast<int>(triangles.rows());
  core::requireTriangleIndices(triangles, m.V, "FrameGpu");
  const core::VertexAdjacency csr = core::vertexTriangles(triangles, m.V);
  if (jaw.present && jaw.skinWeights.size() != m.V)
    throw InvalidInput("FrameGpu: jaw.skinWeights: expected " + std::to_string(m.V) +
                       " values (one per vertex), got " + std::to_string(jaw.skinWeights.size()));
  m.n = uploadBuffer(n.data(), 3 * static_cast<std::size_t>(m.V));
  m.jaw = jaw;
  m.jaw.skinWeights.resize(0);  // on the device only
  if (jaw.present) m.skin = uploadBuffer(jaw.skinWeights.data(), static_cast<std::size_t>(m.V));
  m.tris = uploadBuffer(triangles.data(), 3 * static_cast<std::size_t>(m.F));
  m.offsets = uploadBuffer(csr.offsets.data(), csr.offsets.size());
  m.faces = uploadBuffer(csr.items.data(), csr.items.size());
  m.faceNormals = DeviceBuffer<float>(3 * static_cast<std::size_t>(m.F));
}

namespace {
/// The rig's jaw, after refusing a rig with a skin other than the jaw (core::Skin): this path does not evaluate it.
const core::JawRig& jawOfUnskinnedRig(const core::Rig& rig) {
  if (rig.skin.present())
    throw InvalidInput("FrameGpu: rig \"" + rig.name + "\" has a skin (\"" + rig.skin.name + "\", " +
                       std::to_string(rig.skin.nJoints()) +
                       " joints) that the GPU frame path does not evaluate; it is evaluated on the CPU "
                       "(core::evaluateFrame)");
  return rig.jaw;
}
}  // namespace

FrameGpu::FrameGpu(const core::Rig& rig, const FrameGpuOptions& options)
    : FrameGpu(rig.n, rig.triangles, jawOfUnskinnedRig(rig), options) {}

FrameGpu::~FrameGpu() = default;

int FrameGpu::nVertices() const { return impl_->V; }
int FrameGpu::nTriangles() const { return impl_->F; }
const FrameGpuOptions& FrameGpu::options() const { return impl_->options; }
const float* FrameGpu::neutral() const { return impl_->n.data(); }
std::size_t FrameGpu::deviceBytes() const {
  const Impl& m = *impl_;
  return m.n.bytes() + m.skin.bytes() + m.faceNormals.bytes() + m.tris.bytes() + m.offsets.bytes() + m.faces.bytes();
}

void FrameGpu::jawLbs(const float* dP, const Eigen::VectorXf& x, float* dO, cudaStream_t stream) const {
  jawLbs(dP, jawAffine(impl_->jaw, x), dO, stream);
}

void FrameGpu::jawLbs(const float* dP, const core::JawAffineF& T, float* dO, cudaStream_t stream) const {
  const Impl& m = *impl_;
  if (!m.jaw.present || T.identity) {  // o = p
    if (dO != dP)
      FPLAY_CUDA_CHECK(cudaMemcpyAsync(dO, dP, 3 * sizeof(float) * m.V, cudaMemcpyDeviceToDevice, stream));
    return;
  }
  kernels::jawLbs(dP, m.skin.data(), nullptr, T, dO, m.V, m.options.blockSize, stream);
}

void FrameGpu::jawLbs(const float* dP, const core::JawAffineF* d_T, float* dO, cudaStream_t stream) const {
  const Impl& m = *impl_;
  if (!m.jaw.present) {  // T = I whatever x is
    if (dO != dP)
      FPLAY_CUDA_CHECK(cudaMemcpyAsync(dO, dP, 3 * sizeof(float) * m.V, cudaMemcpyDeviceToDevice, stream));
    return;
  }
  if (!d_T) throw InvalidInput("FrameGpu::jawLbs: d_T: expected a device pointer, got null");
  kernels::jawLbs(dP, m.skin.data(), d_T, core::JawAffineF(), dO, m.V, m.options.blockSize, stream);
}

void FrameGpu::normals(const float* dO, float* dN, cudaStream_t stream) {
  Impl& m = *impl_;
  kernels::faceNormals(dO, m.tris.data(), m.F, m.faceNormals.data(), m.options.blockSize, stream);
  kernels::vertexNormals(m.faceNormals.data(), m.offsets.data(), m.faces.data(), m.V, dN, m.options.blockSize, stream);
}

void FrameGpu::vertexDistances(const float* dO, const float* dRef, float* dE, float* dMaxE, cudaStream_t stream) const {
  const Impl& m = *impl_;
  kernels::vertexDistances(dO, dRef, m.V, dE, m.options.blockSize, stream);
  kernels::maxValue(dE, m.V, dMaxE, stream);
}

void FrameGpu::evaluate(const float* dP, const Eigen::VectorXf& x, float* dO, float* dN, cudaStream_t stream) {
  jawLbs(dP, x, dO, stream);
  normals(dO, dN, stream);
}

}  // namespace fplay::gpu
