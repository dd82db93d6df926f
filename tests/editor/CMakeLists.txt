# The IDE's tests: under Xvfb with Mesa (the main window holds an OpenGL viewport).
add_executable(tst_editor tst_editor.cpp)
set_target_properties(tst_editor PROPERTIES AUTOMOC ON)
target_link_libraries(tst_editor PRIVATE mpml3d::editor Qt6::Test mpml3d::warnings)
mpml3d_reuse_pch(mpml3d_editor tst_editor)
target_include_directories(tst_editor PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(tst_editor PRIVATE MPML3D_BUILD_DIR="${CMAKE_CURRENT_BINARY_DIR}"
                           MPML3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
find_program(XVFB_RUN xvfb-run REQUIRED)
add_test(NAME tst_editor COMMAND ${XVFB_RUN} -a $<TARGET_FILE:tst_editor>)
if(MPML3D_SANITIZE)
  set_tests_properties(tst_editor PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()
