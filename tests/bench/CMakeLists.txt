find_package(benchmark REQUIRED)
add_executable(bench_language bench_language.cpp)
target_link_libraries(bench_language PRIVATE mpml3d::runtime benchmark::benchmark mpml3d::warnings)
# A smoke run keeps the benchmark building and working; it asserts no timings.
add_test(NAME bench_language_smoke
         COMMAND bench_language "--benchmark_filter=bytes:100000(/real_time)?$" --benchmark_min_time=0.01)
set_tests_properties(bench_language_smoke PROPERTIES LABELS bench)

add_executable(bench_player bench_player.cpp)
target_link_libraries(bench_player PRIVATE mpml3d::runtime benchmark::benchmark mpml3d::warnings)
add_test(NAME bench_player_smoke COMMAND bench_player --benchmark_min_time=0.01)
set_tests_properties(bench_player_smoke PROPERTIES LABELS bench)

add_executable(bench_reload bench_reload.cpp)
target_link_libraries(bench_reload PRIVATE mpml3d::runtime benchmark::benchmark mpml3d::warnings)
target_compile_definitions(bench_reload PRIVATE MPML3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME bench_reload_smoke COMMAND bench_reload)
set_tests_properties(bench_reload_smoke PROPERTIES LABELS bench)

add_executable(bench_anim bench_anim.cpp)
target_link_libraries(bench_anim PRIVATE mpml3d::anim mpml3d::formats benchmark::benchmark mpml3d::warnings)
target_compile_definitions(bench_anim PRIVATE MPML3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME bench_anim_smoke COMMAND bench_anim --benchmark_min_time=0.01)
set_tests_properties(bench_anim_smoke PROPERTIES LABELS bench)

add_executable(bench_viewport bench_viewport.cpp)
target_link_libraries(bench_viewport PRIVATE mpml3d::viewport benchmark::benchmark mpml3d::warnings)
target_compile_definitions(bench_viewport PRIVATE MPML3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
find_program(XVFB_RUN xvfb-run REQUIRED)
add_test(NAME bench_viewport_smoke COMMAND ${XVFB_RUN} -a $<TARGET_FILE:bench_viewport> --benchmark_min_time=0.01)
set_tests_properties(bench_viewport_smoke PROPERTIES LABELS bench)

add_executable(bench_editor bench_editor.cpp)
target_link_libraries(bench_editor PRIVATE mpml3d::editor Qt6::Test benchmark::benchmark mpml3d::warnings)
add_test(NAME bench_editor_smoke COMMAND ${XVFB_RUN} -a $<TARGET_FILE:bench_editor> --benchmark_min_time=0.01
         --benchmark_filter=-TypingLatency)
set_tests_properties(bench_editor_smoke PROPERTIES LABELS bench)
# The adverb-space view's field of sample regions (issue 19: at most 16 ms while dragging).
add_executable(bench_adverbs bench_adverbs.cpp)
target_link_libraries(bench_adverbs PRIVATE mpml3d::editor benchmark::benchmark mpml3d::warnings)
add_test(NAME bench_adverbs_smoke COMMAND bench_adverbs --benchmark_min_time=0.01)
set_tests_properties(bench_adverbs_smoke PROPERTIES LABELS bench)
mpml3d_reuse_pch(mpml3d_viewport bench_viewport)
mpml3d_reuse_pch(mpml3d_editor bench_editor)

# The whole `mpml3d check` command as a process, beside the process start alone.
add_executable(bench_check bench_check.cpp)
target_link_libraries(bench_check PRIVATE benchmark::benchmark mpml3d::warnings)
target_compile_definitions(bench_check PRIVATE MPML3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
                           MPML3D_CLI="$<TARGET_FILE:mpml3d>")
add_dependencies(bench_check mpml3d)
add_test(NAME bench_check_smoke COMMAND bench_check --benchmark_repetitions=1)
set_tests_properties(bench_check_smoke PROPERTIES LABELS bench)

# The plot graph's live colouring per player step on a 200-task script (issue 18: <= 1 ms).
add_executable(bench_graphview bench_graphview.cpp)
target_link_libraries(bench_graphview PRIVATE mpml3d::editor Qt6::Test benchmark::benchmark mpml3d::warnings)
target_include_directories(bench_graphview PRIVATE ${PROJECT_SOURCE_DIR}/tests/editor)
mpml3d_reuse_pch(mpml3d_editor bench_graphview)
add_test(NAME bench_graphview_smoke COMMAND ${XVFB_RUN} -a $<TARGET_FILE:bench_graphview> --benchmark_min_time=0.01)
set_tests_properties(bench_graphview_smoke PROPERTIES LABELS bench)

# The timeline's rewind: a run played again from its start to a time (issue 18).
add_executable(bench_rewind bench_rewind.cpp)
target_link_libraries(bench_rewind PRIVATE mpml3d::runtime benchmark::benchmark mpml3d::warnings)
target_compile_definitions(bench_rewind PRIVATE MPML3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_test(NAME bench_rewind_smoke COMMAND bench_rewind --benchmark_min_time=0.01)
set_tests_properties(bench_rewind_smoke PROPERTIES LABELS bench)
# The transition curve plot's redraw while panning (issue 20: <= 16 ms).
add_executable(bench_curves bench_curves.cpp)
target_link_libraries(bench_curves PRIVATE mpml3d::editor benchmark::benchmark mpml3d::warnings)
mpml3d_reuse_pch(mpml3d_editor bench_curves)
add_test(NAME bench_curves_smoke COMMAND bench_curves --benchmark_min_time=0.01)
set_tests_properties(bench_curves_smoke PROPERTIES LABELS bench)
add_executable(bench_speech bench_speech.cpp)
target_link_libraries(bench_speech PRIVATE mpml3d::runtime benchmark::benchmark mpml3d::warnings)
add_test(NAME bench_speech_smoke COMMAND bench_speech)
set_tests_properties(bench_speech_smoke PROPERTIES LABELS bench)
