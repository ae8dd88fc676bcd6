# Tests of the vision module (video input, AprilTag tracking, calibration, synthesis).
fgc_add_test(test_video_source SOURCES test_video_source.cpp LIBS fgc::vision)
fgc_add_test(test_apriltag SOURCES test_apriltag.cpp LIBS fgc::vision)
