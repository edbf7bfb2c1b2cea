// frame_gpu_test.cpp — gpu::FrameGpu (gpu/frame_gpu.h) against the CPU stages of core::evaluateFrame: jaw LBS
// (core::applyJawLbs) and area-weighted normals (core::vertexNormals), on the demo rig and on grid rigs, with random
// controls (fixed seeds); the heatmap distances against core::vertexDistances (1, odd and large vertex counts). p = n + B w is computed on the CPU exactly as evaluateFrame does and uploaded, so the
// comparison isolates FrameGpu; one case runs the whole device path with DenseGpu writing p = neutral() + B w.
// Device outputs are poisoned with NaN before every run: an element the kernels do not write fails the test.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <sstream>
#include <vector>

#include <cuda_runtime.h>

#include "core/demo_rig.h"
#include "core/dense_operator.h"
#include "core/jaw.h"
#include "core/rig_eval.h"
#include "core/rig_rules.h"
#include "gpu/cuda_check.h"
#include "gpu/dense_gpu.h"
#include "gpu/device_buffer.h"
#include "gpu/frame_gpu.h"
#include "hss_test_matrices.h"
#include "test_grid_mesh.h"

using namespace fplay;

namespace {

// [SECTION] helpers

/// The CPU stages of core::evaluateFrame, kept apart so the GPU can start from the same p.
struct CpuFrame {
  core::Positions p, o, N;
};
CpuFrame cpuFrame(const core::Rig& rig, const core::BlendshapeOperator& M, const Eigen::VectorXf& x) {
  CpuFrame f;
  const Eigen::VectorXf w = core::activate(rig.rules, x);
  f.p.resize(rig.nVertices(), 3);
  M.apply(w.data(), f.p.data());  // as evaluateFrame: d into the V x 3 storage, then + n
  f.p += rig.n;
  f.o = f.p;
  core::applyJawLbs(rig.jaw, x, f.o);
  core::vertexNormals(f.o, rig.triangles, f.N);
  return f;
}

/// Device buffers of one frame; o and N are filled with NaN before each run.
struct DeviceFrame {
  explicit DeviceFrame(int V) : p(3 * std::size_t(V)), o(3 * std::size_t(V)), N(3 * std::size_t(V)) {}
  gpu::DeviceBuffer<float> p, o, N;
  void upload(const core::Positions& host) {
    FPLAY_CUDA_CHECK(cudaMemcpy(p.data(), host.data(), p.bytes(), cudaMemcpyHostToDevice));
  }
  void poison() {
    const std::vector<float> nan(o.size(), std::numeric_limits<float>::quiet_NaN());
    FPLAY_CUDA_CHECK(cudaMemcpy(o.data(), nan.data(), o.bytes(), cudaMemcpyHostToDevice));
    FPLAY_CUDA_CHECK(cudaMemcpy(N.data(), nan.data(), N.bytes(), cudaMemcpyHostToDevice));
  }
};

core::Positions download(const float* d, int V) {
  core::Positions h(V, 3);
  FPLAY_CUDA_CHECK(cudaDeviceSynchronize());
  FPLAY_CUDA_CHECK(cudaMemcpy(h.data(), d, sizeof(float) * 3 * std::size_t(V), cudaMemcpyDeviceToHost));
  return h;
}

/// Largest |got − ref| over all elements; an unwritten (NaN) or non-finite element makes it +inf and is reported
/// with its vertex.
struct Diff {
  double maxAbs = 0.0;
  int worstVertex = -1, firstNonFinite = -1;
  std::string describe(const core::Positions& got, const core::Positions& ref) const {
    std::ostringstream s;
    s << "max |got - ref| = " << maxAbs;
    if (worstVertex >= 0)
      s << " at vertex " << worstVertex << ": got (" << got.row(worstVertex) << "), expected (" << ref.row(worstVertex)
        << ")";
    if (firstNonFinite >= 0)
      s << "; first non-finite (unwritten?) vertex " << firstNonFinite << ": (" << got.row(firstNonFinite) << ")";
    return s.str();
  }
};
Diff diff(const core::Positions& got, const core::Positions& ref) {
  Diff d;
  for (int v = 0; v < got.rows(); ++v)
    for (int k = 0; k < 3; ++k) {
      if (!std::isfinite(got(v, k))) {
        if (d.firstNonFinite < 0) d.firstNonFinite = v;
        d.maxAbs = std::numeric_limits<double>::infinity();
        continue;
      }
      const double e = std::abs(double(got(v, k)) - double(ref(v, k)));
      if (e > d.maxAbs) {
        d.maxAbs = e;
        d.worstVertex = v;
      }
    }
  return d;
}

double meshSize(const core::Positions& n) { return (n.colwise().maxCoeff() - n.colwise().minCoeff()).norm(); }

Eigen::VectorXf randomControls(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  Eigen::VectorXf x(n);
  for (int i = 0; i < n; ++i) x[i] = u(rng);
  return x;
}

/// Runs FrameGpu on the CPU's p and requires o and N within tol (positions: tol · mesh size; normals: tol).
void requireMatches(const core::Rig& rig, gpu::FrameGpu& fg, const CpuFrame& ref, const Eigen::VectorXf& x,
                    double tol) {
  const int V = rig.nVertices();
  DeviceFrame d(V);
  d.upload(ref.p);
  d.poison();
  fg.evaluate(d.p.data(), x, d.o.data(), d.N.data(), nullptr);
  FPLAY_CUDA_CHECK_LAUNCH();
  const core::Positions o = download(d.o.data(), V), N = download(d.N.data(), V);
  const Diff dO = diff(o, ref.o), dN = diff(N, ref.N);
  const double size = meshSize(rig.n);
  INFO("positions: " << dO.describe(o, ref.o) << " (mesh size " << size << ")");
  INFO("normals: " << dN.describe(N, ref.N));
  REQUIRE(dO.maxAbs <= tol * size);
  REQUIRE(dN.maxAbs <= tol);
}

/// A grid rig (test_grid_mesh.h) with T localized targets, one primary per target, a jaw driven by controls 0..3
/// (open, left, right, forward) hinged at the grid's lower edge, skin weights rising from 0 (upper half: exactly 0)
/// to 1, and one vertex that no triangle uses (its normal must be the (0,0,1) fallback).
core::Rig gridRig(int n, int T, unsigned seed) {
  core::Rig rig;
  rig.name = "grid" + std::to_string(n);
  test::fillGridMesh(rig, n);
  const int Vgrid = rig.nVertices();
  rig.n.conservativeResize(Vgrid + 1, 3);
  rig.n.row(Vgrid) << 0.5f, 0.5f, 0.5f;  // isolated
  const int V = rig.nVertices();
  rig.B = 0.05f * test::localizedTargets(V, T, seed);
  for (int j = 0; j < T; ++j) {
    rig.rules.controls.push_back("c" + std::to_string(j));
    core::TargetRule r;
    r.kind = core::TargetKind::Primary;
    r.control = j;
    rig.rules.targets.push_back(r);
    rig.targetNames.push_back("c" + std::to_string(j));
  }
  core::JawRig& jaw = rig.jaw;
  jaw.present = true;
  jaw.pivot = Eigen::Vector3f(0.5f, -0.1f, -0.2f);
  jaw.openAxis = Eigen::Vector3f(1.0f, 0.1f, 0.0f).normalized();
  jaw.sideAxis = Eigen::Vector3f::UnitY();
  jaw.forwardDir = Eigen::Vector3f(0.0f, 0.2f, 1.0f).normalized();
  jaw.openAngle = 0.4f;
  jaw.sideAngle = 0.15f;
  jaw.forwardDistance = 0.05f;
  jaw.openControl = 0;
  jaw.leftControl = std::min(1, T - 1);
  jaw.rightControl = std::min(2, T - 1);
  jaw.forwardControl = std::min(3, T - 1);
  jaw.skinWeights.resize(V);
  for (int v = 0; v < V; ++v) jaw.skinWeights[v] = std::max(0.0f, 1.0f - 2.0f * rig.n(v, 1));
  jaw.skinWeights[Vgrid] = 0.7f;
  rig.validate("gridRig");
  return rig;
}

}  // namespace

// [SECTION] host helpers

TEST_CASE("frame_gpu: jawAffine is core::jawTransform of the jaw parameters", "[gpu]") {
  const core::Rig rig = gridRig(4, 5, 1);
  Eigen::VectorXf x = Eigen::VectorXf::Zero(5);
  REQUIRE(gpu::jawAffine(rig.jaw, x).identity);  // rest: the CPU skips LBS
  x << 0.8f, 0.3f, 0.1f, 0.5f, 0.0f;
  const core::JawAffineF a = gpu::jawAffine(rig.jaw, x);
  const Eigen::Affine3f T = core::jawTransform(rig.jaw, core::jawParameters(rig.jaw, x));
  REQUIRE_FALSE(a.identity);
  for (int i = 0; i < 3; ++i) {
    for (int k = 0; k < 3; ++k) REQUIRE(a.L[3 * i + k] == T.linear()(i, k));
    REQUIRE(a.t[i] == T.translation()[i]);
  }
  core::JawRig none;
  REQUIRE(gpu::jawAffine(none, x).identity);
}

TEST_CASE("frame_gpu: bad rig constants and options are rejected naming the field", "[gpu]") {
  core::Rig rig = gridRig(3, 4, 2);
  gpu::FrameGpuOptions o;
  o.blockSize = 100;
  REQUIRE_THROWS_WITH(gpu::FrameGpu(rig, o),
                      Catch::Contains("options.blockSize: expected a multiple of 32 in [32, 1024], got 100"));
  o.blockSize = 2048;
  REQUIRE_THROWS_WITH(gpu::FrameGpu(rig, o), Catch::Contains("got 2048"));
  core::Rig bad = rig;
  bad.jaw.skinWeights.resize(3);
  REQUIRE_THROWS_WITH(gpu::FrameGpu(bad), Catch::Contains("jaw.skinWeights: expected 10 values (one per vertex), got 3"));
  bad = rig;
  bad.triangles(2, 1) = -1;
  REQUIRE_THROWS_WITH(gpu::FrameGpu(bad), Catch::Contains("triangle 2: vertex index: expected 0..9, got -1"));
  REQUIRE_THROWS_WITH(gpu::FrameGpu(core::Positions(0, 3), core::Triangles(0, 3), core::JawRig()),
                      Catch::Contains("n: expected V > 0 vertices, got 0"));
}

// [SECTION] kernels against the CPU stages

TEST_CASE("frame_gpu: grid rigs, random controls, every block size", "[gpu]") {
  const int n = GENERATE(2, 3, 17, 40, 129);  // V = n² + 1: 5 .. 16642 (several blocks, partial last block)
  const int blockSize = GENERATE(32, 256, 1024);
  const int T = 6;
  CAPTURE(n, blockSize);
  const core::Rig rig = gridRig(n, T, 10u + unsigned(n));
  const auto dense = core::makeDenseOperator(rig.B);
  gpu::FrameGpuOptions opt;
  opt.blockSize = blockSize;
  gpu::FrameGpu fg(rig, opt);
  REQUIRE(fg.nVertices() == rig.nVertices());
  REQUIRE(fg.nTriangles() == rig.nTriangles());
  REQUIRE(fg.deviceBytes() >= sizeof(float) * 3 * std::size_t(rig.nVertices()));
  for (unsigned seed = 0; seed < 3; ++seed) {
    CAPTURE(seed);
    const Eigen::VectorXf x = randomControls(T, 1000 * unsigned(n) + seed);
    const CpuFrame ref = cpuFrame(rig, *dense, x);
    REQUIRE((ref.o - ref.p).norm() > 1e-3f);  // the jaw moved something: LBS is exercised
    REQUIRE(ref.N.row(rig.nVertices() - 1) == Eigen::RowVector3f(0, 0, 1));  // the isolated vertex's fallback
    requireMatches(rig, fg, ref, x, 1e-5);
  }
  // rest pose: T = I, LBS is a copy
  const Eigen::VectorXf x0 = Eigen::VectorXf::Zero(T);
  requireMatches(rig, fg, cpuFrame(rig, *dense, x0), x0, 1e-5);
}

TEST_CASE("frame_gpu: demo rig (both sizes), random and clip poses", "[gpu]") {
  const int resolution = GENERATE(0, 1);
  CAPTURE(resolution);
  core::DemoRigOptions ro;
  ro.resolution = resolution;
  const core::Rig rig = core::makeDemoRig(ro);
  REQUIRE(rig.jaw.present);
  const auto dense = core::makeDenseOperator(rig.B);
  gpu::FrameGpu fg(rig);
  std::vector<Eigen::VectorXf> poses = {Eigen::VectorXf::Zero(rig.nControls())};
  for (unsigned s = 0; s < 3; ++s) poses.push_back(randomControls(rig.nControls(), 77 + s));
  Eigen::VectorXf jawOnly = Eigen::VectorXf::Zero(rig.nControls());
  jawOnly[rig.controlIndex("jawOpen")] = 1.0f;
  jawOnly[rig.controlIndex("jawLeft")] = 0.6f;
  poses.push_back(jawOnly);
  for (std::size_t i = 0; i < poses.size(); ++i) {
    CAPTURE(i);
    const CpuFrame ref = cpuFrame(rig, *dense, poses[i]);
    if (i > 0) REQUIRE((ref.o - ref.p).norm() > 1e-3f);
    requireMatches(rig, fg, ref, poses[i], 1e-5);
  }
}

TEST_CASE("frame_gpu: in-place LBS and run-to-run determinism", "[gpu]") {
  const core::Rig rig = gridRig(33, 5, 3);
  const auto dense = core::makeDenseOperator(rig.B);
  gpu::FrameGpu fg(rig);
  const Eigen::VectorXf x = randomControls(5, 4);
  const CpuFrame ref = cpuFrame(rig, *dense, x);
  const int V = rig.nVertices();
  DeviceFrame d(V);
  d.upload(ref.p);
  d.poison();
  fg.evaluate(d.p.data(), x, d.o.data(), d.N.data(), nullptr);
  const core::Positions o1 = download(d.o.data(), V), N1 = download(d.N.data(), V);
  d.poison();
  fg.evaluate(d.p.data(), x, d.o.data(), d.N.data(), nullptr);
  const core::Positions o2 = download(d.o.data(), V), N2 = download(d.N.data(), V);
  REQUIRE(std::memcmp(o1.data(), o2.data(), sizeof(float) * 3 * V) == 0);  // bit-identical: no atomics
  REQUIRE(std::memcmp(N1.data(), N2.data(), sizeof(float) * 3 * V) == 0);
  fg.jawLbs(d.p.data(), x, d.p.data(), nullptr);  // in place: p ← LBS(p)
  const core::Positions inPlace = download(d.p.data(), V);
  INFO(diff(inPlace, o1).describe(inPlace, o1));
  REQUIRE(std::memcmp(inPlace.data(), o1.data(), sizeof(float) * 3 * V) == 0);
}

TEST_CASE("frame_gpu: LBS with T read from device memory equals LBS with T by value", "[gpu]") {
  const core::Rig rig = gridRig(17, 5, 3);
  const auto dense = core::makeDenseOperator(rig.B);
  gpu::FrameGpu fg(rig);
  const int V = rig.nVertices();
  for (unsigned seed : {4u, 5u}) {
    const Eigen::VectorXf x = randomControls(5, seed);
    const CpuFrame ref = cpuFrame(rig, *dense, x);
    DeviceFrame d(V);
    d.upload(ref.p);
    d.poison();
    fg.jawLbs(d.p.data(), gpu::jawAffine(rig.jaw, x), d.o.data(), nullptr);
    const core::Positions byValue = download(d.o.data(), V);
    const core::JawAffineF T = gpu::jawAffine(rig.jaw, x);
    REQUIRE_FALSE(T.identity);
    gpu::DeviceBuffer<core::JawAffineF> dT = gpu::uploadBuffer(&T, 1);
    d.poison();
    fg.jawLbs(d.p.data(), dT.data(), d.o.data(), nullptr);
    const core::Positions fromDevice = download(d.o.data(), V);
    REQUIRE(std::memcmp(byValue.data(), fromDevice.data(), sizeof(float) * 3 * V) == 0);
    REQUIRE(diff(fromDevice, ref.o).maxAbs <= 1e-5 * meshSize(rig.n));
  }
  // T = I on the device: o = p exactly (the CPU's early return), whatever the skin weights are
  const core::JawAffineF I;
  gpu::DeviceBuffer<core::JawAffineF> dI = gpu::uploadBuffer(&I, 1);
  const CpuFrame rest = cpuFrame(rig, *dense, randomControls(5, 6));
  DeviceFrame d(V);
  d.upload(rest.p);
  d.poison();
  fg.jawLbs(d.p.data(), dI.data(), d.o.data(), nullptr);
  const core::Positions o = download(d.o.data(), V);
  REQUIRE(std::memcmp(o.data(), rest.p.data(), sizeof(float) * 3 * V) == 0);
  REQUIRE_THROWS_WITH(fg.jawLbs(d.p.data(), static_cast<const core::JawAffineF*>(nullptr), d.o.data(), nullptr),
                      Catch::Contains("d_T: expected a device pointer"));
}

TEST_CASE("frame_gpu: collapsed triangles get the (0,0,1) fallback like the CPU", "[gpu]") {
  core::Rig rig = gridRig(5, 4, 5);
  rig.n.topRows(10).rowwise() = Eigen::RowVector3f(0.25f, 0.25f, 0.0f);  // two grid rows collapse to one point
  rig.B.setZero();
  const auto dense = core::makeDenseOperator(rig.B);
  gpu::FrameGpu fg(rig);
  const Eigen::VectorXf x = Eigen::VectorXf::Zero(4);
  const CpuFrame ref = cpuFrame(rig, *dense, x);
  REQUIRE(ref.N.row(0) == Eigen::RowVector3f(0, 0, 1));
  REQUIRE(ref.N.row(12) != Eigen::RowVector3f(0, 0, 1));
  requireMatches(rig, fg, ref, x, 1e-6);
}

// [SECTION] the heatmap: e_v = ‖o_v − r_v‖₂ and max_v e_v

TEST_CASE("frame_gpu: vertexDistances and its maximum match core::vertexDistances", "[gpu]") {
  const int V = GENERATE(1, 7, 1023, 1025, 100003);  // one vertex, odd, the max block's size ± 1, many per thread
  const int blockSize = GENERATE(32, 256, 1024);
  CAPTURE(V, blockSize);
  std::mt19937 rng(900u + unsigned(V));
  std::normal_distribution<float> g;
  core::Positions r(V, 3), o(V, 3);
  for (int v = 0; v < V; ++v) {
    r.row(v) << 10.0f * g(rng), 10.0f * g(rng), 10.0f * g(rng);
    const float scale = v % 5 == 4 ? 0.0f : std::pow(10.0f, -float(v % 7));  // exact zeros and 1 .. 1e-6
    o.row(v) = r.row(v) + scale * Eigen::RowVector3f(g(rng), g(rng), g(rng));
  }
  if (V > 2) o(V / 2, 1) = std::numeric_limits<float>::quiet_NaN();  // a NaN distance must not become the max
  Eigen::VectorXf eRef;
  const float maxRef = core::vertexDistances(o, r, eRef);
  REQUIRE(maxRef > 0.0f);
  gpu::FrameGpuOptions opt;
  opt.blockSize = blockSize;
  gpu::FrameGpu fg(r, core::Triangles(0, 3), core::JawRig(), opt);  // vertexDistances needs only V
  gpu::DeviceBuffer<float> dO = gpu::uploadBuffer(o.data(), 3 * std::size_t(V)),
                           dR = gpu::uploadBuffer(r.data(), 3 * std::size_t(V));
  const std::vector<float> nan(std::size_t(V), std::numeric_limits<float>::quiet_NaN());
  gpu::DeviceBuffer<float> dE = gpu::uploadBuffer(nan.data(), nan.size()), dMax = gpu::uploadBuffer(nan.data(), 1);
  fg.vertexDistances(dO.data(), dR.data(), dE.data(), dMax.data(), nullptr);
  FPLAY_CUDA_CHECK(cudaDeviceSynchronize());
  std::vector<float> e(static_cast<std::size_t>(V));
  float maxE = std::numeric_limits<float>::quiet_NaN();
  FPLAY_CUDA_CHECK(cudaMemcpy(e.data(), dE.data(), dE.bytes(), cudaMemcpyDeviceToHost));
  FPLAY_CUDA_CHECK(cudaMemcpy(&maxE, dMax.data(), sizeof(float), cudaMemcpyDeviceToHost));
  double worst = 0.0;
  int worstVertex = -1;
  for (int v = 0; v < V; ++v) {
    if (std::isnan(eRef[v])) {
      REQUIRE(std::isnan(e[std::size_t(v)]));
      continue;
    }
    REQUIRE(std::isfinite(e[std::size_t(v)]));  // written (not the NaN poison)
    const double d = std::abs(double(e[std::size_t(v)]) - double(eRef[v])) / (1e-30 + double(eRef[v]));
    if (d > worst) {
      worst = d;
      worstVertex = v;
    }
  }
  INFO("max relative |e - e_cpu| = " << worst << " at vertex " << worstVertex << "; max e " << maxE << " (CPU "
                                     << maxRef << ")");
  REQUIRE(worst <= 1e-6);  // same IEEE operations in the same order: equal unless the CPU build contracts to FMA
  float maxOfE = 0.0f;  // the reduction is exact: it returns the largest element written
  for (float x : e)
    if (x > maxOfE) maxOfE = x;
  REQUIRE(maxE == maxOfE);
  REQUIRE(std::abs(double(maxE) - double(maxRef)) <= 1e-6 * double(maxRef));
}

TEST_CASE("frame_gpu: vertexDistances of equal frames is zero; the maximum of nothing is 0", "[gpu]") {
  const core::Rig rig = gridRig(6, 3, 2);
  const int V = rig.nVertices();
  gpu::FrameGpu fg(rig);
  gpu::DeviceBuffer<float> dO = gpu::uploadBuffer(rig.n.data(), 3 * std::size_t(V));
  const std::vector<float> nan(std::size_t(V), std::numeric_limits<float>::quiet_NaN());
  gpu::DeviceBuffer<float> dE = gpu::uploadBuffer(nan.data(), nan.size()), dMax = gpu::uploadBuffer(nan.data(), 1);
  fg.vertexDistances(dO.data(), dO.data(), dE.data(), dMax.data(), nullptr);
  std::vector<float> e(static_cast<std::size_t>(V));
  float maxE = -1.0f;
  FPLAY_CUDA_CHECK(cudaDeviceSynchronize());
  FPLAY_CUDA_CHECK(cudaMemcpy(e.data(), dE.data(), dE.bytes(), cudaMemcpyDeviceToHost));
  FPLAY_CUDA_CHECK(cudaMemcpy(&maxE, dMax.data(), sizeof(float), cudaMemcpyDeviceToHost));
  REQUIRE(e == std::vector<float>(std::size_t(V), 0.0f));
  REQUIRE(maxE == 0.0f);
  FPLAY_CUDA_CHECK(cudaMemcpy(dMax.data(), nan.data(), sizeof(float), cudaMemcpyHostToDevice));
  gpu::kernels::maxValue(dE.data(), 0, dMax.data(), nullptr);
  FPLAY_CUDA_CHECK(cudaMemcpy(&maxE, dMax.data(), sizeof(float), cudaMemcpyDeviceToHost));
  REQUIRE(maxE == 0.0f);
}

// [SECTION] the whole device path: DenseGpu writes p = n + B w into the buffer FrameGpu reads

TEST_CASE("frame_gpu: DenseGpu with base = neutral() then FrameGpu equals evaluateFrame", "[gpu]") {
  core::DemoRigOptions ro;
  ro.resolution = 0;
  const core::Rig rig = core::makeDemoRig(ro);
  const auto dense = core::makeDenseOperator(rig.B);
  gpu::FrameGpu fg(rig);
  gpu::DenseGpu mv(rig.B.data(), static_cast<int>(rig.B.rows()), static_cast<int>(rig.B.cols()));
  const int V = rig.nVertices();
  gpu::DeviceBuffer<float> dw(static_cast<std::size_t>(rig.nTargets()));
  DeviceFrame d(V);
  for (unsigned s = 0; s < 2; ++s) {
    CAPTURE(s);
    const Eigen::VectorXf x = randomControls(rig.nControls(), 500 + s);
    const Eigen::VectorXf w = core::activate(rig.rules, x);
    const core::Frame cpu = core::evaluateFrame(rig, *dense, x);
    const core::Positions &P = cpu.positions, &N = cpu.normals;
    FPLAY_CUDA_CHECK(cudaMemcpy(dw.data(), w.data(), dw.bytes(), cudaMemcpyHostToDevice));
    d.poison();
    mv.apply(dw.data(), d.p.data(), fg.neutral());
    fg.evaluate(d.p.data(), x, d.o.data(), d.N.data(), mv.stream());
    mv.synchronize();
    const core::Positions o = download(d.o.data(), V), No = download(d.N.data(), V);
    // the GEMV sums in another order than Eigen's: positions agree to float rounding of B w, normals follow
    const Diff dO = diff(o, P), dN = diff(No, N);
    INFO("positions: " << dO.describe(o, P) << "; normals: " << dN.describe(No, N));
    REQUIRE(dO.maxAbs <= 1e-5 * meshSize(rig.n));
    REQUIRE(dN.maxAbs <= 1e-3);
  }
}
