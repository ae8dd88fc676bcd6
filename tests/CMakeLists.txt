# Test suite: one GoogleTest executable per test file, mirroring the modules.
# Tests get the source, data and shared-data directories as compile definitions.

# fgc_add_test(<name> SOURCES a.cpp ... LIBS fgc::model ... [LABELS slow])
function(fgc_add_test name)
  cmake_parse_arguments(T "" "" "SOURCES;LIBS;LABELS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main fgc_warnings)
  target_compile_definitions(${name} PRIVATE
    FGC_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    FGC_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/data"
    FGC_SHARED_DIR="${FGC_SHARED_DIR}"
    FGC_BINARY_DIR="${PROJECT_BINARY_DIR}"
    FGC_CLI_PATH="$<TARGET_FILE:fgc>")
  if(NOT T_LABELS)
    set(T_LABELS unit)
  endif()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 120
    PROPERTIES LABELS "${T_LABELS}" ENVIRONMENT "FGC_NO_PROGRESS=1")
endfunction()

# fgc_add_benchmark(<name> SOURCES ... LIBS ...): built, not run by ctest.
function(fgc_add_benchmark name)
  if(NOT FGC_BUILD_BENCHMARKS)
    return()
  endif()
  cmake_parse_arguments(B "" "" "SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${B_SOURCES})
  target_link_libraries(${name} PRIVATE ${B_LIBS} benchmark::benchmark fgc_warnings)
  target_compile_definitions(${name} PRIVATE
    FGC_SOURCE_DIR="${PROJECT_SOURCE_DIR}" FGC_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/data")
endfunction()

add_subdirectory(model)
add_subdirectory(fgc)
add_subdirectory(analysis)
add_subdirectory(vision)
add_subdirectory(calib)
add_subdirectory(cli)
add_subdirectory(fuzz)
add_subdirectory(install)
if(FGC_BUILD_PYTHON)
  add_subdirectory(python)  # pytest of the bindings (fgc/python)
endif()
