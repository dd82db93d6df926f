# The documents the IDE edits, GUI-free: Qt Core and Gui (QUndoStack lives in Gui), never
# Widgets. Views (the script editor, the adverb-space editor) mirror them.
find_package(Qt6 6.4 REQUIRED COMPONENTS Core Gui)
add_library(mpml3d_documents STATIC
  textdocument.cpp textdocument.h
  xmlspans.cpp xmlspans.h
  catalogdocument.cpp catalogdocument.h
  catalogcommands.cpp catalogcommands.h
  catalogfiles.cpp catalogdocument_p.h
  document.cpp document.h
  scriptdocument.cpp scriptdocument.h
  recovery.cpp recovery.h
  livevalidator.cpp livevalidator.h
  languageservice.cpp languageservice.h
)
set_target_properties(mpml3d_documents PROPERTIES AUTOMOC ON)
add_library(mpml3d::documents ALIAS mpml3d_documents)
mpml3d_publish_headers(mpml3d_documents BASE ${PROJECT_SOURCE_DIR}/editor)
# The script document checks with the language module (the validator, the registry);
# the language service reads an utterance's words (speech).
target_link_libraries(mpml3d_documents PUBLIC Qt6::Core Qt6::Gui mpml3d::formats mpml3d::plot
                      PRIVATE mpml3d::speech mpml3d::warnings)

# Guard: the documents must never see Widgets or OpenGL.
get_target_property(_documents_libs mpml3d_documents LINK_LIBRARIES)
foreach(_lib IN LISTS _documents_libs)
  if(_lib MATCHES "Widgets|OpenGL")
    message(FATAL_ERROR "mpml3d::documents must not link ${_lib}")
  endif()
endforeach()
