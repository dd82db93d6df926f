mpml3d_add_qtest(tst_formats tst_formats.cpp)
# The acceptance test evaluates assimp's own node tree, independently of the importer.
find_package(assimp REQUIRED)
target_link_libraries(tst_formats PRIVATE assimp::assimp)
target_compile_definitions(tst_formats PRIVATE MPML3D_CLI="$<TARGET_FILE:mpml3d>")
add_dependencies(tst_formats mpml3d)
