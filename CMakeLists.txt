cmake_minimum_required(VERSION 3.20)
project(fgc_toolkit VERSION 0.1.0 LANGUAGES C CXX)

# Stiffness calibration and feedforward gravity compensation (FGC) for small
# legged climbing robots. Modules: model (compliant legs, statics), fgc
# (force QP, gait, compensation), vision (AprilTag / markerless tracking),
# calib (Ceres stiffness identification), fgc/analysis (IMU + track analysis).

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(FGC_SANITIZE "Build with AddressSanitizer + UndefinedBehaviorSanitizer" OFF)
option(FGC_BUILD_TESTS "Build the test suite" ON)
option(FGC_BUILD_BENCHMARKS "Build the Google Benchmark targets" ON)
option(FGC_WERROR "Treat warnings as errors" OFF)
option(FGC_BUILD_FUZZERS "Build the libFuzzer targets tests/fuzz (clang only)" OFF)

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

# Common compile flags for every target of the project (not for dependencies).
add_library(fgc_warnings INTERFACE)
target_compile_options(fgc_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow=local
  -Wnon-virtual-dtor -Wno-unused-parameter)
if(FGC_WERROR)
  target_compile_options(fgc_warnings INTERFACE -Werror)
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    # GCC 12's flow analysis reports these inside libstdc++ (<regex>, std::function) and Eigen at
    # -O2 (GCC bugs 105562, 107919): they stay visible as warnings but cannot fail the build.
    target_compile_options(fgc_warnings INTERFACE -Wno-error=maybe-uninitialized
      -Wno-error=array-bounds -Wno-error=stringop-overflow -Wno-error=restrict)
  endif()
endif()
if(FGC_SANITIZE)
  # -g1 (line tables only, after RelWithDebInfo's -g): sanitizer reports keep function, file and
  # line, and the template-heavy tree compiles and links markedly faster (CI builds it cold).
  target_compile_options(fgc_warnings INTERFACE -fsanitize=address,undefined
    -fno-omit-frame-pointer -fno-sanitize-recover=undefined -g1)
  target_link_options(fgc_warnings INTERFACE -fsanitize=address,undefined)
endif()
if(FGC_BUILD_FUZZERS)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "FGC_BUILD_FUZZERS needs clang (CC=clang CXX=clang++); see scripts/fuzz")
  endif()
  # Coverage instrumentation + sanitizers for every project library, so that
  # libFuzzer sees inside the parsers; the fuzz_* executables add -fsanitize=fuzzer.
  target_compile_options(fgc_warnings INTERFACE -fsanitize=fuzzer-no-link,address,undefined
    -fno-omit-frame-pointer -fno-sanitize-recover=undefined -Wno-unknown-warning-option)
  target_link_options(fgc_warnings INTERFACE -fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs videoio calib3d video)
find_package(apriltag REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
if(FGC_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(FGC_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# Data shipped with the project (robot files, sample logs); the CLI and the
# tests find it through this compile-time default, overridable with FGC_DATA_DIR.
set(FGC_DATA_DIR "${CMAKE_SOURCE_DIR}/data")
set(FGC_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared")

# Public headers are included as "fgc/..." both here and when installed (include/fgc/...):
# fgc/ is a source folder already; the other modules are mapped under it in the build tree
# (model/util/ is fgc/util/, its own target fgc::util).
set(FGC_BUILD_INCLUDE_DIR ${PROJECT_BINARY_DIR}/include)
file(MAKE_DIRECTORY ${FGC_BUILD_INCLUDE_DIR}/fgc)
foreach(map model:model vision:vision calib:calib util:model/util)
  string(REPLACE ":" ";" map "${map}")
  list(GET map 0 link)
  list(GET map 1 target)
  file(CREATE_LINK ${PROJECT_SOURCE_DIR}/${target} ${FGC_BUILD_INCLUDE_DIR}/fgc/${link} SYMBOLIC)
endforeach()

add_subdirectory(model)
add_subdirectory(fgc)
add_subdirectory(vision)
add_subdirectory(calib)
add_subdirectory(cli)

if(FGC_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
  add_subdirectory(tests)
elseif(FGC_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
