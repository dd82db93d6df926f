# The installed programs, away from the source and build trees (issue 23): install into a
# temporary prefix, move it, hide both trees, then mpml3d check, run and render on the
# installed examples, and the IDE's --help and --version.
find_program(BASH bash REQUIRED)
add_test(NAME install_relocated
         COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/installed.sh ${PROJECT_BINARY_DIR}
                 ${PROJECT_SOURCE_DIR})
set_tests_properties(install_relocated PROPERTIES TIMEOUT 900)
if(MPML3D_SANITIZE)
  # Mesa (render) keeps a few bytes, as in tests/viewport.
  set_tests_properties(install_relocated PROPERTIES ENVIRONMENT "ASAN_OPTIONS=detect_leaks=0")
endif()
