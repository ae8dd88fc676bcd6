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
  media_io.cpp
  frame_prefetch.cpp
  edge_profile.cpp
)
fgc_library(fgc_vision vision)
# Only the shared utilities of model/ (fgc::util): vision knows nothing of robots.
# Only the OpenCV modules the code calls: core, imgproc, calib3d (PnP, calibration) and video
# (optical flow). Not videoio / imgcodecs: with FFmpeg, GDAL, HDF5, GDCM and the image codecs
# they are ~200 shared libraries that every process would load and relocate at start-up (0.25 s,
# ~50 MB). Video and image files go through vision/media_io.h to the plugin below instead.
find_package(Threads REQUIRED)
target_link_libraries(fgc_vision PUBLIC fgc::util Eigen3::Eigen opencv_core opencv_imgproc
  opencv_calib3d opencv_video apriltag::apriltag Threads::Threads PRIVATE yaml-cpp ${CMAKE_DL_LIBS}
  $<BUILD_INTERFACE:fgc_warnings>)
target_include_directories(fgc_vision PUBLIC $<BUILD_INTERFACE:${OpenCV_INCLUDE_DIRS}>)

# libfgc_media.so: vision/media_io.h on videoio + imgcodecs, loaded by vision::Media() with
# dlopen from the folder of the running executable, so it is built into bin/ next to fgc, the
# tests and the benchmarks. Built with every program that links fgc::vision.
add_library(fgc_media MODULE media_plugin.cpp)
target_include_directories(fgc_media PRIVATE ${PROJECT_SOURCE_DIR} ${FGC_BUILD_INCLUDE_DIR}
  ${OpenCV_INCLUDE_DIRS})
target_link_libraries(fgc_media PRIVATE opencv_core opencv_imgcodecs opencv_videoio fgc_warnings)
set_target_properties(fgc_media PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_RUNTIME_OUTPUT_DIRECTORY}
  CXX_VISIBILITY_PRESET hidden)
add_dependencies(fgc_vision fgc_media)
