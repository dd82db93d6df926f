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

# The Debian package: cpack -G DEB, its control fields and files (needs dpkg-dev and
# desktop-file-utils, installed by setup.sh).
find_program(DPKG_SHLIBDEPS dpkg-shlibdeps)
find_program(DESKTOP_FILE_VALIDATE desktop-file-validate)
if(DPKG_SHLIBDEPS AND DESKTOP_FILE_VALIDATE)
  add_test(NAME deb_package
           COMMAND ${BASH} ${CMAKE_CURRENT_SOURCE_DIR}/deb.sh ${PROJECT_BINARY_DIR} ${PROJECT_VERSION})
  set_tests_properties(deb_package PROPERTIES TIMEOUT 900 RUN_SERIAL ON)
else()
  message(STATUS "dpkg-shlibdeps or desktop-file-validate missing: no deb_package test (./setup.sh deps)")
endif()
