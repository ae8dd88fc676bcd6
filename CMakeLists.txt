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
option(FGC_SHARED "Build the libraries as shared libraries (versioned SONAME)" OFF)
set(BUILD_SHARED_LIBS ${FGC_SHARED})

include(GNUInstallDirs)
# Installed programs find the project's shared libraries and share/fgc relative to themselves.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR}")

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
find_package(urdfdom REQUIRED)  # fgc import-urdf (model/urdf_import.cpp)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(Threads REQUIRED)
if(FGC_BUILD_TESTS)
  find_package(GTest REQUIRED)
endif()
if(FGC_BUILD_BENCHMARKS)
  find_package(benchmark REQUIRED)
endif()

# Data shipped with the project (robot files, scenes, experiments, sample logs) and the figure
# scripts. `fgc` finds them relative to itself, in ../share/fgc (or $FGC_DATA_DIR): installed,
# that is PREFIX/share/fgc; in the build tree, build/share/fgc links to data/ and scripts/plots,
# so no source path is compiled into the program. The tests name data/ directly.
set(FGC_DATA_DIR "${CMAKE_SOURCE_DIR}/data")
set(FGC_SHARED_DIR "${CMAKE_SOURCE_DIR}/../shared")
set(FGC_DATA_SUBDIRS robots scenes experiments samples)
file(MAKE_DIRECTORY ${PROJECT_BINARY_DIR}/share/fgc)
foreach(sub ${FGC_DATA_SUBDIRS})
  file(CREATE_LINK ${FGC_DATA_DIR}/${sub} ${PROJECT_BINARY_DIR}/share/fgc/${sub} SYMBOLIC)
endforeach()
file(CREATE_LINK ${PROJECT_SOURCE_DIR}/scripts/plots ${PROJECT_BINARY_DIR}/share/fgc/plots SYMBOLIC)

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

# fgc_library(<target> <name>): a library of the toolkit, exported as fgc::<name>, built as
# libfgc_<name>.a (or .so.MAJOR.MINOR with FGC_SHARED=ON: 0.x releases break the ABI per minor).
function(fgc_library target name)
  set_target_properties(${target} PROPERTIES EXPORT_NAME ${name} OUTPUT_NAME fgc_${name}
    VERSION ${PROJECT_VERSION} SOVERSION ${PROJECT_VERSION_MAJOR}.${PROJECT_VERSION_MINOR})
  add_library(fgc::${name} ALIAS ${target})
endfunction()

# Version and git revision for `fgc --version` and the provenance of every report: a generated
# header refreshed at every build (rewritten only when the revision changes).
set(FGC_GENERATED_DIR ${PROJECT_BINARY_DIR}/generated)
file(WRITE ${PROJECT_BINARY_DIR}/fgc_revision.cmake [=[
set(rev "unknown")
find_package(Git QUIET)
if(GIT_FOUND)
  execute_process(COMMAND ${GIT_EXECUTABLE} -C ${SRC} rev-parse --short=12 HEAD
    OUTPUT_VARIABLE head OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET RESULT_VARIABLE r)
  if(r EQUAL 0 AND head)
    set(rev ${head})
    execute_process(COMMAND ${GIT_EXECUTABLE} -C ${SRC} status --porcelain --untracked-files=no
      OUTPUT_VARIABLE changes ERROR_QUIET)
    if(changes)
      set(rev "${rev}-dirty")
    endif()
  endif()
endif()
file(CONFIGURE OUTPUT ${OUT} CONTENT "#define FGC_GIT_REVISION \"${rev}\"\n")
]=])
add_custom_target(fgc_revision
  COMMAND ${CMAKE_COMMAND} -DSRC=${PROJECT_SOURCE_DIR} -DOUT=${FGC_GENERATED_DIR}/fgc_revision.h
    -P ${PROJECT_BINARY_DIR}/fgc_revision.cmake
  BYPRODUCTS ${FGC_GENERATED_DIR}/fgc_revision.h
  COMMENT "" VERBATIM)

add_subdirectory(model)
add_subdirectory(fgc)
add_subdirectory(vision)
add_subdirectory(calib)
add_subdirectory(cli)

# ---- install + find_package(fgc) -------------------------------------------------------------
# PREFIX/include/fgc/{*.h, analysis, model, util, vision, calib}, the libraries and fgcTargets.cmake
# (targets fgc::util, fgc::model, fgc::fgc, fgc::analysis, fgc::vision, fgc::calib),
# PREFIX/bin/fgc, PREFIX/lib/fgc/libfgc_media.so (video and image files), PREFIX/share/fgc.
include(CMakePackageConfigHelpers)
set(FGC_INSTALL_CMAKEDIR ${CMAKE_INSTALL_LIBDIR}/cmake/fgc)
foreach(module model vision calib)
  install(DIRECTORY ${module}/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fgc/${module}
    FILES_MATCHING PATTERN "*.h" PATTERN util EXCLUDE)
endforeach()
install(DIRECTORY model/util/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fgc/util
  FILES_MATCHING PATTERN "*.h")
install(DIRECTORY fgc/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/fgc
  FILES_MATCHING PATTERN "*.h" PATTERN python EXCLUDE)
install(TARGETS fgc_util fgc_model fgc_fgc fgc_analysis fgc_vision fgc_calib EXPORT fgcTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR} ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS fgc_media LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/fgc)
install(TARGETS fgc RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
foreach(sub ${FGC_DATA_SUBDIRS})
  install(DIRECTORY ${FGC_DATA_DIR}/${sub} DESTINATION ${CMAKE_INSTALL_DATADIR}/fgc)
endforeach()
install(DIRECTORY scripts/plots/ DESTINATION ${CMAKE_INSTALL_DATADIR}/fgc/plots
  FILES_MATCHING PATTERN "*.py")
install(EXPORT fgcTargets NAMESPACE fgc:: DESTINATION ${FGC_INSTALL_CMAKEDIR})
# The package file is written here rather than kept as a template in the tree: it only names the
# dependencies the exported link interfaces refer to.
file(WRITE ${PROJECT_BINARY_DIR}/fgcConfig.cmake.in [=[
# fgc-toolkit @PROJECT_VERSION@: find_package(fgc) gives fgc::util, fgc::model, fgc::fgc,
# fgc::analysis, fgc::vision and fgc::calib. FGC_BINDIR and FGC_DATADIR name the installed
# program folder and share/fgc.
@PACKAGE_INIT@
# Before the dependencies: their package files (apriltag's) redefine PACKAGE_PREFIX_DIR.
set_and_check(FGC_BINDIR "@PACKAGE_CMAKE_INSTALL_BINDIR@")
set_and_check(FGC_DATADIR "@PACKAGE_CMAKE_INSTALL_DATADIR@/fgc")
include(CMakeFindDependencyMacro)
find_dependency(Eigen3 3.3 NO_MODULE)
find_dependency(yaml-cpp)
find_dependency(nlohmann_json 3)
find_dependency(Threads)
find_dependency(Ceres)
find_dependency(OpenCV COMPONENTS core imgproc calib3d video)
find_dependency(apriltag)
@FGC_URDFDOM_DEPENDENCY@
include("${CMAKE_CURRENT_LIST_DIR}/fgcTargets.cmake")
check_required_components(fgc)
]=])
# fgc::model links urdfdom privately; a static libfgc_model.a still needs it at the user's link.
if(BUILD_SHARED_LIBS)
  set(FGC_URDFDOM_DEPENDENCY "")
else()
  set(FGC_URDFDOM_DEPENDENCY "find_dependency(urdfdom)")
endif()
configure_package_config_file(${PROJECT_BINARY_DIR}/fgcConfig.cmake.in
  ${PROJECT_BINARY_DIR}/fgcConfig.cmake INSTALL_DESTINATION ${FGC_INSTALL_CMAKEDIR}
  PATH_VARS CMAKE_INSTALL_BINDIR CMAKE_INSTALL_DATADIR)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/fgcConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/fgcConfig.cmake ${PROJECT_BINARY_DIR}/fgcConfigVersion.cmake
  DESTINATION ${FGC_INSTALL_CMAKEDIR})

if(FGC_BUILD_TESTS)
  enable_testing()
  include(GoogleTest)
  add_subdirectory(tests)
elseif(FGC_BUILD_FUZZERS)
  add_subdirectory(tests/fuzz)
endif()
