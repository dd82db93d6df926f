# The command line tool and the IDE: argument parsing only; the work is in the libraries.
add_library(mpml3d_app STATIC cli/presentation.cpp cli/presentation.h cli/play.cpp cli/play.h
  cli/options.cpp cli/options.h)
mpml3d_publish_headers(mpml3d_app BASE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mpml3d_app PUBLIC mpml3d::player mpml3d::viewport PRIVATE mpml3d::warnings)

add_executable(mpml3d cli/main.cpp cli/anim.cpp cli/anim.h cli/render.cpp cli/render.h)
target_link_libraries(mpml3d PRIVATE mpml3d_app mpml3d::warnings)

add_executable(mpml3d-studio studio/main.cpp)
target_compile_definitions(mpml3d-studio PRIVATE
  MPML3D_DEFAULT_EXAMPLE="${PROJECT_SOURCE_DIR}/examples/yuki-and-ken.mpml3d")
target_link_libraries(mpml3d-studio PRIVATE mpml3d_app mpml3d::editor mpml3d::warnings)
# The tools compile with the Qt headers of the libraries they link, precompiled there.
mpml3d_reuse_pch(mpml3d_viewport mpml3d_app mpml3d)
mpml3d_reuse_pch(mpml3d_editor mpml3d-studio)

# `mpml3d graph` (issue 18): GUI-free, in the tool itself.
target_sources(mpml3d PRIVATE cli/graph.cpp cli/graph.h)
