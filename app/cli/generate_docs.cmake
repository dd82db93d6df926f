# Writes OUT/mpml3d.1 (the man page) and OUT/mpml3d.bash (the bash completion) from the
# tool's own definitions of its commands: cmake -DTOOL=... -DOUT=... -P generate_docs.cmake
foreach(_what IN ITEMS man completion)
  if(_what STREQUAL "man")
    set(_file ${OUT}/mpml3d.1)
  else()
    set(_file ${OUT}/mpml3d.bash)
  endif()
  execute_process(COMMAND ${TOOL} help --${_what} OUTPUT_FILE ${_file}.tmp
                  RESULT_VARIABLE _status ERROR_VARIABLE _error)
  if(NOT _status EQUAL 0)
    message(FATAL_ERROR "${TOOL} help --${_what} failed (${_status}): ${_error}")
  endif()
  file(RENAME ${_file}.tmp ${_file})
endforeach()
