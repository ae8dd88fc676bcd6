# fgc::util -- status values, strict CSV, input-file checks, atomic output files, progress and YAML
# reading: the utilities every module shares. Its own target so that vision/ and the
# experiment analysis (fgc/analysis/) link only these, not the robot model. It depends on nothing
# of the project; outside the standard library only on Eigen (units.h), yaml-cpp (yaml_reader.h)
# and nlohmann_json.
add_library(fgc_util
  status.cpp
  csv.cpp
  input_file.cpp
  atomic_file.cpp
  progress.cpp
  yaml_keys.cpp
  yaml_reader.cpp
  options_check.cpp
  version.cpp
  provenance.cpp
  runtime_paths.cpp
  sha256.cpp
  heap_tuning.cpp
)
fgc_library(fgc_util util)
target_include_directories(fgc_util PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>
  $<BUILD_INTERFACE:${FGC_BUILD_INCLUDE_DIR}> $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>
  PRIVATE ${FGC_GENERATED_DIR})
add_dependencies(fgc_util fgc_revision)
set_source_files_properties(version.cpp PROPERTIES
  COMPILE_DEFINITIONS FGC_VERSION="${PROJECT_VERSION}")
target_link_libraries(fgc_util PUBLIC Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json
  PRIVATE ${CMAKE_DL_LIBS} $<BUILD_INTERFACE:fgc_warnings>)
