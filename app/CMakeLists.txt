# The command line tool: argument parsing only; the work is in the libraries.
add_executable(mpml3d cli/main.cpp cli/anim.cpp cli/anim.h cli/render.cpp cli/render.h
  cli/presentation.cpp cli/presentation.h cli/play.cpp cli/play.h)
target_link_libraries(mpml3d PRIVATE mpml3d::runtime mpml3d::viewport mpml3d::warnings)
