# Seeds a fresh corpus from the golden cases and the examples, then fuzzes for SECONDS.
file(REMOVE_RECURSE ${WORK_DIR})
file(MAKE_DIRECTORY ${WORK_DIR}/corpus ${WORK_DIR}/seeds ${WORK_DIR}/artifacts)
if(KIND STREQUAL "formats")
  # Each seed is the format's number (0 mesh, 1 animation, 2 model, 3 gestures) and a file.
  set(_dir ${SOURCE_DIR}/resources/characters/mannequin)
  file(GLOB _anims ${_dir}/animations/*.anim.xml)
  list(SUBLIST _anims 0 6 _anims)
  set(_i 0)
  foreach(_pair IN ITEMS "0|${_dir}/mannequin.pupils.mesh.xml" "0|${_dir}/mannequin.irises.mesh.xml"
                         "2|${_dir}/mannequin.model.xml" "3|${_dir}/gestures.xml")
    string(REPLACE "|" ";" _p "${_pair}")
    list(GET _p 0 _k)
    list(GET _p 1 _f)
    math(EXPR _i "${_i} + 1")
    file(READ ${_f} _text)
    file(WRITE ${WORK_DIR}/seeds/seed${_i}.xml "${_k}${_text}")
  endforeach()
  foreach(_f IN LISTS _anims)
    math(EXPR _i "${_i} + 1")
    file(READ ${_f} _text)
    file(WRITE ${WORK_DIR}/seeds/seed${_i}.xml "1${_text}")
  endforeach()
  set(_dict "")
  set(_maxlen 65536)
elseif(KIND STREQUAL "catalog")
  # Edit scripts (fuzz_catalog.cpp): each byte picks a gesture, a sample, a value or an edit.
  # A drag of the first sample, edits of every kind, and typing between them.
  set(_i 0)
  foreach(_codes IN ITEMS "1 1 1 16 32 1 1 1 1 48 64 1 1 1 1 1 1 80 96 1 13"
                          "2 1 1 1 2 3 1 2 5 4 1 1 1 4 5 10 11 6 2 1 3 7"
                          "3 1 2 1 9 1 64 3 2 7 8 6 1 1 2 5 10 10 11 8 7 1 3")
    string(REPLACE " " ";" _codes "${_codes}")
    string(ASCII ${_codes} _bytes)
    math(EXPR _i "${_i} + 1")
    file(WRITE ${WORK_DIR}/seeds/seed${_i}.bin "${_bytes}")
  endforeach()
  set(_dict "")
  set(_maxlen 4096)
elseif(KIND STREQUAL "play")
  # A script, then a line `%%`, then an input file (fuzz_play.cpp): the golden traces with
  # their inputs, the examples, and the inputs that once crashed the player.
  file(GLOB _traces LIST_DIRECTORIES true ${SOURCE_DIR}/tests/runtime/traces/*)
  file(GLOB _examples ${SOURCE_DIR}/examples/*.mpml3d)
  file(GLOB _regressions ${SOURCE_DIR}/tests/fuzz/regressions/play-*)
  set(_i 0)
  foreach(_dir IN LISTS _traces)
    if(NOT EXISTS ${_dir}/script.mpml3d)
      continue()
    endif()
    math(EXPR _i "${_i} + 1")
    file(READ ${_dir}/script.mpml3d _text)
    if(EXISTS ${_dir}/input.txt)
      file(READ ${_dir}/input.txt _input)
      string(APPEND _text "\n%%\n${_input}")
    endif()
    file(WRITE ${WORK_DIR}/seeds/seed${_i}.mpml3d "${_text}")
  endforeach()
  foreach(_f IN LISTS _examples _regressions)
    math(EXPR _i "${_i} + 1")
    file(COPY_FILE ${_f} ${WORK_DIR}/seeds/seed${_i}.mpml3d)
  endforeach()
  set(_dict -dict=${SOURCE_DIR}/tests/fuzz/mpml3d.dict)
  set(_maxlen 16384)
else()
  file(GLOB _cases ${SOURCE_DIR}/tests/mpml/cases/*/script.mpml3d)
  file(GLOB _examples ${SOURCE_DIR}/examples/*.mpml3d)
  # Inputs that once crashed; they stay in the seeds.
  file(GLOB _regressions LIST_DIRECTORIES false ${SOURCE_DIR}/tests/fuzz/regressions/*)
  set(_i 0)
  foreach(_f IN LISTS _cases _examples _regressions)
    math(EXPR _i "${_i} + 1")
    file(COPY_FILE ${_f} ${WORK_DIR}/seeds/seed${_i}.mpml3d)
  endforeach()
  set(_dict -dict=${SOURCE_DIR}/tests/fuzz/mpml3d.dict)
  set(_maxlen 16384)
endif()
execute_process(
  # A fixed seed and a run count make the run repeatable: CI explores the same inputs
  # as a developer's machine; the time limit only caps a slow machine.
  COMMAND ${FUZZER} -seed=1 -runs=${RUNS} -max_total_time=${SECONDS} -timeout=10
          -rss_limit_mb=2048 -max_len=${_maxlen}
          ${_dict} -artifact_prefix=${WORK_DIR}/artifacts/
          -print_final_stats=1 ${WORK_DIR}/corpus ${WORK_DIR}/seeds
  RESULT_VARIABLE _rc)
if(NOT _rc EQUAL 0)
  message(FATAL_ERROR "the fuzzer found a problem (exit ${_rc}); the input is in ${WORK_DIR}/artifacts")
endif()
