// evaluator_device_test.cpp — --device cpu|cuda|auto → which FrameEvaluator (app/faceplay/evaluator_device.h), on
// whatever this machine has: without CUDA in the build or without a device, auto is the CPU and cuda is an error
// naming why; with a device, auto and cuda build the CUDA evaluator for dense (tests/app/gpu_* cover it further).
#include <catch2/catch.hpp>

#include "app/faceplay/evaluator_device.h"
#include "app_test_rig.h"
#ifdef FPLAY_HAVE_CUDA
#include "gpu/device_info.h"
#endif

using namespace fplay;

TEST_CASE("evaluator_device: cpu is always the CPU; unknown devices are rejected", "[app]") {
  const auto rig = std::make_shared<const core::Rig>(test::tinyRig());
  app::RepresentationSet reps(rig);
  REQUIRE(app::deviceChoices() == std::vector<std::string>{"cpu", "cuda", "auto"});
  std::string note = "stale";
  const auto cpu = app::makeFrameEvaluator("cpu", *rig, reps, core::Representation::Dense, &note);
  REQUIRE_THAT(cpu->device(), Catch::StartsWith("CPU"));
  REQUIRE(cpu->representation() == "dense");
  REQUIRE(note.empty());
  REQUIRE_FALSE(app::wantsCuda("cpu", core::Representation::Hss));
  REQUIRE_FALSE(app::wantsCuda("auto", core::Representation::Csr));  // no CUDA path for csr
  REQUIRE_THROWS_WITH(app::makeFrameEvaluator("gpu", *rig, reps, core::Representation::Dense),
                      Catch::Contains("device: expected one of cpu, cuda, auto, got \"gpu\""));
  REQUIRE_THROWS_WITH(app::wantsCuda("", core::Representation::Dense), Catch::Contains("got \"\""));
  REQUIRE_THROWS_WITH(app::makeFrameEvaluator("cpu", *rig, reps, core::parseRepresentation("nope")),
                      Catch::Contains("\"nope\""));
}

TEST_CASE("evaluator_device: auto follows the machine, cuda without CUDA is an error", "[app]") {
  const auto rig = std::make_shared<const core::Rig>(test::tinyRig());
  app::RepresentationSet reps(rig);
#ifdef FPLAY_HAVE_CUDA
  const gpu::DeviceInfo d = gpu::deviceInfo();
  INFO("CUDA build; device: " << (d.available ? d.name : "none (" + d.reason + ")"));
  REQUIRE(app::wantsCuda("auto", core::Representation::Dense) == d.available);
  const auto ev = app::makeFrameEvaluator("auto", *rig, reps, core::Representation::Dense);
  REQUIRE_THAT(ev->device(), Catch::StartsWith(d.available ? "CUDA " : "CPU"));
  if (!d.available)
    REQUIRE_THROWS_WITH(app::makeFrameEvaluator("cuda", *rig, reps, core::Representation::Dense),
                        Catch::Contains("--device cuda: no CUDA device: " + d.reason));
#else
  REQUIRE_FALSE(app::wantsCuda("auto", core::Representation::Dense));
  REQUIRE_THAT(app::makeFrameEvaluator("auto", *rig, reps, core::Representation::Dense)->device(),
               Catch::StartsWith("CPU"));
  REQUIRE_THROWS_WITH(app::makeFrameEvaluator("cuda", *rig, reps, core::Representation::Dense),
                      Catch::Contains("--device cuda: this build has no CUDA"));
#endif
}
