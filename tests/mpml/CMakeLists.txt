mpml3d_add_qtest(tst_language tst_language.cpp)
mpml3d_add_qtest(tst_script tst_script.cpp)
mpml3d_add_qtest(tst_conformance tst_conformance.cpp)
mpml3d_add_qtest(tst_cli tst_cli.cpp)
mpml3d_add_qtest(tst_speech tst_speech.cpp)
mpml3d_add_qtest(tst_input tst_input.cpp)
mpml3d_add_qtest(tst_pipeline tst_pipeline.cpp)
mpml3d_add_qtest(tst_plot tst_plot.cpp)
mpml3d_add_qtest(tst_reading tst_reading.cpp)
# <QtTest> is parsed once for the nine (the same flags, the same folder).
mpml3d_precompile(tst_language <QtTest>)
mpml3d_reuse_pch(tst_language tst_script tst_conformance tst_cli tst_speech tst_input tst_pipeline tst_plot tst_reading)
target_compile_definitions(tst_cli PRIVATE MPML3D_CLI="$<TARGET_FILE:mpml3d>")
add_dependencies(tst_cli mpml3d)
# tst_speech compares the voice check with espeak-ng's own selection of a voice.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ESPEAK_NG REQUIRED IMPORTED_TARGET espeak-ng)
target_link_libraries(tst_speech PRIVATE PkgConfig::ESPEAK_NG)

# An independent check of the examples against the generated schema.
file(GLOB _examples CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/examples/*.mpml3d)
find_program(XMLLINT xmllint REQUIRED)
add_test(NAME xmllint_examples
         COMMAND ${XMLLINT} --noout --schema ${PROJECT_SOURCE_DIR}/resources/schema/mpml3d.xsd ${_examples})
# Without its data (setup.sh fetches it; `./setup.sh test` requires it) the test skips, and
# CTest says so rather than count it as passed.
set_tests_properties(tst_conformance PROPERTIES SKIP_REGULAR_EXPRESSION "SKIP   : TestConformance")

# `mpml3d graph` (issue 18) as a process.
mpml3d_add_qtest(tst_cligraph tst_cligraph.cpp)
mpml3d_reuse_pch(tst_language tst_cligraph)
target_compile_definitions(tst_cligraph PRIVATE MPML3D_CLI="$<TARGET_FILE:mpml3d>")
add_dependencies(tst_cligraph mpml3d)

# The reach checks (issue 18 item 3) on constructed scripts.
mpml3d_add_qtest(tst_reach tst_reach.cpp)
mpml3d_reuse_pch(tst_language tst_reach)

# The command line's conventions (issue 23): --help of every command, man page, completion.
mpml3d_add_qtest(tst_clihelp tst_clihelp.cpp)
mpml3d_reuse_pch(tst_language tst_clihelp)
target_compile_definitions(tst_clihelp PRIVATE MPML3D_CLI="$<TARGET_FILE:mpml3d>")
add_dependencies(tst_clihelp mpml3d)
mpml3d_add_qtest(tst_datadirs tst_datadirs.cpp)
mpml3d_reuse_pch(tst_language tst_datadirs)
