fgc_add_test(test_util SOURCES test_util.cpp LIBS fgc::model)
fgc_add_test(test_robot_model SOURCES test_robot_model.cpp LIBS fgc::model)
fgc_add_test(test_leg_kinematics SOURCES test_leg_kinematics.cpp LIBS fgc::model Ceres::ceres)
fgc_add_test(test_leg_ik SOURCES test_leg_ik.cpp LIBS fgc::model)
