# fgc::calib -- stiffness identification from load tests (Ceres), experiment
# files, experiment planning, and the end-to-end demo chain.
add_library(fgc_calib
  experiment.cpp
  stiffness_parameters.cpp
  bench_prediction.cpp
  sag_prediction.cpp
  identify.cpp
  report.cpp
  plan.cpp
  video_measurement.cpp
  demo.cpp
  segments.cpp
  walk_fit.cpp
  walk_report.cpp
)
fgc_library(fgc_calib calib)
target_link_libraries(fgc_calib PUBLIC fgc::model fgc::fgc fgc::analysis fgc::vision Ceres::ceres PRIVATE $<BUILD_INTERFACE:fgc_warnings>)
