// skin_gpu_test.cpp — gpu::SkinGpu (gpu/skin_gpu.h) against its CPU reference core::applySkinLbs: the skinned test
// rig (a non-joint root, two joints, blended weights, one unweighted vertex) in posed skeletons, in place and out of
// place; the device output is poisoned with NaN first, so an element the kernel does not write fails. Needs a CUDA
// device (exit 77 = Skipped without one).
#include <catch2/catch.hpp>
#include <limits>
#include <vector>

#include <cuda_runtime.h>

#include "core/error.h"
#include "core/skeletal_clip.h"
#include "core/skin.h"
#include "gltf_corpus.h"
#include "gpu/cuda_check.h"
#include "gpu/device_buffer.h"
#include "gpu/skin_gpu.h"

using namespace fplay;

TEST_CASE("skin_gpu: LBS of the sampled joint matrices equals core::applySkinLbs", "[gpu]") {
  core::Rig rig = test::makeSkinnedTestRig();
  rig.skin.vertexWeights.row(3).setZero();  // an unweighted vertex stays where it is
  const core::Skin& skin = rig.skin;
  gpu::SkinGpu g(skin);
  REQUIRE(g.nVertices() == rig.nVertices());
  REQUIRE(g.nJoints() == 2);
  const int V = rig.nVertices();
  gpu::DeviceBuffer<float> p = gpu::uploadBuffer(rig.n.data(), 3 * std::size_t(V)), o(3 * std::size_t(V));
  for (const double t : {0.0, 0.3, 0.8}) {
    CAPTURE(t);
    core::SkinPose pose = core::sampleSkinPose(skin, rig.skeletalClips[0], t);
    pose[0].s = Eigen::Vector3f(1.0f, 1.25f, 0.8f);  // a scaled root too
    core::JointMatrices K;
    core::jointMatrices(skin, pose, K);
    core::Positions cpu = rig.n;
    core::applySkinLbs(skin, K, cpu);
    const std::vector<float> nan(3 * std::size_t(V), std::numeric_limits<float>::quiet_NaN());
    FPLAY_CUDA_CHECK(cudaMemcpy(o.data(), nan.data(), o.bytes(), cudaMemcpyHostToDevice));
    g.uploadJointMatrices(K, nullptr);
    g.apply(p.data(), g.jointMatrices(), o.data(), nullptr);
    core::Positions dev(V, 3);
    FPLAY_CUDA_CHECK(cudaMemcpy(dev.data(), o.data(), o.bytes(), cudaMemcpyDeviceToHost));
    REQUIRE(dev.allFinite());
    REQUIRE((dev - cpu).cwiseAbs().maxCoeff() <= 1e-6f * (1.0f + cpu.cwiseAbs().maxCoeff()));
    REQUIRE(dev.row(3) == rig.n.row(3));
    // in place
    gpu::DeviceBuffer<float> q = gpu::uploadBuffer(rig.n.data(), 3 * std::size_t(V));
    g.apply(q.data(), g.jointMatrices(), q.data(), nullptr);
    core::Positions inPlace(V, 3);
    FPLAY_CUDA_CHECK(cudaMemcpy(inPlace.data(), q.data(), q.bytes(), cudaMemcpyDeviceToHost));
    REQUIRE(inPlace == dev);
  }
  core::JointMatrices wrong(3, 12);
  REQUIRE_THROWS_AS(g.uploadJointMatrices(wrong, nullptr), InvalidInput);
  REQUIRE_THROWS_AS(gpu::SkinGpu(core::Skin()), InvalidInput);
}
