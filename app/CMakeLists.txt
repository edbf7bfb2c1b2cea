# app/: the facepack CLI (always) and the faceplay window app (FPLAY_BUILD_APP).
# facepack subcommands register themselves (app/facepack/command_registry.h), one file per subcommand.
file(GLOB FACEPACK_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/facepack/*.cpp)
add_executable(facepack ${FACEPACK_SOURCES})
target_include_directories(facepack PRIVATE ${CMAKE_SOURCE_DIR} ${CLI11_INCLUDE_DIR})
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)  # libstb-dev: stb_image(_write) for chart.cpp's PNGs
target_link_libraries(facepack PRIVATE fplay_core fplay_warnings nlohmann_json::nlohmann_json PkgConfig::STB)
# No PCH (CMakeLists.txt "build speed"): CLI11's cost is the code of its namespace-scope validator objects, which a
# PCH would put into every facepack source (chart.cpp 2.9 -> 13.4 s CPU measured), not parsing.
if(FPLAY_HAVE_CUDA)
  target_link_libraries(facepack PRIVATE fplay_gpu)
  target_compile_definitions(facepack PRIVATE FPLAY_HAVE_CUDA=1)
endif()

if(FPLAY_BUILD_APP)
  add_subdirectory(faceplay)
endif()
