# The runtime: GUI-free modules that link Qt Core at most (QXmlStreamReader lives there in
# Qt 6); Widgets, OpenGL and Gui are never available to them. From the bottom up:
#   anim      the animation engine (GLM only)
#   formats   the file formats, characters (anim)
#   speech    espeak-ng: utterances, words, phonemes, visemes
#   language  the MPML3D dialect: registry, parser, documents (formats)
#   plot      the validator and the plot model it resolves, entity states, perceptions
#             (language, speech)
#   player    the reactive player, its trace and playback (plot, speech, formats)
# Each publishes its headers under <build>/include/TARGET (mpml3d_publish_headers).
add_subdirectory(anim)
add_subdirectory(formats)

find_package(PkgConfig REQUIRED)
pkg_check_modules(ESPEAK_NG REQUIRED IMPORTED_TARGET espeak-ng)

set(_runtime ${CMAKE_CURRENT_SOURCE_DIR})

add_library(mpml3d_speech STATIC
  speech/synthesizer.cpp speech/synthesizer.h speech/visemes.cpp speech/visemes.h
  speech/words.cpp speech/words.h speech/wav.cpp speech/wav.h
)
add_library(mpml3d::speech ALIAS mpml3d_speech)
mpml3d_publish_headers(mpml3d_speech BASE ${_runtime})
target_link_libraries(mpml3d_speech PUBLIC Qt6::Core PRIVATE mpml3d::warnings PkgConfig::ESPEAK_NG)

add_library(mpml3d_language STATIC
  mpml/diagnostic.cpp mpml/diagnostic.h
  mpml/document.cpp mpml/document.h mpml/largeblocks.cpp mpml/largeblocks.h
  mpml/parser.cpp mpml/parser.h mpml/xmltext.cpp mpml/xmltext_p.h mpml/xmltokens.cpp mpml/xmltokens_p.h
  mpml/xmlplain.cpp mpml/xmlplain_p.h
  mpml/registry.cpp mpml/registry.h mpml/registrydata.cpp mpml/behaviour.h
  mpml/reference.cpp mpml/reference.h
  mpml/resources.cpp mpml/resources.h mpml/datadirs.cpp mpml/datadirs.h
  mpml/schema.cpp mpml/schema.h
  mpml/script.cpp mpml/script.h mpml/scriptparser_p.h
  mpml/sourcemap.cpp mpml/sourcemap.h
  mpml/suggest.cpp mpml/suggest.h
  mpml/catalogdiagnostics.cpp mpml/catalogdiagnostics.h
)
add_library(mpml3d::language ALIAS mpml3d_language)
mpml3d_publish_headers(mpml3d_language BASE ${_runtime})
target_link_libraries(mpml3d_language PUBLIC Qt6::Core mpml3d::formats PRIVATE mpml3d::warnings)
# Where the shipped data lies (datadirs.h): installed, relative to the executables
# (GNUInstallDirs); from a build tree, in the source tree.
include(GNUInstallDirs)
set(MPML3D_INSTALL_DATADIR ${CMAKE_INSTALL_DATADIR}/mpml3d-studio CACHE INTERNAL "")
file(RELATIVE_PATH _data_from_bin ${CMAKE_INSTALL_PREFIX}/${CMAKE_INSTALL_BINDIR}
     ${CMAKE_INSTALL_PREFIX}/${MPML3D_INSTALL_DATADIR})
set_source_files_properties(mpml/datadirs.cpp PROPERTIES COMPILE_DEFINITIONS
  "MPML3D_SOURCE_DIR=\"${PROJECT_SOURCE_DIR}\";MPML3D_BUILD_DIR=\"${PROJECT_BINARY_DIR}\";MPML3D_DATA_FROM_BIN=\"${_data_from_bin}\"")

# The validator is the plot's builder: it resolves every name once and records what it
# resolved (checkplot.cpp), so it lives beside the plot model it fills.
add_library(mpml3d_plot STATIC
  plot/plot.cpp plot/plot.h plot/graph.cpp plot/graph.h plot/graphformat.cpp
  mpml/validator.cpp mpml/validator.h
  mpml/checker.h mpml/checkreferences.cpp mpml/startcycles.cpp mpml/checkplot.cpp
  mpml/checkreach.cpp
  entities/statevalue.cpp entities/statevalue.h entities/statestore.cpp entities/statestore.h
  plot/perceptions.cpp plot/perceptions.h
)
add_library(mpml3d::plot ALIAS mpml3d_plot)
mpml3d_publish_headers(mpml3d_plot BASE ${_runtime} PRIVATE mpml/checker.h)
target_link_libraries(mpml3d_plot PUBLIC mpml3d::language mpml3d::anim mpml3d::formats
                      PRIVATE mpml3d::warnings mpml3d::speech)

add_library(mpml3d_player STATIC
  player/inputscript.cpp player/inputscript.h
  player/trace.cpp player/trace.h player/player.cpp player/player.h
  player/player_p.h player/playeractions.cpp player/playergestures.cpp player/playerview.cpp
  player/playback.cpp player/playback.h
  player/events.h player/playersnapshot.cpp player/clock.cpp player/clock.h
  player/speechtrack.cpp player/speechtrack.h
)
set_target_properties(mpml3d_player PROPERTIES AUTOMOC ON)
add_library(mpml3d::player ALIAS mpml3d_player)
mpml3d_publish_headers(mpml3d_player BASE ${_runtime})
target_link_libraries(mpml3d_player PUBLIC mpml3d::plot mpml3d::speech mpml3d::formats mpml3d::anim
                      PRIVATE mpml3d::warnings)

# All of the runtime, for the tools and tests that use most of it.
add_library(mpml3d_runtime INTERFACE)
add_library(mpml3d::runtime ALIAS mpml3d_runtime)
target_link_libraries(mpml3d_runtime INTERFACE mpml3d::player)

# Guard: the runtime must never see Widgets, OpenGL or Gui.
foreach(_module IN ITEMS mpml3d_anim mpml3d_formats mpml3d_speech mpml3d_language mpml3d_plot
                         mpml3d_player)
  get_target_property(_libs ${_module} LINK_LIBRARIES)
  foreach(_lib IN LISTS _libs)
    if(_lib MATCHES "Widgets|OpenGL|Gui")
      message(FATAL_ERROR "${_module} must not link ${_lib}")
    endif()
  endforeach()
endforeach()
