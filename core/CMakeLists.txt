# fplay_core: numerics and the rig model. STL, Eigen, OpenMP and small parsing libraries only (no GL/CUDA/GLFW/ImGui).
file(GLOB FPLAY_CORE_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_library(fplay_core STATIC ${FPLAY_CORE_SOURCES})
target_include_directories(fplay_core PUBLIC ${CMAKE_SOURCE_DIR} PRIVATE ${METIS_INCLUDE_DIR})
target_link_libraries(fplay_core
  PUBLIC Eigen3::Eigen OpenMP::OpenMP_CXX
  PRIVATE fplay_warnings nlohmann_json::nlohmann_json PkgConfig::XXHASH PkgConfig::TINYGLTF PkgConfig::TINYOBJ
          # draco after tinygltf: libdraco bundles an older tinygltf whose symbols must not win (tests/CMakeLists.txt)
          meshoptimizer::meshoptimizer draco::draco ${METIS_LIBRARY} ${FPLAY_NLOPT})
set_target_properties(fplay_core PROPERTIES POSITION_INDEPENDENT_CODE ON)
fplay_precompile(fplay_core <Eigen/Dense> ${FPLAY_PCH_STL})  # build speed: CMakeLists.txt "build speed"
if(FPLAY_HAVE_OPENBLAS)  # dense_operator.cpp's DenseGemv::OpenBlas
  target_link_libraries(fplay_core PRIVATE PkgConfig::OPENBLAS)
  set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/dense_operator.cpp PROPERTIES COMPILE_DEFINITIONS FPLAY_HAVE_OPENBLAS=1)
endif()
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/version.cpp PROPERTIES
  COMPILE_DEFINITIONS "FPLAY_VERSION=\"${PROJECT_VERSION}\"")
