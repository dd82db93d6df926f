# The fuzzers, built by the asan preset (clang, libFuzzer, ASan + UBSan). CTest
# runs it for a bounded time, seeded from the golden cases and the examples; a crash,
# a leak, a hang (-timeout) or a sanitizer report fails the test.
if(NOT MPML3D_FUZZ)
  return()
endif()
add_executable(fuzz_script fuzz_script.cpp)
target_link_libraries(fuzz_script PRIVATE mpml3d::plot mpml3d::warnings)
target_link_options(fuzz_script PRIVATE -fsanitize=fuzzer)

set(MPML3D_FUZZ_SECONDS 55 CACHE STRING "At most this long CTest runs the script fuzzer")
set(MPML3D_FUZZ_RUNS 120000 CACHE STRING "How many inputs CTest's fuzzer run tries")
add_test(NAME fuzz_script
         COMMAND ${CMAKE_COMMAND}
           -DFUZZER=$<TARGET_FILE:fuzz_script>
           -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
           -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/fuzz-work
           -DSECONDS=${MPML3D_FUZZ_SECONDS}
           -DRUNS=${MPML3D_FUZZ_RUNS}
           -DKIND=script
           -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
set_tests_properties(fuzz_script PROPERTIES TIMEOUT 120 LABELS fuzz)

# The native formats' readers, seeded from the default character's small files.
add_executable(fuzz_formats fuzz_formats.cpp)
target_link_libraries(fuzz_formats PRIVATE mpml3d::formats mpml3d::warnings)
target_link_options(fuzz_formats PRIVATE -fsanitize=fuzzer)
add_test(NAME fuzz_formats
         COMMAND ${CMAKE_COMMAND}
           -DFUZZER=$<TARGET_FILE:fuzz_formats>
           -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
           -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/fuzz-formats-work
           -DSECONDS=${MPML3D_FUZZ_SECONDS}
           -DRUNS=${MPML3D_FUZZ_RUNS}
           -DKIND=formats
           -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
set_tests_properties(fuzz_formats PROPERTIES TIMEOUT 120 LABELS fuzz)

# The player: scripts that validate, with an input file, played for a few simulated
# seconds; seeded from the golden traces (script and input) and the examples. A run is
# slower than a parse, so CTest tries fewer inputs in the same time.
add_executable(fuzz_play fuzz_play.cpp)
target_link_libraries(fuzz_play PRIVATE mpml3d::player mpml3d::warnings)
target_link_options(fuzz_play PRIVATE -fsanitize=fuzzer)
set(MPML3D_FUZZ_PLAY_RUNS 40000 CACHE STRING "How many inputs CTest's player fuzzer run tries")
add_test(NAME fuzz_play
         COMMAND ${CMAKE_COMMAND}
           -DFUZZER=$<TARGET_FILE:fuzz_play>
           -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
           -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/fuzz-play-work
           -DSECONDS=${MPML3D_FUZZ_SECONDS}
           -DRUNS=${MPML3D_FUZZ_PLAY_RUNS}
           -DKIND=play
           -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
set_tests_properties(fuzz_play PROPERTIES TIMEOUT 120 LABELS fuzz)

# The catalog document: random edit sequences (structured and typed, undo and redo) on the
# shipped gestures file; the seeds are a few edit scripts (any bytes are one).
add_executable(fuzz_catalog fuzz_catalog.cpp)
target_link_libraries(fuzz_catalog PRIVATE mpml3d::documents mpml3d::warnings)
target_compile_definitions(fuzz_catalog PRIVATE MPML3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
target_link_options(fuzz_catalog PRIVATE -fsanitize=fuzzer)
set(MPML3D_FUZZ_CATALOG_RUNS 1000 CACHE STRING "How many inputs CTest's catalog fuzzer run tries")
add_test(NAME fuzz_catalog
         COMMAND ${CMAKE_COMMAND}
           -DFUZZER=$<TARGET_FILE:fuzz_catalog>
           -DSOURCE_DIR=${PROJECT_SOURCE_DIR}
           -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/fuzz-catalog-work
           -DSECONDS=${MPML3D_FUZZ_SECONDS}
           -DRUNS=${MPML3D_FUZZ_CATALOG_RUNS}
           -DKIND=catalog
           -P ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzzer.cmake)
set_tests_properties(fuzz_catalog PROPERTIES TIMEOUT 120 LABELS fuzz)
