# Tests of the analysis module. Numbers on the real logs come from the independent
# numpy script in reference/ (see reference/README.md).
fgc_add_test(test_analysis_attitude SOURCES test_attitude_synthetic.cpp LIBS fgc::analysis)
fgc_add_test(test_analysis_readers SOURCES test_readers.cpp LIBS fgc::analysis)
fgc_add_test(test_analysis_displacement SOURCES test_displacement_trials.cpp LIBS fgc::analysis)
fgc_add_test(test_analysis_real SOURCES test_real_logs.cpp LIBS fgc::analysis)
fgc_add_test(test_analysis_cli SOURCES test_analysis_cli.cpp LIBS nlohmann_json::nlohmann_json)
fgc_add_benchmark(bench_analysis SOURCES bench_analysis.cpp LIBS fgc::analysis)
fgc_add_test(test_analysis_phase SOURCES test_phase_attitude.cpp LIBS fgc::analysis)
fgc_add_test(test_analysis_memory SOURCES test_memory.cpp LIBS fgc::analysis)
fgc_add_test(test_analysis_imu_formats SOURCES test_imu_formats.cpp LIBS fgc::analysis nlohmann_json::nlohmann_json)
