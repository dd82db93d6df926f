mpml3d_add_qtest(tst_perceptions tst_perceptions.cpp)
mpml3d_add_qtest(tst_player tst_player.cpp)
mpml3d_add_qtest(tst_traces tst_traces.cpp)
