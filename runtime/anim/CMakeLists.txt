# The gesture animation engine: GLM and the standard library only, so it can be measured
# and reused on its own.
find_package(glm REQUIRED)
add_library(mpml3d_anim STATIC
  quat.h
  skeleton.cpp skeleton.h
  clip.cpp clip.h
  model.cpp model.h
  catalog.cpp catalog.h
  verb.cpp verb.h
  shepard.cpp shepard.h
  transition.cpp transition.h
  transitionsamples.cpp transitionsamples.h
  transitionmetrics.cpp transitionmetrics.h
  character.cpp character.h
  channel.cpp channel.h
  inspect.cpp inspect.h
  gaze.cpp gaze.h
  face.cpp face.h
  limits.cpp limits.h
)
add_library(mpml3d::anim ALIAS mpml3d_anim)
mpml3d_publish_headers(mpml3d_anim BASE ${PROJECT_SOURCE_DIR}/runtime)
target_link_libraries(mpml3d_anim PUBLIC glm::glm PRIVATE mpml3d::warnings)
# Position independent like the Qt-based modules above it (Qt makes theirs so), since the
# tool's command modules (app/) link it into shared objects.
set_target_properties(mpml3d_anim PROPERTIES POSITION_INDEPENDENT_CODE ON)
# The engine's per-frame work (sampling, blending, forward kinematics) is short loops over
# quaternions and 4x4 products that -O2 leaves as calls; optimized builds inline them. No
# floating-point option changes, so results are the same bit for bit.
target_compile_options(mpml3d_anim PRIVATE $<$<CONFIG:Release,RelWithDebInfo>:-O3>)
