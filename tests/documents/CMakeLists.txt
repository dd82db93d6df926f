# The GUI-free documents, tested without a display (QTEST_GUILESS_MAIN). They link the
# documents library only, not the runtime.
foreach(suite tst_textdocument tst_catalogdocument)
  add_executable(${suite} ${suite}.cpp)
  set_target_properties(${suite} PROPERTIES AUTOMOC ON)
  target_link_libraries(${suite} PRIVATE mpml3d::documents Qt6::Test mpml3d::warnings)
  target_compile_definitions(${suite} PRIVATE MPML3D_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME ${suite} COMMAND ${suite})
endforeach()
