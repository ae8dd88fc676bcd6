# Python tests of the bindings (pytest), each compared with the CLI on the same input, and the
# example script examples/python/. PYTHONPATH points at the build tree's package (build/python).
set(fgc_python_env "PYTHONPATH=${FGC_PYTHON_BUILD_DIR}" "FGC_CLI=$<TARGET_FILE:fgc>"
  "FGC_SOURCE_DIR=${PROJECT_SOURCE_DIR}" "FGC_NO_PROGRESS=1" "PYTHONDONTWRITEBYTECODE=1")
add_test(NAME python.bindings
  COMMAND ${FGC_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME python.example_analyse_and_compensate
  COMMAND ${FGC_PYTHON_EXECUTABLE} ${PROJECT_SOURCE_DIR}/examples/python/analyse_and_compensate.py
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(python.bindings python.example_analyse_and_compensate PROPERTIES
  LABELS python ENVIRONMENT "${fgc_python_env}")
