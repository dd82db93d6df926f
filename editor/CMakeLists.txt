# The authoring views and the IDE's main window: Qt Widgets and QScintilla over the runtime
# and the viewport. documents/: the GUI-free documents they are views of.
add_subdirectory(documents)
add_subdirectory(workspace)

find_package(Qt6 6.4 REQUIRED COMPONENTS Widgets Svg)
find_path(QSCINTILLA_INCLUDE_DIR Qsci/qsciscintilla.h
          PATHS /usr/include/x86_64-linux-gnu/qt6 /usr/include/qt6 REQUIRED)
find_library(QSCINTILLA_LIBRARY NAMES qscintilla2_qt6 REQUIRED)

add_library(mpml3d_editor STATIC
  scripteditor.cpp scripteditor.h
  problemspane.cpp problemspane.h
  eventlog.cpp eventlog.h
  mainwindow.cpp mainwindow.h mainwindowplay.cpp
  stateinspector.cpp stateinspector.h
  inputpanel.cpp inputpanel.h
  gesturetrigger.cpp gesturetrigger.h
  findbar.cpp findbar.h
  # The adverb-space view (issue 19).
  adverbs/adverbspace.cpp adverbs/adverbspace.h
  adverbs/adverbplot.cpp adverbs/adverbplot.h
  adverbs/weightbars.cpp adverbs/weightbars.h
  adverbs/catalogpane.cpp adverbs/catalogpane.h adverbs/catalogpanelive.cpp
  adverbs/bindings.cpp adverbs/bindings.h
  adverbs/phasetimeline.cpp adverbs/phasetimeline.h
  adverbs/gesturepreview.cpp adverbs/gesturepreview.h
  # The plot graph view (issue 18): layout by Graphviz dot, the scene, the live states.
  graph/graphstyle.cpp graph/graphstyle.h
  graph/graphlayout.cpp graph/graphlayout.h
  graph/graphscene.cpp graph/graphscene.h
  graph/livestate.cpp graph/livestate.h
  graph/graphview.cpp graph/graphview.h
  graph/graphdebug.cpp
  graph/breakpointgutter.cpp graph/breakpointgutter.h
  graph/timeline.cpp graph/timeline.h
  graph/sourcelink.cpp graph/sourcelink.h
  # The transition curve plots (issue 20).
  curves/curveplot.cpp curves/curveplot.h
  curves/curvesview.cpp curves/curvesview.h
  curves/transitioncapture.cpp curves/transitioncapture.h
  curves/posedscene.cpp curves/posedscene.h
  # Help inside the IDE (issue 23): the reference dock, templates, examples, About.
  help/helpdock.cpp help/helpdock.h help/helptopic.cpp help/helptopic.h
  help/helpcontroller.cpp help/helpcontroller.h help/templates.cpp help/templates.h
)
set_target_properties(mpml3d_editor PROPERTIES AUTOMOC ON)
mpml3d_precompile(mpml3d_editor <QtWidgets> <Qsci/qsciscintilla.h>)
add_library(mpml3d::editor ALIAS mpml3d_editor)
mpml3d_publish_headers(mpml3d_editor BASE ${PROJECT_SOURCE_DIR})
target_include_directories(mpml3d_editor SYSTEM PUBLIC ${QSCINTILLA_INCLUDE_DIR})
target_compile_definitions(mpml3d_editor PUBLIC QSCINTILLA_DLL)
# Only the main window's source: the precompiled headers that the tools and tests reuse are
# made without it.
# (It no longer needs the source tree: the shipped data is found by DataDirs.)
target_link_libraries(mpml3d_editor PUBLIC mpml3d::workspace mpml3d::player mpml3d::viewport Qt6::Widgets
                      Qt6::Svg
                      ${QSCINTILLA_LIBRARY} PRIVATE mpml3d::warnings)
