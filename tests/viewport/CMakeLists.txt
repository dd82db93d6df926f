# Rendering needs an OpenGL context: under Xvfb with Mesa (installed by setup.sh).
add_executable(tst_render tst_render.cpp)
set_target_properties(tst_render PROPERTIES AUTOMOC ON)
target_link_libraries(tst_render PRIVATE mpml3d::viewport Qt6::Test mpml3d::warnings)
target_compile_definitions(tst_render PRIVATE MPML3D_BUILD_DIR="${CMAKE_CURRENT_BINARY_DIR}")
find_program(XVFB_RUN xvfb-run REQUIRED)
add_test(NAME tst_render COMMAND ${XVFB_RUN} -a $<TARGET_FILE:tst_render>)
if(MPML3D_SANITIZE)
  # Mesa's driver leaks a few bytes in objects it allocates when the context is made and
  # frees no more once it is unloaded (the reports name no module of ours). Memory errors
  # are still caught; leak checking stays on for every other suite.
  set_tests_properties(tst_render PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()
