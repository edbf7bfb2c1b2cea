# faceplay: the windowed player (GLFW + OpenGL 3.3 core + Dear ImGui) and its headless EGL renderer.
#   fplay_app   the app logic (session, evaluators, panels, window, headless, scripts) — tests link it; with
#               FPLAY_HAVE_CUDA also the CUDA evaluator (cuda_frame_evaluator.cpp, cuda_gl_interop.cpp) and fplay_gpu
#   faceplay    main.cpp only
# Dear ImGui: Debian's libimgui-dev ships libimgui.a (1.86, same version as /usr/include/imgui) — we link its core
# (imgui, draw, widgets, tables; it needs libstb, hence pkg-config) and compile the GLFW and OpenGL3 backends from the package's example sources into
# fplay_app (the archive's copies of those two objects are then never pulled in).
pkg_check_modules(GLFW3 REQUIRED IMPORTED_TARGET glfw3)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET imgui)  # -limgui plus libstb (imgui_draw uses stb_truetype)
find_path(IMGUI_INCLUDE_DIR imgui.h PATHS /usr/include/imgui REQUIRED)
set(IMGUI_BACKEND_DIR /usr/share/doc/libimgui-dev/examples/backends CACHE PATH "Dear ImGui backend sources")
if(NOT EXISTS ${IMGUI_BACKEND_DIR}/imgui_impl_glfw.cpp OR NOT EXISTS ${IMGUI_BACKEND_DIR}/imgui_impl_opengl3.cpp)
  message(FATAL_ERROR "imgui backends not found in ${IMGUI_BACKEND_DIR} (install libimgui-dev)")
endif()

add_library(fplay_imgui_backends STATIC ${IMGUI_BACKEND_DIR}/imgui_impl_glfw.cpp ${IMGUI_BACKEND_DIR}/imgui_impl_opengl3.cpp)
target_include_directories(fplay_imgui_backends SYSTEM PUBLIC ${IMGUI_INCLUDE_DIR} ${IMGUI_INCLUDE_DIR}/backends)
target_link_libraries(fplay_imgui_backends PUBLIC PkgConfig::GLFW3 PkgConfig::IMGUI ${CMAKE_DL_LIBS})

file(GLOB FPLAY_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
list(REMOVE_ITEM FPLAY_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/main.cpp)
if(NOT FPLAY_HAVE_CUDA)  # the CUDA evaluator and its CUDA–GL interop need fplay_gpu
  list(REMOVE_ITEM FPLAY_APP_SOURCES ${CMAKE_CURRENT_SOURCE_DIR}/cuda_frame_evaluator.cpp
       ${CMAKE_CURRENT_SOURCE_DIR}/cuda_gl_interop.cpp)
endif()
add_library(fplay_app STATIC ${FPLAY_APP_SOURCES})
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/app_options.cpp PROPERTIES
  COMPILE_DEFINITIONS "FPLAY_ASSETS_DIR=\"${CMAKE_SOURCE_DIR}/assets\"")  # the default face (app_options.h)
target_include_directories(fplay_app PUBLIC ${CMAKE_SOURCE_DIR} PRIVATE ${CLI11_INCLUDE_DIR})
target_link_libraries(fplay_app PUBLIC fplay_render fplay_core fplay_imgui_backends nlohmann_json::nlohmann_json
                      PRIVATE fplay_warnings)
if(FPLAY_HAVE_CUDA)  # PUBLIC: FPLAY_HAVE_CUDA=1 and the CUDA runtime reach the tests that link fplay_app
  target_link_libraries(fplay_app PUBLIC fplay_gpu)
endif()

# build speed (CMakeLists.txt "build speed"): nlohmann json (script.h, 12 of 48 sources) and ImGui (15) too
fplay_precompile(fplay_app <Eigen/Dense> <nlohmann/json.hpp> <imgui.h> ${FPLAY_PCH_STL})

add_executable(faceplay main.cpp)
target_link_libraries(faceplay PRIVATE fplay_app fplay_warnings)
