# fgc::model -- robot description, compliant leg kinematics and statics.
# Also hosts model/util (status values, CSV, atomic output, progress) that
# every other module links.
add_library(fgc_model
  util/status.cpp
  util/csv.cpp
  util/input_file.cpp
  util/atomic_file.cpp
  util/progress.cpp
  util/yaml_keys.cpp
  util/yaml_reader.cpp
  robot_model.cpp
  leg_kinematics.cpp
  leg_ik.cpp
  leg_statics.cpp
  robot_sag.cpp
)
add_library(fgc::model ALIAS fgc_model)
target_include_directories(fgc_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(fgc_model PUBLIC Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json
  PRIVATE fgc_warnings)
target_compile_definitions(fgc_model PUBLIC FGC_DEFAULT_DATA_DIR="${FGC_DATA_DIR}"
  FGC_DEFAULT_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts")
