mpml3d_add_qtest(tst_formats tst_formats.cpp formatcompare.h)

mpml3d_add_qtest(tst_import tst_import.cpp formatcompare.h)
# The acceptance test evaluates assimp's own node tree, independently of the importer.
find_package(assimp REQUIRED)
target_link_libraries(tst_import PRIVATE assimp::assimp)
target_compile_definitions(tst_import PRIVATE MPML3D_CLI="$<TARGET_FILE:mpml3d>")
add_dependencies(tst_import mpml3d)

mpml3d_add_qtest(tst_catalogcheck tst_catalogcheck.cpp)
target_compile_definitions(tst_catalogcheck PRIVATE MPML3D_CLI="$<TARGET_FILE:mpml3d>")
add_dependencies(tst_catalogcheck mpml3d)
mpml3d_add_qtest(tst_loading tst_loading.cpp formatcompare.h)
