# fgc::calib -- stiffness identification from load tests (Ceres).
add_library(fgc_calib placeholder.cpp)
add_library(fgc::calib ALIAS fgc_calib)
target_link_libraries(fgc_calib PUBLIC fgc::model fgc::fgc fgc::vision Ceres::ceres PRIVATE fgc_warnings)
