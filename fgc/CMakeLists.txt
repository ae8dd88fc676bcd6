# fgc::fgc -- force distribution QP, gait generator, compensation tables,
# online compensator. Namespace fgc (this folder is the toolkit's root namespace).
add_library(fgc_fgc
  box_qp.cpp
  gait.cpp
  force_distribution.cpp
  compensator.cpp
  compensation_table.cpp
  simulate.cpp
  feet_csv.cpp
  distribution_json.cpp
  sweep.cpp
)
fgc_library(fgc_fgc fgc)
target_link_libraries(fgc_fgc PUBLIC fgc::model PRIVATE $<BUILD_INTERFACE:fgc_warnings>)

add_subdirectory(analysis)

# Python bindings (fgc/python/, the Python package `fgc`): FGC_BUILD_PYTHON, default ON when
# pybind11 is found.
include(python/detect.cmake)
if(FGC_BUILD_PYTHON)
  add_subdirectory(python)
endif()
