# CLI tests are added here.
# Every example of every subcommand's --help runs (includes `fgc demo`: ~40 s).
fgc_add_test(test_help_examples SOURCES test_help_examples.cpp LIBS LABELS slow)
# docs/tutorial.md's path, quick variant (scripts/tutorial runs its commands in order).
add_test(NAME tutorial_script
  COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/tutorial ${CMAKE_CURRENT_BINARY_DIR}/tutorial)
set_tests_properties(tutorial_script PROPERTIES LABELS slow TIMEOUT 300
  ENVIRONMENT "FGC_TUTORIAL_QUICK=1;FGC_NO_PROGRESS=1;FGC_BIN=$<TARGET_FILE:fgc>")
# Bad inputs through the built fgc, one test per row of docs/reliability.md.
fgc_add_test(test_reliability SOURCES test_reliability.cpp
  LIBS fgc::calib fgc::vision opencv_imgcodecs opencv_videoio nlohmann_json::nlohmann_json)
# The lean process: fgc itself does not link the codecs (docs/performance.md, "Lean process").
add_test(NAME fgc_lean_needed COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/check_lean_needed.sh
  $<TARGET_FILE:fgc> $<TARGET_FILE:fgc_media>)
set_tests_properties(fgc_lean_needed PROPERTIES LABELS unit)
# `fgc --version` and the provenance of reports and fitted robots.
fgc_add_test(test_provenance_cli SOURCES test_provenance_cli.cpp
  LIBS fgc::model nlohmann_json::nlohmann_json)
add_dependencies(test_provenance_cli fgc)
# --quiet / --verbose on every subcommand (read from fgc --help), and what each level prints.
fgc_add_test(test_output_levels SOURCES test_output_levels.cpp LIBS fgc::model)
add_dependencies(test_output_levels fgc)
