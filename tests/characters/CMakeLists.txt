# The default character: the checked-in data loads, validates and is what the generator
# (resources/generator) makes.
mpml3d_add_qtest(tst_characters tst_characters.cpp)
target_link_libraries(tst_characters PRIVATE mpml3d::formats)
add_dependencies(tst_characters mpml3d-make-characters)
target_compile_definitions(tst_characters PRIVATE
  MPML3D_CHARACTER_GENERATOR="$<TARGET_FILE:mpml3d-make-characters>")
