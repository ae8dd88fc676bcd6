# Tests of the calib module (stiffness identification, planning, demo chain).
fgc_add_test(test_calib_experiment SOURCES test_experiment.cpp LIBS fgc::calib)
fgc_add_test(test_calib_identify SOURCES test_identify.cpp LIBS fgc::calib)
fgc_add_test(test_calib_plan SOURCES test_plan.cpp LIBS fgc::calib)
fgc_add_test(test_calib_cli SOURCES test_calib_cli.cpp LIBS fgc::calib nlohmann_json::nlohmann_json)
fgc_add_test(test_calib_demo_chain SOURCES test_demo_chain.cpp LIBS fgc::calib nlohmann_json::nlohmann_json)
fgc_add_benchmark(bench_calib SOURCES bench_calib.cpp LIBS fgc::calib)
fgc_add_test(test_sag_experiment SOURCES test_sag_experiment.cpp LIBS fgc::calib)
fgc_add_test(test_sag_video SOURCES test_sag_video.cpp LIBS fgc::calib)
