// vertex_sink.h — where a frame evaluator writes the evaluated mesh (positions o and normals N, V x 3 each, float,
// xyz interleaved — the layout of core::Positions). Abstract and GL-free so evaluators never see GL:
//   * a CPU evaluator calls mapHost(), writes V·3 floats into each pointer, then unmapHost();
//   * a GPU evaluator takes the GL buffer names (glBuffers()) and registers them once with
//     cudaGraphicsGLRegisterBuffer(..., cudaGraphicsRegisterFlagsWriteDiscard), then per frame maps them with
//     cudaGraphicsMapResources + cudaGraphicsResourceGetMappedPointer and writes them on the device: no host copy.
// The per-vertex scalars (V floats, mesh units) are the mesh's scalar channel: a quantity (app/faceplay/
// mesh_quantity.h) gets them written by the evaluator (mapHost(true)) or writes them itself (writeScalars).
// Implementations: render::VertexBuffers (GL VBOs), render::NullMesh and render::HostVertexSink (plain memory).
#pragma once
#include <vector>

namespace fplay::render {

/// Host-visible pointers to one frame's buffers, valid until unmapHost(). scalars may be null (not asked for).
struct HostVertexView {
  float* positions = nullptr;  ///< V x 3
  float* normals = nullptr;    ///< V x 3
  float* scalars = nullptr;    ///< V (the scalar channel, e.g. the heatmap's mesh units), or null
  int nVertices = 0;
};

/// GL buffer object names of the sink (0 when it has none) for CUDA–GL interop.
struct GlBufferNames {
  unsigned positions = 0, normals = 0, scalars = 0;
};

class VertexSink {
 public:
  virtual ~VertexSink() = default;
  virtual int nVertices() const = 0;
  /// Maps for writing (previous contents are discarded). withScalars: also map the scalars.
  virtual HostVertexView mapHost(bool withScalars) = 0;
  virtual void unmapHost() = 0;
  /// Replaces the scalars with values[0..V) (a quantity that computes its own values after the frame).
  virtual void writeScalars(const float* values) = 0;
  virtual GlBufferNames glBuffers() const = 0;
};

/// A VertexSink in host memory (no GL): what tests and the headless null path evaluate into.
class HostVertexSink final : public VertexSink {
 public:
  explicit HostVertexSink(int nVertices) : n_(nVertices), p_(3 * nVertices), nrm_(3 * nVertices), s_(nVertices) {}
  int nVertices() const override { return n_; }
  HostVertexView mapHost(bool withScalars) override {
    return {p_.data(), nrm_.data(), withScalars ? s_.data() : nullptr, n_};
  }
  void unmapHost() override {}
  void writeScalars(const float* values) override { s_.assign(values, values + n_); }
  GlBufferNames glBuffers() const override { return {}; }
  const std::vector<float>& positions() const { return p_; }
  const std::vector<float>& normals() const { return nrm_; }
  const std::vector<float>& scalars() const { return s_; }

 private:
  int n_;
  std::vector<float> p_, nrm_, s_;
};

}  // namespace fplay::render
