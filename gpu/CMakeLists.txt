# gpu/: fplay_gpu_plan — HssGpu's launch plan in plain C++ (hss_gpu_plan.cpp; always built, so tests/core checks
# it without a GPU) — and, when CUDA is available (FPLAY_WITH_CUDA), fplay_gpu: the device operators behind
# device_operator.h (hss_gpu, dense_gpu: a .h/.cu pair each), the frame stages (frame_gpu), RAII device buffers,
# cuda_check.h, device_info.
add_library(fplay_gpu_plan STATIC ${CMAKE_CURRENT_SOURCE_DIR}/hss_gpu_plan.cpp)
target_include_directories(fplay_gpu_plan PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(fplay_gpu_plan PUBLIC fplay_core PRIVATE fplay_warnings)
set_target_properties(fplay_gpu_plan PROPERTIES POSITION_INDEPENDENT_CODE ON)
if(NOT FPLAY_HAVE_CUDA)
  return()
endif()
file(GLOB FPLAY_GPU_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cu ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM FPLAY_GPU_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/hss_gpu_plan.cpp)
add_library(fplay_gpu STATIC ${FPLAY_GPU_SOURCES})
target_include_directories(fplay_gpu PUBLIC ${CMAKE_SOURCE_DIR})
target_link_libraries(fplay_gpu PUBLIC fplay_core fplay_gpu_plan CUDA::cudart)
target_compile_definitions(fplay_gpu PUBLIC FPLAY_HAVE_CUDA=1)
set_target_properties(fplay_gpu PROPERTIES CUDA_SEPARABLE_COMPILATION OFF POSITION_INDEPENDENT_CODE ON)
target_compile_options(fplay_gpu PRIVATE $<$<COMPILE_LANGUAGE:CUDA>:--expt-relaxed-constexpr -Xcompiler=-Wall>)
target_link_libraries(fplay_gpu PRIVATE fplay_warnings)
