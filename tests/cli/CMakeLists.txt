# tests/cli: fplay_tests_cli — facepack end to end on files the tests write themselves (core writers, the demo rig,
# small and broken glTF / .hss / CSV files): exit codes, and error text naming the file, the field and the value.
# No ../shared, no GPU; one CTest entry per *_test.cpp, label "cli" (tests/CMakeLists.txt: fplay_test_executable).
file(GLOB _cli_srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*_test.cpp)
fplay_test_executable(fplay_tests_cli cli ${CMAKE_SOURCE_DIR}/tests/main_core.cpp SOURCES ${_cli_srcs})
target_compile_definitions(fplay_tests_cli PRIVATE FPLAY_FACEPACK_EXE="$<TARGET_FILE:facepack>")
add_dependencies(fplay_tests_cli facepack)
