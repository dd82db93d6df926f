# The renderer: OpenGL 3.3 core through Qt (Gui, OpenGL). It draws what the runtime
# computed and nothing else.
find_package(Qt6 6.4 REQUIRED COMPONENTS Gui OpenGL Widgets OpenGLWidgets)
add_library(mpml3d_viewport STATIC
  scenerenderer.cpp scenerenderer.h
  playerscene.cpp playerscene.h
  orbitcamera.cpp orbitcamera.h
  viewportwidget.cpp viewportwidget.h
  overlays.cpp overlays.h
  selection.h
  playerwindow.cpp playerwindow.h
  headless.cpp headless.h
)
set_target_properties(mpml3d_viewport PROPERTIES AUTOMOC ON)
mpml3d_precompile(mpml3d_viewport <QtWidgets> <QtOpenGL> <QtOpenGLWidgets>)
qt_add_resources(mpml3d_viewport shaders
  PREFIX /shaders
  BASE ${PROJECT_SOURCE_DIR}/resources/shaders
  FILES
    ${PROJECT_SOURCE_DIR}/resources/shaders/character.vert
    ${PROJECT_SOURCE_DIR}/resources/shaders/character.frag
    ${PROJECT_SOURCE_DIR}/resources/shaders/floor.vert
    ${PROJECT_SOURCE_DIR}/resources/shaders/floor.frag)
add_library(mpml3d::viewport ALIAS mpml3d_viewport)
mpml3d_publish_headers(mpml3d_viewport BASE ${PROJECT_SOURCE_DIR})
target_link_libraries(mpml3d_viewport PUBLIC mpml3d::player mpml3d::audio Qt6::Gui Qt6::OpenGL Qt6::Widgets Qt6::OpenGLWidgets
                      PRIVATE mpml3d::warnings)
