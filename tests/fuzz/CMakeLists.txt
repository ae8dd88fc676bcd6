# Fuzz targets (tests/fuzz/README.md). Each fuzz_<name>.cpp defines
# LLVMFuzzerTestOneInput. Normal builds link it with replay_main.cpp and ctest
# replays corpus/<name>/ (label fuzz-regression); FGC_BUILD_FUZZERS=ON (clang)
# links it with libFuzzer instead (scripts/fuzz runs those).

# fgc_add_fuzzer(<name> LIBS ...): executable fuzz_<name>, corpus corpus/<name>/.
function(fgc_add_fuzzer name)
  cmake_parse_arguments(F "" "" "LIBS" ${ARGN})
  set(target fuzz_${name})
  if(FGC_BUILD_FUZZERS)
    add_executable(${target} fuzz_${name}.cpp)
    target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
    target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  else()
    add_executable(${target} fuzz_${name}.cpp replay_main.cpp)
  endif()
  target_link_libraries(${target} PRIVATE ${F_LIBS} fgc_warnings)
  target_compile_definitions(${target} PRIVATE FGC_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
  if(NOT FGC_BUILD_FUZZERS)
    add_test(NAME fuzz_regression_${name}
      COMMAND ${target} ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name})
    set_tests_properties(fuzz_regression_${name} PROPERTIES LABELS fuzz-regression
      ENVIRONMENT "FGC_NO_PROGRESS=1")
  endif()
endfunction()

fgc_add_fuzzer(robot_yaml LIBS fgc::model)
fgc_add_fuzzer(experiment_yaml LIBS fgc::calib)
fgc_add_fuzzer(csv LIBS fgc::analysis)
fgc_add_fuzzer(tracks_csv LIBS fgc::vision)
