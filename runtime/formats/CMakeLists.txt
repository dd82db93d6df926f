# Native XML formats of characters, animations and gesture catalogs, and the import of
# other formats through assimp. Qt Core only (QXmlStreamReader); assimp stays private.
find_package(assimp REQUIRED)
add_library(mpml3d_formats STATIC
  nativeformats.cpp nativeformats.h
  animationformats.cpp
  formats_p.h
  xmlinput.cpp xmlinput_p.h
  importer.cpp importer.h bvhcheck.cpp
  readfile.cpp readfile.h
  characterloader.cpp characterloader.h
  resourcecache.cpp resourcecache.h
  catalogcheck.cpp catalogcheck.h
)
set_target_properties(mpml3d_formats PROPERTIES AUTOMOC ON)
add_library(mpml3d::formats ALIAS mpml3d_formats)
mpml3d_publish_headers(mpml3d_formats BASE ${PROJECT_SOURCE_DIR}/runtime)
target_link_libraries(mpml3d_formats PUBLIC Qt6::Core mpml3d::anim PRIVATE assimp::assimp mpml3d::warnings)
