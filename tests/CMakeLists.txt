# Tests: Catch2 v2 (Debian's catch2). One executable per group; one CTest entry per test source file, run with
# Catch's filename tags (-# "[#file]") and --warn NoTests so a file whose tests do not run fails.
#   core/   fplay_tests_core    no data, no GPU (also run under ASan+UBSan in CI), label "core"
#   shared/ fplay_tests_shared  reads ../shared (ICT-FaceKit, Live Link CSVs); exits 77 = SKIPPED when absent
#   app/    fplay_tests_app     player / renderer / CLI end-to-end (Xvfb, EGL); built with FPLAY_BUILD_APP
#   gpu/    fplay_tests_gpu     CUDA vs CPU reference; exits 77 = SKIPPED without a CUDA device
#   cli/    fplay_tests_cli     facepack end to end on files the tests write (exit codes, error text); no data, no GPU
find_package(Catch2 2 REQUIRED)

# fplay_test_executable(<exe> <label> <main> SOURCES <srcs...> [LIBS <libs...>]): one Catch2 executable with the
# test-path defines; each source file becomes one CTest entry "<label>.<file>" (filename tag, SKIP_RETURN_CODE 77).
# Build speed (CMakeLists.txt "build speed"): each Catch2 runner (main_core.cpp, main_shared.cpp, main_gpu.cpp —
# Catch's whole implementation, the slowest test TU) is compiled once, into an object library
# fplay_test_main_<name> that every executable using it links, not once per executable; and all test executables
# share one precompiled header of Catch2, Eigen/Dense, nlohmann json and the STL (fplay_test_pch). Every test
# source (and the PCH) gets CATCH_CONFIG_FAST_COMPILE and, in Release, FPLAY_TEST_OPT (-O1; CMakeLists.txt).
function(fplay_test_settings target)
  target_include_directories(${target} PRIVATE ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/tests)
  target_link_libraries(${target} PRIVATE Catch2::Catch2 fplay_core fplay_warnings nlohmann_json::nlohmann_json)
  target_compile_definitions(${target} PRIVATE
    FPLAY_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
    FPLAY_BINARY_DIR="${CMAKE_BINARY_DIR}"
    FPLAY_TEST_TMP_DIR="${CMAKE_BINARY_DIR}/_test_tmp"
    FPLAY_SHARED_DIR="${FPLAY_SHARED_DIR}"
    FPLAY_ICT_DIR="${FPLAY_ICT_DIR}"
    FPLAY_LIVELINK_DIR="${FPLAY_LIVELINK_DIR}"
    CATCH_CONFIG_FAST_COMPILE)
  target_compile_options(${target} PRIVATE $<$<AND:$<CONFIG:Release>,$<COMPILE_LANGUAGE:CXX>>:${FPLAY_TEST_OPT}>)
endfunction()

# fplay_test_pch: the test executables' precompiled header (Catch2, Eigen/Dense, nlohmann json, the STL), built once
# in this object library of one empty source and reused by every test executable (PRECOMPILE_HEADERS_REUSE_FROM:
# same compiler flags; the executables' extra -D / -I do not touch these headers).
if(FPLAY_PCH)
  file(CONFIGURE OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/fplay_test_pch.cpp CONTENT "// the test PCH's carrier (tests/CMakeLists.txt)\n")
  add_library(fplay_test_pch OBJECT ${CMAKE_CURRENT_BINARY_DIR}/fplay_test_pch.cpp)
  fplay_test_settings(fplay_test_pch)
  fplay_precompile(fplay_test_pch <catch2/catch.hpp> <Eigen/Dense> <nlohmann/json.hpp> ${FPLAY_PCH_STL})
endif()

function(fplay_test_executable exe label main)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  get_filename_component(_main_name ${main} NAME_WE)
  set(_main_lib fplay_test_${_main_name})
  if(NOT TARGET ${_main_lib})  # main_gpu.cpp's runner asks fplay_gpu for the device: it links what its users link
    add_library(${_main_lib} OBJECT ${CMAKE_SOURCE_DIR}/tests/${_main_name}.cpp)
    fplay_test_settings(${_main_lib})
    target_link_libraries(${_main_lib} PRIVATE ${ARG_LIBS})
  endif()
  add_executable(${exe} ${ARG_SOURCES})
  fplay_test_settings(${exe})
  target_link_libraries(${exe} PRIVATE ${_main_lib} ${ARG_LIBS})
  if(FPLAY_PCH)  # the one test PCH (fplay_test_pch above), not one per executable (~10 s CPU each)
    set_target_properties(${exe} PROPERTIES PRECOMPILE_HEADERS_REUSE_FROM fplay_test_pch)
  endif()
  foreach(_src ${ARG_SOURCES})
    get_filename_component(_name ${_src} NAME_WE)
    add_test(NAME ${label}.${_name} COMMAND ${exe} "-#" "[#${_name}]" --warn NoTests)
    set_tests_properties(${label}.${_name} PROPERTIES LABELS ${label} SKIP_RETURN_CODE 77)
  endforeach()
endfunction()

function(fplay_test_group group exe main)
  file(GLOB _srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${group}/*_test.cpp)
  if(_srcs)
    fplay_test_executable(${exe} ${group} ${main} SOURCES ${_srcs})
  endif()
endfunction()

file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/_test_tmp)
fplay_test_group(core fplay_tests_core main_core.cpp)
target_link_libraries(fplay_tests_core PRIVATE fplay_gpu_plan)  # hss_gpu_plan_test: the GPU launch plan, no GPU
# gltf_decode_test encodes with meshoptimizer and draco. libtinygltf first: Debian's libdraco exports its own,
# older tinygltf (another TinyGLTF layout), and whichever library comes first in the load order supplies the
# tinygltf symbols (gltf_io_test checks that they come from libtinygltf).
target_link_libraries(fplay_tests_core PRIVATE PkgConfig::TINYGLTF meshoptimizer::meshoptimizer draco::draco)
fplay_test_group(shared fplay_tests_shared main_shared.cpp)
if(TARGET fplay_tests_shared)
  target_compile_definitions(fplay_tests_shared PRIVATE FPLAY_FACEPACK_EXE="$<TARGET_FILE:facepack>")
  add_dependencies(fplay_tests_shared facepack)
endif()
if(FPLAY_BUILD_APP)
  add_subdirectory(app)
endif()
if(FPLAY_HAVE_CUDA)
  add_subdirectory(gpu)
endif()
add_subdirectory(cli)
