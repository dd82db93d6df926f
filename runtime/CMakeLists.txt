add_subdirectory(anim)
add_subdirectory(formats)

# The runtime: GUI-free. It links Qt Core only (QXmlStreamReader lives there in Qt 6);
# Widgets and OpenGL are never available to it.
add_library(mpml3d_runtime STATIC
  mpml/diagnostic.cpp mpml/diagnostic.h
  mpml/document.cpp mpml/document.h mpml/largeblocks.cpp mpml/largeblocks.h
  mpml/parser.cpp mpml/parser.h mpml/xmltext.cpp mpml/xmltext_p.h mpml/xmltokens.cpp mpml/xmltokens_p.h mpml/worker_p.h
  mpml/registry.cpp mpml/registry.h mpml/registrydata.cpp mpml/behaviour.h
  mpml/reference.cpp mpml/reference.h
  mpml/resources.cpp mpml/resources.h
  mpml/schema.cpp mpml/schema.h
  mpml/script.cpp mpml/script.h mpml/scriptparser_p.h
  mpml/sourcemap.cpp mpml/sourcemap.h
  mpml/suggest.cpp mpml/suggest.h
  mpml/validator.cpp mpml/validator.h
  mpml/checker.h mpml/checkreferences.cpp mpml/startcycles.cpp mpml/checkplot.cpp
  speech/synthesizer.cpp speech/synthesizer.h speech/visemes.cpp speech/visemes.h
  player/inputscript.cpp player/inputscript.h
  entities/statevalue.cpp entities/statevalue.h entities/statestore.cpp entities/statestore.h
  plot/perceptions.cpp plot/perceptions.h plot/plot.cpp plot/plot.h
  player/trace.cpp player/trace.h player/player.cpp player/player.h
  player/player_p.h player/playeractions.cpp player/playergestures.cpp player/playerview.cpp
  player/playback.cpp player/playback.h
)
set_target_properties(mpml3d_runtime PROPERTIES AUTOMOC ON)
add_library(mpml3d::runtime ALIAS mpml3d_runtime)
target_include_directories(mpml3d_runtime PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
find_package(PkgConfig REQUIRED)
pkg_check_modules(ESPEAK_NG REQUIRED IMPORTED_TARGET espeak-ng)
target_link_libraries(mpml3d_runtime PUBLIC Qt6::Core mpml3d::anim mpml3d::formats PRIVATE mpml3d::warnings PkgConfig::ESPEAK_NG)
set_source_files_properties(mpml/resources.cpp PROPERTIES COMPILE_DEFINITIONS
  "MPML3D_SOURCE_RESOURCES=\"${PROJECT_SOURCE_DIR}/resources\"")

# Guard: the runtime must never see Widgets or OpenGL.
get_target_property(_runtime_libs mpml3d_runtime LINK_LIBRARIES)
foreach(_lib IN LISTS _runtime_libs)
  if(_lib MATCHES "Widgets|OpenGL|Gui")
    message(FATAL_ERROR "mpml3d::runtime must not link ${_lib}")
  endif()
endforeach()
