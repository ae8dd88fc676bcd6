# Install + find_package(fgc): the prefix is used as a user would (check_install.sh). Not in the
# sanitizer build: a user's project would need the sanitizer runtime on its own link line.
if(NOT FGC_SANITIZE AND NOT FGC_BUILD_FUZZERS)
  add_test(NAME fgc_install_and_consume
    COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_install.sh ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(fgc_install_and_consume PROPERTIES LABELS slow TIMEOUT 900)
endif()
