mpml3d_add_qtest(tst_anim tst_anim.cpp)
mpml3d_add_qtest(tst_motion tst_motion.cpp)
mpml3d_add_qtest(tst_transitioncurves tst_transitioncurves.cpp)
