# The workspace: the open documents, the selection, the player and its playback, the
# resources. GUI-free (Qt Core and Gui, never Widgets): the views listen to it.
add_library(mpml3d_workspace STATIC
  workspace.cpp workspace.h
  breakpoints.cpp breakpoints.h
  debugger.cpp debugger.h
)
set_target_properties(mpml3d_workspace PROPERTIES AUTOMOC ON)
add_library(mpml3d::workspace ALIAS mpml3d_workspace)
mpml3d_publish_headers(mpml3d_workspace BASE ${PROJECT_SOURCE_DIR}/editor)
target_link_libraries(mpml3d_workspace PUBLIC mpml3d::documents mpml3d::player
                      PRIVATE mpml3d::warnings)

# Guard: the workspace must never see Widgets or OpenGL.
get_target_property(_workspace_libs mpml3d_workspace LINK_LIBRARIES)
foreach(_lib IN LISTS _workspace_libs)
  if(_lib MATCHES "Widgets|OpenGL")
    message(FATAL_ERROR "mpml3d::workspace must not link ${_lib}")
  endif()
endforeach()
