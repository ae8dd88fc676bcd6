# The single command-line tool `fgc`. Each cmd_*.cpp registers the subcommands
# of one module; main.cpp only dispatches.
add_executable(fgc
  main.cpp
  cli_common.cpp
  cmd_model.cpp
  cmd_fgc.cpp
  cmd_vision.cpp
  cmd_points.cpp
  cmd_analysis.cpp
  cmd_calib.cpp
  cmd_demo.cpp
  cmd_tags.cpp
  cmd_segments.cpp
  cmd_walk.cpp
)
target_link_libraries(fgc PRIVATE fgc::model fgc::fgc fgc::analysis fgc::vision fgc::calib
  CLI11::CLI11 nlohmann_json::nlohmann_json fgc_warnings)
# No paths compiled in: fgc finds share/fgc relative to itself (cli::DataDir()).
