# tests/app: the player (session logic, renderer, headless CLI, scripted window under Xvfb). Three executables:
#   fplay_tests_app          no data; headless renders through EGL (Mesa llvmpipe here), Xvfb for window tests
#   fplay_tests_app_shared   reads ../shared (ICT-FaceKit + Live Link CSVs); exits 77 = SKIPPED when absent
#   fplay_tests_app_gpu      gpu_*_test.cpp: the CUDA evaluator (FPLAY_HAVE_CUDA builds); exits 77 = SKIPPED without
#                            a CUDA device; labels "app" and "gpu"
# Each *_test.cpp is one CTest entry (filename tag), like tests/CMakeLists.txt's groups.
file(GLOB _app_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
file(GLOB _app_shared_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/shared_*_test.cpp)
file(GLOB _app_gpu_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gpu_*_test.cpp)
list(REMOVE_ITEM _app_srcs ${_app_shared_srcs} ${_app_gpu_srcs} "")

# fplay_review_driver: a scripted review session in its own process (review_session_test kills it with SIGKILL).
add_executable(fplay_review_driver review_driver.cpp)
target_include_directories(fplay_review_driver PRIVATE ${CMAKE_SOURCE_DIR} ${CMAKE_SOURCE_DIR}/tests)
target_link_libraries(fplay_review_driver PRIVATE fplay_app fplay_warnings)

# fplay_export_driver: the player's clip / rig export in its own process (killed_export_test kills it mid-write).
add_executable(fplay_export_driver export_driver.cpp)
target_include_directories(fplay_export_driver PRIVATE ${CMAKE_SOURCE_DIR})
target_link_libraries(fplay_export_driver PRIVATE fplay_app fplay_warnings)

function(fplay_app_tests exe main)
  fplay_test_executable(${exe} app ${main} SOURCES ${ARGN} LIBS fplay_app)
  target_compile_definitions(${exe} PRIVATE
    FPLAY_FACEPLAY_EXE="$<TARGET_FILE:faceplay>"
    FPLAY_FACEPACK_EXE="$<TARGET_FILE:facepack>"
    FPLAY_REVIEW_DRIVER_EXE="$<TARGET_FILE:fplay_review_driver>"
    FPLAY_EXPORT_DRIVER_EXE="$<TARGET_FILE:fplay_export_driver>"
    FPLAY_GOLDEN_DIR="${CMAKE_CURRENT_SOURCE_DIR}/golden")
  add_dependencies(${exe} faceplay facepack fplay_review_driver fplay_export_driver)
endfunction()

if(_app_srcs)
  fplay_app_tests(fplay_tests_app ${CMAKE_SOURCE_DIR}/tests/main_core.cpp ${_app_srcs})
endif()
if(_app_shared_srcs)
  fplay_app_tests(fplay_tests_app_shared ${CMAKE_SOURCE_DIR}/tests/main_shared.cpp ${_app_shared_srcs})
endif()
if(_app_gpu_srcs AND FPLAY_HAVE_CUDA)
  fplay_app_tests(fplay_tests_app_gpu ${CMAKE_SOURCE_DIR}/tests/main_gpu.cpp ${_app_gpu_srcs})
  foreach(_src ${_app_gpu_srcs})
    get_filename_component(_name ${_src} NAME_WE)
    set_property(TEST app.${_name} APPEND PROPERTY LABELS gpu)
  endforeach()
endif()
