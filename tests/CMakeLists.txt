# Qt Test suites, one executable per area, run by CTest.
function(mpml3d_add_qtest name)
  add_executable(${name} ${ARGN})
  set_target_properties(${name} PROPERTIES AUTOMOC ON)
  target_link_libraries(${name} PRIVATE mpml3d::runtime Qt6::Test mpml3d::warnings)
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_FUNCTION_LIST_DIR})
  target_compile_definitions(${name} PRIVATE
    MPML3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    MPML3D_TESTDATA_DIR="${PROJECT_SOURCE_DIR}/build/testdata")
  add_test(NAME ${name} COMMAND ${name})
endfunction()

add_subdirectory(mpml)
add_subdirectory(runtime)
add_subdirectory(anim)
add_subdirectory(viewport)
add_subdirectory(editor)
add_subdirectory(documents)
add_subdirectory(formats)
add_subdirectory(characters)
add_subdirectory(fuzz)
if(MPML3D_BENCH)
  add_subdirectory(bench)
endif()
