# The documents that own their files and the workspace, tested without a display
# (QTEST_GUILESS_MAIN: a QCoreApplication, no platform plugin).
add_executable(tst_workspace tst_workspace.cpp)
set_target_properties(tst_workspace PROPERTIES AUTOMOC ON)
target_link_libraries(tst_workspace PRIVATE mpml3d::workspace Qt6::Test mpml3d::warnings)
target_include_directories(tst_workspace PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(tst_workspace PRIVATE MPML3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME tst_workspace COMMAND tst_workspace)

# A catalog's animation files saved, recovered and followed with its gestures file.
add_executable(tst_catalogfiles tst_catalogfiles.cpp)
set_target_properties(tst_catalogfiles PROPERTIES AUTOMOC ON)
target_link_libraries(tst_catalogfiles PRIVATE mpml3d::workspace Qt6::Test mpml3d::warnings)
target_include_directories(tst_catalogfiles PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(tst_catalogfiles PRIVATE MPML3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME tst_catalogfiles COMMAND tst_catalogfiles)

# Breakpoints and their sidecar file, pausing at the event, Fire now, seeking (issue 18).
add_executable(tst_debugger tst_debugger.cpp)
set_target_properties(tst_debugger PROPERTIES AUTOMOC ON)
target_link_libraries(tst_debugger PRIVATE mpml3d::workspace Qt6::Test mpml3d::warnings)
target_include_directories(tst_debugger PRIVATE ${PROJECT_SOURCE_DIR}/tests)
target_compile_definitions(tst_debugger PRIVATE MPML3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME tst_debugger COMMAND tst_debugger)
