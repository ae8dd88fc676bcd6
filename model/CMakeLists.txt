# fgc::model -- robot description, compliant leg kinematics and statics.
# model/util/ is its own target, fgc::util (shared by every module).
add_subdirectory(util)

add_library(fgc_model
  robot_model.cpp
  leg_kinematics.cpp
  leg_ik.cpp
  leg_statics.cpp
  robot_sag.cpp
  sag_csv.cpp
)
add_library(fgc::model ALIAS fgc_model)
target_include_directories(fgc_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fgc_model PUBLIC fgc::util Eigen3::Eigen yaml-cpp
  PRIVATE fgc_warnings)
