# fgc::vision -- video input, AprilTag and markerless tracking, camera calibration, synthesis.
add_library(fgc_vision
  video_source.cpp
  camera.cpp
  pose.cpp
  apriltag_detector.cpp
  synth.cpp
  apriltag_tracker.cpp
  tag_groups.cpp
  calibration.cpp
  scale.cpp
  point_tracker.cpp
  point_overlay.cpp
  point_synth.cpp
  tag_sheet.cpp
  summary_json.cpp
  frame_prefetch.cpp
)
add_library(fgc::vision ALIAS fgc_vision)
# Only the shared utilities of model/ (fgc::util): vision knows nothing of robots.
find_package(Threads REQUIRED)
target_link_libraries(fgc_vision PUBLIC fgc::util Eigen3::Eigen ${OpenCV_LIBS} apriltag::apriltag
  Threads::Threads PRIVATE yaml-cpp fgc_warnings)
target_include_directories(fgc_vision PUBLIC ${OpenCV_INCLUDE_DIRS})
