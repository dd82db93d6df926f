# The command line tool and the IDE: argument parsing only; the work is in the libraries.
include(GNUInstallDirs)

# What every command of the tool shares: GUI-free.
add_library(mpml3d_cli STATIC cli/presentation.cpp cli/presentation.h cli/options.cpp cli/options.h
            cli/soundtrack.cpp cli/soundtrack.h)
mpml3d_publish_headers(mpml3d_cli BASE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mpml3d_cli PUBLIC mpml3d::player PRIVATE mpml3d::warnings)

# The player window, for `mpml3d play` and `mpml3d-studio --play`.
add_library(mpml3d_app STATIC cli/play.cpp cli/play.h)
mpml3d_publish_headers(mpml3d_app BASE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(mpml3d_app PUBLIC mpml3d_cli mpml3d::viewport PRIVATE mpml3d::warnings)

# The commands that need libraries the others do not are modules that the tool loads when
# one of them runs (cli/modules.h): render and play (Qt Gui, Widgets and OpenGL), import
# (assimp). So `mpml3d check` starts without loading those libraries and what they need.
# A module lies beside the tool in the build tree and in MODULE_DIR once installed; it
# exports its commands only (the libraries it links stay inside it).
set(MPML3D_MODULE_DIR ${CMAKE_INSTALL_LIBDIR}/mpml3d)
function(mpml3d_add_command_module target name)
  add_library(${target} MODULE ${ARGN})
  set_target_properties(${target} PROPERTIES PREFIX "" OUTPUT_NAME ${name}
                        CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
  target_compile_definitions(${target} PRIVATE MPML3D_VERSION="${PROJECT_VERSION}")
  target_link_options(${target} PRIVATE -Wl,--exclude-libs,ALL -Wl,--as-needed)
  install(TARGETS ${target} LIBRARY DESTINATION ${MPML3D_MODULE_DIR})
endfunction()
mpml3d_add_command_module(mpml3d_gui mpml3d-gui cli/guimodule.cpp cli/render.cpp cli/render.h)
target_link_libraries(mpml3d_gui PRIVATE mpml3d_app mpml3d::warnings)
mpml3d_add_command_module(mpml3d_import mpml3d-import cli/importmodule.cpp)
target_link_libraries(mpml3d_import PRIVATE mpml3d_cli mpml3d::warnings)

add_executable(mpml3d cli/main.cpp cli/anim.cpp cli/anim.h cli/modules.cpp cli/modules.h)
file(RELATIVE_PATH _modules_from_bin ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}
     ${CMAKE_INSTALL_PREFIX}/${MPML3D_MODULE_DIR})
target_compile_definitions(mpml3d PRIVATE MPML3D_VERSION="${PROJECT_VERSION}"
  MPML3D_MODULE_DIR_FROM_BIN="${_modules_from_bin}"
  MPML3D_GUI_MODULE="$<TARGET_FILE_NAME:mpml3d_gui>"
  MPML3D_IMPORT_MODULE="$<TARGET_FILE_NAME:mpml3d_import>")
target_link_libraries(mpml3d PRIVATE mpml3d_cli mpml3d::warnings)
# Only the libraries the tool itself calls are loaded at its start.
target_link_options(mpml3d PRIVATE -Wl,--as-needed)
# Building the tool builds the commands it loads.
add_dependencies(mpml3d mpml3d_gui mpml3d_import)

add_executable(mpml3d-studio studio/main.cpp)
target_compile_definitions(mpml3d-studio PRIVATE
  MPML3D_DEFAULT_EXAMPLE="${PROJECT_SOURCE_DIR}/examples/yuki-and-ken.mpml3d")
target_link_libraries(mpml3d-studio PRIVATE mpml3d_app mpml3d::editor mpml3d::warnings)
install(TARGETS mpml3d mpml3d-studio RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
# The shipped characters, where ResourceLocator looks for them beside an installed tool.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/resources/characters
        DESTINATION ${CMAKE_INSTALL_DATADIR}/mpml3d/resources)
# The tools compile with the Qt headers of the libraries they link, precompiled there (not
# the modules: they compile with hidden visibility, which a precompiled header must share).
mpml3d_reuse_pch(mpml3d_viewport mpml3d_app)
mpml3d_reuse_pch(mpml3d_editor mpml3d-studio)

# `mpml3d graph` (issue 18): GUI-free, in the tool itself.
target_sources(mpml3d PRIVATE cli/graph.cpp cli/graph.h)
