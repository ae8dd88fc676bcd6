# The Python package `fgc` (pybind11): fgc/__init__.py re-exports the extension module fgc._fgc.
# Build tree: ${PROJECT_BINARY_DIR}/python/fgc/ (PYTHONPATH=build/python), with a copy of the
# video plugin libfgc_media.so next to _fgc*.so (vision::MediaLibraryPath looks there).
set(FGC_PYTHON_BUILD_DIR ${PROJECT_BINARY_DIR}/python CACHE INTERNAL "PYTHONPATH of the build tree")
set(fgc_package_dir ${FGC_PYTHON_BUILD_DIR}/fgc)

# NO_EXTRAS: no LTO / stripping (the toolkit's static libraries are not built with LTO).
pybind11_add_module(fgc_python MODULE NO_EXTRAS
  module.cpp
  bind_model.cpp
  bind_fgc.cpp
  bind_calib.cpp
  bind_analysis.cpp
  bind_vision.cpp
)
set_target_properties(fgc_python PROPERTIES OUTPUT_NAME _fgc
  LIBRARY_OUTPUT_DIRECTORY ${fgc_package_dir})
target_link_libraries(fgc_python PRIVATE fgc::model fgc::fgc fgc::analysis fgc::vision
  fgc::calib nlohmann_json::nlohmann_json $<BUILD_INTERFACE:fgc_warnings>)
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
  # GCC 12 reports pybind11's Eigen casters (a moved-from fixed-size matrix) as maybe-uninitialized.
  target_compile_options(fgc_python PRIVATE -Wno-maybe-uninitialized)
endif()
add_dependencies(fgc_python fgc_media)
add_custom_command(TARGET fgc_python POST_BUILD
  COMMAND ${CMAKE_COMMAND} -E copy_if_different $<TARGET_FILE:fgc_media> ${fgc_package_dir}/
  COMMENT "Copying libfgc_media.so into the Python package")
foreach(f __init__.py _fgc.pyi py.typed)
  configure_file(fgc/${f} ${fgc_package_dir}/${f} COPYONLY)
endforeach()

# Install: <prefix>/${FGC_PYTHON_INSTALL_DIR}/fgc/. The default is the interpreter's sysconfig
# 'posix_prefix' purelib path relative to its base, e.g. lib/python3.11/site-packages (what
# `pip install --prefix` uses). Debian's own python3 reads /usr/local/lib/python3/dist-packages
# instead: there, configure with -DFGC_PYTHON_INSTALL_DIR=lib/python3/dist-packages, or set
# PYTHONPATH=<prefix>/lib/python3.11/site-packages.
execute_process(
  COMMAND ${FGC_PYTHON_EXECUTABLE} -c
    "import sysconfig; print(sysconfig.get_path('purelib', 'posix_prefix', {'base': '', 'platbase': ''}).lstrip('/'))"
  OUTPUT_VARIABLE fgc_python_purelib OUTPUT_STRIP_TRAILING_WHITESPACE)
if(NOT fgc_python_purelib)
  set(fgc_python_purelib lib/python3/site-packages)
endif()
set(FGC_PYTHON_INSTALL_DIR ${fgc_python_purelib} CACHE STRING
  "Install folder of the Python package fgc, relative to CMAKE_INSTALL_PREFIX")
# Installed four levels below PREFIX (lib/python3.X/site-packages/fgc): the shared libraries of an
# FGC_SHARED=ON build are in PREFIX/lib.
set_target_properties(fgc_python PROPERTIES INSTALL_RPATH "$ORIGIN/../../../../${CMAKE_INSTALL_LIBDIR}")
install(TARGETS fgc_python LIBRARY DESTINATION ${FGC_PYTHON_INSTALL_DIR}/fgc COMPONENT python)
install(FILES fgc/__init__.py fgc/_fgc.pyi fgc/py.typed $<TARGET_FILE:fgc_media>
  DESTINATION ${FGC_PYTHON_INSTALL_DIR}/fgc COMPONENT python)
