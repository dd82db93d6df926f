# The IDE's tests: under Xvfb with Mesa (the main window holds an OpenGL viewport).
find_program(XVFB_RUN xvfb-run REQUIRED)
foreach(suite tst_editor tst_documents tst_workbench)
  add_executable(${suite} ${suite}.cpp)
  set_target_properties(${suite} PROPERTIES AUTOMOC ON)
  target_link_libraries(${suite} PRIVATE mpml3d::editor Qt6::Test mpml3d::warnings)
  target_compile_definitions(${suite} PRIVATE MPML3D_BUILD_DIR="${CMAKE_CURRENT_BINARY_DIR}"
                             MPML3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME ${suite} COMMAND ${XVFB_RUN} -a $<TARGET_FILE:${suite}>)
  if(MPML3D_SANITIZE)
    set_tests_properties(${suite} PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
  endif()
endforeach()
