# The IDE's tests: under Xvfb with Mesa (the main window holds an OpenGL viewport).
find_program(XVFB_RUN xvfb-run REQUIRED)
foreach(suite tst_editor tst_documents tst_workbench tst_adverbs tst_adverbphases tst_graphview tst_debugview tst_curves tst_help)
  add_executable(${suite} ${suite}.cpp)
  set_target_properties(${suite} PROPERTIES AUTOMOC ON)
  target_link_libraries(${suite} PRIVATE mpml3d::editor Qt6::Test mpml3d::warnings)
  mpml3d_reuse_pch(mpml3d_editor ${suite})
  target_include_directories(${suite} PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(${suite} PRIVATE MPML3D_BUILD_DIR="${CMAKE_CURRENT_BINARY_DIR}"
                             MPML3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME ${suite} COMMAND ${XVFB_RUN} -a $<TARGET_FILE:${suite}>)
  if(MPML3D_SANITIZE)
    set_tests_properties(${suite} PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
  endif()
  # No sound server and no session bus: the IDE's speech falls back to the wall clock, as
  # on a machine without audio, whether or not tst_audio's PulseAudio runs beside it, and
  # nothing waits on a D-Bus connection (a hang seen once under ASan).
  set_property(TEST ${suite} APPEND PROPERTY ENVIRONMENT
               "PULSE_SERVER=unix:/nonexistent/pulse"
               "DBUS_SESSION_BUS_ADDRESS=unix:path=/nonexistent/bus")
endforeach()
