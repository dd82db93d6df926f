mpml3d_add_qtest(tst_anim tst_anim.cpp)
