# Tests of the fgc module (force QP, gait, compensation, online compensator, CLI).
fgc_add_test(test_box_qp SOURCES test_box_qp.cpp LIBS fgc::fgc Ceres::ceres)
