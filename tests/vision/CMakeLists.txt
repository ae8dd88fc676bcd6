# Tests of the vision module (video input, AprilTag tracking, calibration, synthesis). Tests that
# make or check their video and image files with OpenCV link videoio / imgcodecs themselves.
fgc_add_test(test_video_source SOURCES test_video_source.cpp LIBS fgc::vision opencv_imgcodecs opencv_videoio)
fgc_add_test(test_apriltag SOURCES test_apriltag.cpp LIBS fgc::vision)
fgc_add_test(test_edge_profile SOURCES test_edge_profile.cpp LIBS fgc::vision)
fgc_add_test(test_tag_groups SOURCES test_tag_groups.cpp LIBS fgc::vision)
fgc_add_test(test_synth SOURCES test_synth.cpp LIBS fgc::vision)
fgc_add_test(test_synth_render SOURCES test_synth_render.cpp LIBS fgc::vision)
fgc_add_test(test_calibration SOURCES test_calibration.cpp LIBS fgc::vision opencv_imgcodecs opencv_videoio)
fgc_add_test(test_camera_formats SOURCES test_camera_formats.cpp LIBS fgc::vision)
fgc_add_test(test_vision_cli SOURCES test_vision_cli.cpp LIBS fgc::vision)
fgc_add_benchmark(bench_vision SOURCES bench_vision.cpp LIBS fgc::vision)
fgc_add_benchmark(bench_synth SOURCES bench_synth.cpp LIBS fgc::vision)
# Markerless point tracker (vision/point_tracker.h, `fgc track-points`).
fgc_add_test(test_point_tracker SOURCES test_point_tracker.cpp LIBS fgc::vision)
fgc_add_test(test_point_tracker_cli SOURCES test_point_tracker_cli.cpp LIBS fgc::vision opencv_imgcodecs opencv_videoio)
fgc_add_test(test_point_tracker_real SOURCES test_point_tracker_real.cpp LIBS fgc::vision)
fgc_add_benchmark(bench_point_tracker SOURCES bench_point_tracker.cpp LIBS fgc::vision)
# Printable tag sheets (vision/tag_sheet.h, `fgc tag-sheet`).
find_package(ZLIB REQUIRED)
fgc_add_test(test_tag_sheet SOURCES test_tag_sheet.cpp LIBS fgc::vision opencv_imgcodecs opencv_videoio ZLIB::ZLIB)
fgc_add_test(test_vision_geometry SOURCES test_geometry.cpp LIBS fgc::vision)
fgc_add_benchmark(bench_pipeline SOURCES bench_pipeline.cpp LIBS fgc::vision)
