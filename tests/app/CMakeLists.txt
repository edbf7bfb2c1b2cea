# tests/app: the player (session logic, renderer, headless CLI, scripted window under Xvfb). Two executables:
#   fplay_tests_app          no data; headless renders through EGL (Mesa llvmpipe here), Xvfb for window tests
#   fplay_tests_app_shared   reads ../shared (ICT-FaceKit + Live Link CSVs); exits 77 = SKIPPED when absent
# Each *_test.cpp is one CTest entry (filename tag), like tests/CMakeLists.txt's groups.
file(GLOB _app_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
file(GLOB _app_shared_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/shared_*_test.cpp)
list(REMOVE_ITEM _app_srcs ${_app_shared_srcs} "")

function(fplay_app_tests exe main)
  fplay_test_executable(${exe} app ${main} SOURCES ${ARGN} LIBS fplay_app)
  target_compile_definitions(${exe} PRIVATE
    FPLAY_FACEPLAY_EXE="$<TARGET_FILE:faceplay>"
    FPLAY_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden")
  add_dependencies(${exe} faceplay)
endfunction()

if(_app_srcs)
  fplay_app_tests(fplay_tests_app ${CMAKE_SOURCE_DIR}/tests/main_core.cpp ${_app_srcs})
endif()
if(_app_shared_srcs)
  fplay_app_tests(fplay_tests_app_shared ${CMAKE_SOURCE_DIR}/tests/main_shared.cpp ${_app_shared_srcs})
endif()
