# Benchmark programs (not tests): each bench/*.cpp is one executable fplay_bench_<name>.
file(GLOB FPLAY_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
foreach(_src ${FPLAY_BENCH_SOURCES})
  get_filename_component(_name ${_src} NAME_WE)
  add_executable(fplay_bench_${_name} ${_src})
  target_include_directories(fplay_bench_${_name} PRIVATE ${CMAKE_SOURCE_DIR} ${CLI11_INCLUDE_DIR})
  target_link_libraries(fplay_bench_${_name} PRIVATE fplay_core fplay_warnings nlohmann_json::nlohmann_json)
endforeach()
