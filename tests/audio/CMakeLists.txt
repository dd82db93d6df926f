mpml3d_add_qtest(tst_audio tst_audio.cpp)
target_link_libraries(tst_audio PRIVATE mpml3d::audio)
