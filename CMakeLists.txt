# FacePlay — real-time player for compressed (HSS) blendshape rigs.
# Targets: fplay_core (numerics + rig model), fplay_gpu (CUDA, optional), fplay_render + faceplay (window app,
# optional), facepack (CLI), test executables (tests/), benchmarks (bench/).
cmake_minimum_required(VERSION 3.22)
project(FacePlay VERSION 0.1.0 LANGUAGES C CXX)

option(FPLAY_BUILD_APP "Build the windowed player (GLFW, GL, ImGui); off for headless GPU machines" ON)
option(FPLAY_WERROR "Treat warnings as errors" OFF)
option(FPLAY_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(FPLAY_BUILD_TESTS "Build the test executables" ON)
option(FPLAY_BUILD_BENCH "Build the benchmark programs" ON)
option(FPLAY_FUZZ "Build the libFuzzer harnesses (clang; scripts/fuzz.sh, docs/fuzzing.md)" OFF)
option(FPLAY_NATIVE "Compile the C++ for this machine's CPU (-march=native): faster here, the binary may not run elsewhere; off in CI (the hot kernels dispatch at run time either way, core/simd_level.h)" OFF)
set(FPLAY_WITH_OPENBLAS "AUTO" CACHE STRING "OpenBLAS as a dense GEMV (core/dense_operator.h, the benchmarks' baseline): AUTO (when found), ON, OFF")
set(FPLAY_WITH_CUDA "AUTO" CACHE STRING "Build the CUDA evaluator: AUTO (when nvcc is found), ON, OFF")
set(FPLAY_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared" CACHE PATH "Read-only shared data (paper, ICT-FaceKit, Live Link CSVs)")

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "" FORCE)
endif()

# ---- CUDA detection -------------------------------------------------------------------------------------------
set(FPLAY_HAVE_CUDA OFF)
if(NOT FPLAY_WITH_CUDA STREQUAL "OFF")
  include(CheckLanguage)
  if(NOT CMAKE_CUDA_COMPILER AND EXISTS /usr/local/cuda/bin/nvcc)
    set(CMAKE_CUDA_COMPILER /usr/local/cuda/bin/nvcc)
  endif()
  check_language(CUDA)
  if(CMAKE_CUDA_COMPILER)
    if(NOT DEFINED CMAKE_CUDA_ARCHITECTURES)
      set(CMAKE_CUDA_ARCHITECTURES 90)
    endif()
    enable_language(CUDA)
    find_package(CUDAToolkit REQUIRED)
    set(FPLAY_HAVE_CUDA ON)
  elseif(FPLAY_WITH_CUDA STREQUAL "ON")
    message(FATAL_ERROR "FPLAY_WITH_CUDA=ON but no CUDA compiler was found")
  endif()
endif()
message(STATUS "FacePlay: CUDA ${FPLAY_HAVE_CUDA}, app ${FPLAY_BUILD_APP}, sanitizers ${FPLAY_SANITIZE}, native ${FPLAY_NATIVE}")
if(FPLAY_NATIVE)
  add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-march=native>)
endif()

# ---- warnings / sanitizers ------------------------------------------------------------------------------------
add_library(fplay_warnings INTERFACE)
target_compile_options(fplay_warnings INTERFACE
  $<$<COMPILE_LANGUAGE:CXX>:-Wall -Wextra -Wpedantic -Wno-unused-parameter>)
if(FPLAY_WERROR)
  target_compile_options(fplay_warnings INTERFACE $<$<COMPILE_LANGUAGE:CXX>:-Werror>)
endif()
if(FPLAY_SANITIZE)
  # GCC 12's -Wmaybe-uninitialized gives false positives under -fsanitize=address (seen in libstdc++'s <regex>,
  # which Catch2's runner includes); the Release build keeps the warning as an error.
  target_compile_options(fplay_warnings INTERFACE $<$<COMPILE_LANGUAGE:CXX>:-Wno-maybe-uninitialized>)
  add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-fsanitize=address,undefined> $<$<COMPILE_LANGUAGE:CXX>:-fno-omit-frame-pointer>
                      $<$<COMPILE_LANGUAGE:CXX>:-fno-sanitize-recover=undefined>)
  add_link_options(-fsanitize=address,undefined)
endif()

if(FPLAY_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FPLAY_FUZZ=ON needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
  endif()
  add_compile_options($<$<COMPILE_LANGUAGE:CXX>:-fsanitize=fuzzer-no-link,address,undefined>
                      $<$<COMPILE_LANGUAGE:CXX>:-fno-sanitize-recover=undefined> $<$<COMPILE_LANGUAGE:CXX>:-fno-omit-frame-pointer>)
  add_link_options(-fsanitize=address,undefined)
endif()

# ---- build speed (CI: 2 cores, no ccache, 30-minute rule; docs/benchmarks.md "Build and CI time") -------------
# Precompiled headers: most of a TU's front-end time here is parsing the same large third-party headers (Catch2's
# single header in every test, Eigen, nlohmann json, CLI11 in facepack, the STL). fplay_precompile(<target>
# <header>...) gives <target> one PCH of those (CMake target_precompile_headers, built once per target, used by
# every source of the target, new files included). Sources that must see a header first with their own macros
# (the Catch2 runners: CATCH_CONFIG_RUNNER) set SKIP_PRECOMPILE_HEADERS. FPLAY_PCH defaults ON, but OFF when the
# compiler launcher is ccache: ccache refuses to cache a TU built with a PCH unless sloppiness includes
# pch_defines,time_macros, so the team's ccache dev builds keep their cross-worktree cache hits without it.
# Test sources (tests/CMakeLists.txt fplay_test_settings; docs/benchmarks.md "Build and CI time", ci2): Catch's
# CATCH_CONFIG_FAST_COMPILE (no try/catch per CHECK: an exception thrown inside a CHECK ends its test case, still a
# failure, instead of being recorded at that assertion), and FPLAY_TEST_OPT (-O1) for the test sources of a Release
# build: fplay_core, the GPU code and the programs keep -O3 (the test binaries may take -O1 copies of inline header
# code that core also uses). No unity builds yet: the test files of one executable reuse file-local names (tests/gpu:
# kNaN, relErr, randomVector; tests/app: kSize, nullMesh, Fixture), so a batch needs those renamed first.
set(_fplay_pch_default ON)
if(CMAKE_CXX_COMPILER_LAUNCHER MATCHES "ccache")
  set(_fplay_pch_default OFF)
endif()
option(FPLAY_PCH "Precompiled headers for the heavy third-party headers (fplay_precompile)" ${_fplay_pch_default})
set(FPLAY_TEST_OPT "-O1" CACHE STRING "Optimization flag of the test sources in Release builds (the code under test keeps -O3)")
function(fplay_precompile target)
  if(FPLAY_PCH)
    target_precompile_headers(${target} PRIVATE ${ARGN})
  endif()
endfunction()
# The STL headers most sources include (with Eigen, in every PCH). <Eigen/Dense>: core's handle_model.h, jaw.h,
# mesh_bvh.h and skin.h include <Eigen/Geometry>, which brings LU and SVD, into about half of all TUs anyway.
set(FPLAY_PCH_STL <algorithm> <cmath> <cstdint> <cstdio> <cstring> <filesystem> <functional> <limits> <map>
    <memory> <numeric> <optional> <set> <sstream> <stdexcept> <string> <unordered_map> <utility> <vector>)

# ---- dependencies (all Debian packages; scripts/install-deps.sh) ---------------------------------------------
find_package(PkgConfig REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(OpenMP REQUIRED COMPONENTS CXX)
find_package(NLopt REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 QUIET CONFIG)
find_package(meshoptimizer REQUIRED CONFIG)  # EXT_meshopt_compression (core/gltf_decode)
find_package(draco REQUIRED CONFIG)          # KHR_draco_mesh_compression (core/gltf_decode)
pkg_check_modules(XXHASH REQUIRED IMPORTED_TARGET libxxhash)
set(FPLAY_HAVE_OPENBLAS OFF)
if(NOT FPLAY_WITH_OPENBLAS STREQUAL "OFF")
  if(FPLAY_WITH_OPENBLAS STREQUAL "ON")
    pkg_check_modules(OPENBLAS REQUIRED IMPORTED_TARGET openblas)
  else()
    pkg_check_modules(OPENBLAS QUIET IMPORTED_TARGET openblas)
  endif()
  if(OPENBLAS_FOUND)
    set(FPLAY_HAVE_OPENBLAS ON)
  endif()
endif()
message(STATUS "FacePlay: OpenBLAS dense GEMV ${FPLAY_HAVE_OPENBLAS}")
pkg_check_modules(TINYGLTF REQUIRED IMPORTED_TARGET tinygltf)
pkg_check_modules(TINYOBJ REQUIRED IMPORTED_TARGET tinyobjloader)
find_path(METIS_INCLUDE_DIR metis.h REQUIRED)
find_library(METIS_LIBRARY metis REQUIRED)
find_path(STB_INCLUDE_DIR stb_image_write.h PATH_SUFFIXES stb REQUIRED)
find_path(CLI11_INCLUDE_DIR CLI/CLI.hpp REQUIRED)
if(TARGET NLopt::nlopt_cxx)
  set(FPLAY_NLOPT NLopt::nlopt_cxx)
else()
  set(FPLAY_NLOPT NLopt::nlopt)
endif()

# ---- shared data (read-only, never copied into the repo) ------------------------------------------------------
# ICT-FaceKit is extracted into the build tree at configure time when ../shared is present.
set(FPLAY_DATA_DIR "${CMAKE_BINARY_DIR}/_data")
set(FPLAY_ICT_DIR "")
set(FPLAY_LIVELINK_DIR "")
if(EXISTS "${FPLAY_SHARED_DIR}/data/ict-facekit.tar.xz")
  set(FPLAY_ICT_DIR "${FPLAY_DATA_DIR}/ict/ict-facekit")
  if(NOT EXISTS "${FPLAY_DATA_DIR}/ict/.extracted")
    message(STATUS "FacePlay: extracting ICT-FaceKit into ${FPLAY_DATA_DIR}/ict")
    file(MAKE_DIRECTORY "${FPLAY_DATA_DIR}/ict")
    execute_process(COMMAND tar xJf "${FPLAY_SHARED_DIR}/data/ict-facekit.tar.xz" -C "${FPLAY_DATA_DIR}/ict"
                    RESULT_VARIABLE _tar_rc)
    if(_tar_rc EQUAL 0)
      file(TOUCH "${FPLAY_DATA_DIR}/ict/.extracted")
    else()
      message(WARNING "FacePlay: extracting ICT-FaceKit failed (${_tar_rc}); ICT tests will skip")
      set(FPLAY_ICT_DIR "")
    endif()
  endif()
endif()
if(EXISTS "${FPLAY_SHARED_DIR}/data/livelink-face")
  set(FPLAY_LIVELINK_DIR "${FPLAY_SHARED_DIR}/data/livelink-face")
endif()

# ---- targets --------------------------------------------------------------------------------------------------
add_subdirectory(core)
add_subdirectory(gpu)
if(FPLAY_BUILD_APP)
  add_subdirectory(render)
endif()
add_subdirectory(app)
if(FPLAY_BUILD_BENCH)
  add_subdirectory(bench)
endif()
if(FPLAY_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
add_subdirectory(fuzz)
