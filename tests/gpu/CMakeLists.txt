# gpu/: fplay_tests_gpu — every CUDA kernel against its CPU reference in core/; exits 77 (SKIPPED) without a device.
file(GLOB _gpu_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
if(_gpu_srcs)
  fplay_test_executable(fplay_tests_gpu gpu ${CMAKE_SOURCE_DIR}/tests/main_gpu.cpp SOURCES ${_gpu_srcs} LIBS fplay_gpu)
endif()
