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
  urdf_import.cpp
)
fgc_library(fgc_model model)
target_link_libraries(fgc_model PUBLIC fgc::util Eigen3::Eigen yaml-cpp
  PRIVATE $<BUILD_INTERFACE:fgc_warnings>)
# URDF parsing (model/urdf_import.cpp) only: no public header of fgc::model names urdfdom.
target_link_libraries(fgc_model PRIVATE urdfdom::urdfdom_model)
