# Rendering needs an OpenGL context: under Xvfb with Mesa (installed by setup.sh).
add_executable(tst_render tst_render.cpp)
set_target_properties(tst_render PROPERTIES AUTOMOC ON)
target_link_libraries(tst_render PRIVATE mpml3d::viewport Qt6::Test mpml3d::warnings)
target_include_directories(tst_render PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(tst_render PRIVATE MPML3D_BUILD_DIR="${CMAKE_CURRENT_BINARY_DIR}"
                           MPML3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
find_program(XVFB_RUN xvfb-run REQUIRED)
add_test(NAME tst_render COMMAND ${XVFB_RUN} -a $<TARGET_FILE:tst_render>)
if(MPML3D_SANITIZE)
  # Mesa's driver leaks a few bytes in objects it allocates when the context is made and
  # frees no more once it is unloaded (the reports name no module of ours). Memory errors
  # are still caught; leak checking stays on for every other suite.
  set_tests_properties(tst_render PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()

add_executable(tst_overlays tst_overlays.cpp)
set_target_properties(tst_overlays PROPERTIES AUTOMOC ON)
target_link_libraries(tst_overlays PRIVATE mpml3d::viewport Qt6::Test mpml3d::warnings)
target_include_directories(tst_overlays PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(tst_overlays PRIVATE MPML3D_BUILD_DIR="${CMAKE_CURRENT_BINARY_DIR}"
                           MPML3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME tst_overlays COMMAND ${XVFB_RUN} -a $<TARGET_FILE:tst_overlays>)
mpml3d_reuse_pch(mpml3d_viewport tst_render tst_overlays)

# mpml3d render on a machine without a display starts its own Xvfb; --fps/--until give a
# sequence (0, 0.25, ..., 1: five frames).
add_test(NAME render_without_display
         COMMAND ${CMAKE_COMMAND} -E env --unset=DISPLAY --unset=WAYLAND_DISPLAY --unset=QT_QPA_PLATFORM
                 $<TARGET_FILE:mpml3d> render ${PROJECT_SOURCE_DIR}/examples/museum-guide.mpml3d
                 --fps 4 --until 1 --size 160x120 --overlays all
                 --out ${CMAKE_CURRENT_BINARY_DIR}/render-without-display)
set_tests_properties(render_without_display PROPERTIES
  PASS_REGULAR_EXPRESSION "frame-0.000.png.*frame-0.250.png.*frame-0.500.png.*frame-0.750.png.*frame-1.000.png")
if(MPML3D_SANITIZE)
  set_tests_properties(tst_overlays render_without_display PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()
