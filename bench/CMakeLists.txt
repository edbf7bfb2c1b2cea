# Benchmark programs (not tests): each bench/*.cpp is one executable fplay_bench_<name>. gpu_*.cpp are CUDA
# benchmarks: built only with the CUDA build (fplay_gpu) and linked with it.
file(GLOB FPLAY_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(_src ${FPLAY_BENCH_SOURCES})
  get_filename_component(_name ${_src} NAME_WE)
  if(_name MATCHES "^gpu_" AND NOT TARGET fplay_gpu)
    continue()
  endif()
  add_executable(fplay_bench_${_name} ${_src})
  target_include_directories(fplay_bench_${_name} PRIVATE ${CMAKE_SOURCE_DIR} ${CLI11_INCLUDE_DIR})
  target_link_libraries(fplay_bench_${_name} PRIVATE fplay_core fplay_warnings nlohmann_json::nlohmann_json)
  if(_name MATCHES "^gpu_")
    target_link_libraries(fplay_bench_${_name} PRIVATE fplay_gpu)
    if(TARGET CUDA::cublas)  # the cuBLAS SGEMV baseline
      target_link_libraries(fplay_bench_${_name} PRIVATE CUDA::cublas)
      target_compile_definitions(fplay_bench_${_name} PRIVATE FPLAY_HAVE_CUBLAS=1)
    endif()
  endif()
endforeach()
