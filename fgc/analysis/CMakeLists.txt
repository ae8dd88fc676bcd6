# fgc::analysis -- IMU attitude and track displacement analysis of experiments.
add_library(fgc_analysis
  signal.cpp
  imu_log.cpp
  track.cpp
  attitude.cpp
  displacement.cpp
  trials.cpp
  phase_attitude.cpp
)
fgc_library(fgc_analysis analysis)
# Experiment analysis needs only the shared utilities (fgc::util), not the robot model.
target_link_libraries(fgc_analysis PUBLIC fgc::util PRIVATE yaml-cpp $<BUILD_INTERFACE:fgc_warnings>)
