# mpml3d-make-characters: generates resources/characters/mannequin (model, meshes,
# gestures, animations) from code. Regenerate with
#   cmake --build <build> --target mpml3d-make-characters && <build>/resources/generator/mpml3d-make-characters
# Qt Gui is only used for the --preview PNGs.
find_package(Qt6 REQUIRED COMPONENTS Core Gui)
add_executable(mpml3d-make-characters
  main.cpp
  rig.cpp rig.h
  posing.cpp posing.h
  meshbuilder.cpp meshbuilder.h
  body.cpp body.h
  face.cpp face.h
  gestures.cpp gestures.h
  preview.cpp preview.h
)
target_link_libraries(mpml3d-make-characters PRIVATE mpml3d::anim mpml3d::formats Qt6::Core Qt6::Gui mpml3d::warnings)
target_compile_definitions(mpml3d-make-characters PRIVATE
  MPML3D_CHARACTERS_DIR="${PROJECT_SOURCE_DIR}/resources/characters")
