# Speech you hear: the playback's speech track on an audio device (Qt Multimedia), and the
# clock that follows the device. GUI-side: the runtime never links Qt Multimedia.
find_package(Qt6 6.4 REQUIRED COMPONENTS Multimedia)
add_library(mpml3d_audio STATIC
  clockblender.cpp clockblender.h
  audioclock.cpp audioclock.h
  speechaudio.cpp speechaudio.h
)
set_target_properties(mpml3d_audio PROPERTIES AUTOMOC ON)
add_library(mpml3d::audio ALIAS mpml3d_audio)
mpml3d_publish_headers(mpml3d_audio BASE ${PROJECT_SOURCE_DIR}/viewport)
target_link_libraries(mpml3d_audio PUBLIC mpml3d::player Qt6::Multimedia PRIVATE mpml3d::warnings)
