mpml3d_add_qtest(tst_graph tst_graph.cpp)
