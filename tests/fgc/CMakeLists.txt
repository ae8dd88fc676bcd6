# Tests of the fgc module (force QP, gait, compensation, online compensator, CLI).
fgc_add_test(test_box_qp SOURCES test_box_qp.cpp LIBS fgc::fgc Ceres::ceres)
fgc_add_test(test_force_distribution SOURCES test_force_distribution.cpp LIBS fgc::fgc)
fgc_add_test(test_gait SOURCES test_gait.cpp LIBS fgc::fgc)
fgc_add_test(test_compensation SOURCES test_compensation.cpp LIBS fgc::fgc)
fgc_add_test(test_feet_csv SOURCES test_feet_csv.cpp LIBS fgc::fgc)
fgc_add_benchmark(bench_fgc SOURCES bench_fgc.cpp LIBS fgc::fgc)
fgc_add_test(test_cli_fgc SOURCES test_cli_fgc.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(test_cli_fgc fgc)  # runs the built CLI
fgc_add_test(test_firmware_header SOURCES test_firmware_header.cpp)
add_dependencies(test_firmware_header fgc)  # runs the built CLI, compiles its header with gcc/g++
